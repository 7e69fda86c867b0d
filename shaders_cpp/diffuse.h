// Seed 2.1.1 with the light of 2.1.2: per-vertex ambient + diffuse (Gouraud).
// VP: L = normalize(posLum - P); colour = LC*(Ka*Ca + Kd*Cd*max(N.L, 0)).
// FP: writes the interpolated colour (vertex_colour.h).
#pragma once
#include "shaders_cpp/lighting.h"
#include "shaders_cpp/shader.h"
#include "shaders_cpp/vertex_colour.h"

namespace qr {

struct DiffuseShader {
    using VertexData = ColourVertex;
    using Triangle = ColourTriangle;
    template <int V>
    using Frag = ColourFrag<V>;
    static constexpr int kVariants = 4;
    static constexpr int stats_slot(int v) { return v; }  // RenderStats::variant
    static constexpr int kAttributes = 3;
    static const int32_t* attributes(const Uniforms&, uint16_t, const VertexData& d, int32_t*) { return d.rgb; }

    static void vertex(const Uniforms& u, const VertexIn& in, VertexData& out) {
        const Vec3s l = normalize_q14_inline(sub(u.light_in_object, position_lu(in.position)));
        phong_light(u.material, in.normal, l, Vec3s{0, 0, 0}, false, out.rgb);
    }
};

}  // namespace qr
