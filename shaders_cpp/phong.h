// Seed 2.3: per-fragment lighting. The VP outputs N (the vertex normal),
// L = posLum - P and V = eye - P in the object frame, unnormalised: L and V
// are affine in P, so the pipeline's perspective-correct interpolation gives
// their exact value at each fragment. The FP re-normalises all three and
// lights with the seed's equation.
#pragma once
#include "shaders_cpp/lighting.h"
#include "shaders_cpp/shader.h"

namespace qr {

struct PhongShader {
    static constexpr int kVaryings = 9;  // N, L, V
    static constexpr int kDirectionGroups = 3;

    static void vertex(const Uniforms& u, const VertexIn& in, int32_t varying[]) {
        const Vec3i p = position_lu(in);
        const Vec3i l = sub(u.light_in_object, p);
        const Vec3i v = sub(u.eye_in_object, p);
        const int32_t out[9] = {in.normal.x, in.normal.y, in.normal.z, l.x, l.y, l.z, v.x, v.y, v.z};
        for (int i = 0; i < 9; ++i) varying[i] = out[i];
    }
    static void fragment(const Uniforms& u, const int32_t varying[], qc16_t rgb[3]) {
        const Vec3i n = normalize_unit({varying[0], varying[1], varying[2]});
        const Vec3i l = normalize_unit({varying[3], varying[4], varying[5]});
        const Vec3i v = normalize_unit({varying[6], varying[7], varying[8]});
        phong_light(*u.material, n, l, v, true, rgb);
    }
};

}  // namespace qr
