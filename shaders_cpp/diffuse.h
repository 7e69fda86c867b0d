// Seed 2.1.1 with the light of 2.1.2: per-vertex ambient + diffuse (Gouraud).
// VP: L = normalize(posLum - P); colour = LC*(Ka*Ca + Kd*Cd*max(N.L, 0)).
// FP: writes the interpolated colour.
#pragma once
#include "shaders_cpp/lighting.h"
#include "shaders_cpp/shader.h"

namespace qr {

struct DiffuseShader {
    static constexpr int kVaryings = 3;  // colour, Q16
    static constexpr int kDirectionGroups = 0;

    static void vertex(const Uniforms& u, const VertexIn& in, int32_t varying[]) {
        const Vec3i p = position_lu(in);
        const Vec3i l = normalize_unit(sub(u.light_in_object, p));
        phong_light(*u.material, normal_to_unit(in.normal), l, Vec3i{0, 0, 0}, false, varying);
    }
    static void fragment(const Uniforms&, const int32_t varying[], qc16_t rgb[3]) {
        rgb[0] = varying[0];
        rgb[1] = varying[1];
        rgb[2] = varying[2];
    }
};

}  // namespace qr
