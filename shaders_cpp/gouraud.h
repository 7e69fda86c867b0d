// Seed 2.2: per-vertex ambient + diffuse + specular, Cs = (1,1,1), s = 100.
// VP: L = normalize(posLum - P), V = normalize(eye - P) with the camera origin
// expressed in the object frame; R = reflect(-L, N); colour from the seed's
// equation. FP: writes the interpolated colour.
#pragma once
#include "shaders_cpp/lighting.h"
#include "shaders_cpp/shader.h"

namespace qr {

struct GouraudShader {
    static constexpr int kVaryings = 3;  // colour, Q16
    static constexpr int kDirectionGroups = 0;

    static void vertex(const Uniforms& u, const VertexIn& in, int32_t varying[]) {
        const Vec3i p = position_lu(in);
        const Vec3i l = normalize_unit(sub(u.light_in_object, p));
        const Vec3i v = normalize_unit(sub(u.eye_in_object, p));
        phong_light(*u.material, normal_to_unit(in.normal), l, v, true, varying);
    }
    static void fragment(const Uniforms&, const int32_t varying[], qc16_t rgb[3]) {
        rgb[0] = varying[0];
        rgb[1] = varying[1];
        rgb[2] = varying[2];
    }
};

}  // namespace qr
