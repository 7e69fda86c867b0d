// Seed 2.2: per-vertex ambient + diffuse + specular, Cs = (1,1,1), s = 100.
// VP: L = normalize(posLum - P), V = normalize(eye - P) with the camera origin
// expressed in the object frame; R = reflect(-L, N); colour from the seed's
// equation. FP: writes the interpolated colour (vertex_colour.h).
#pragma once
#include "shaders_cpp/lighting.h"
#include "shaders_cpp/shader.h"
#include "shaders_cpp/vertex_colour.h"

namespace qr {

struct GouraudShader {
    using VertexData = ColourVertex;
    using Triangle = ColourTriangle;
    template <int V>
    using Frag = ColourFrag<V>;
    static constexpr int kVariants = 4;
    static constexpr int stats_slot(int v) { return v; }  // RenderStats::variant
    static constexpr int kAttributes = 3;
    static const int32_t* attributes(const Uniforms&, uint16_t, const VertexData& d, int32_t*) { return d.rgb; }

    // normalize_q14 inline on the M3 (no call, the vectors in registers:
    // gouraud frame 3 2.820 -> 2.797 M instructions), a call on ARMv6-M, whose
    // eight low registers two inline copies overflow (M0 frame 3: the vertex
    // stage about 27 k instructions more inline, mcu-profile).
    static Vec3s unit(Vec3i v) {
#if defined(__ARM_ARCH_6M__)
        return normalize_q14(v);
#else
        return normalize_q14_inline(v);
#endif
    }

    static void vertex(const Uniforms& u, const VertexIn& in, VertexData& out) {
        const Vec3i p = position_lu(in.position);
        const Vec3s l = unit(sub(u.light_in_object, p));
        // The light behind the surface: phong_light's colour is the ambient
        // term alone, without V (the dark side, about half the lit vertices).
        const int32_t nl = n_dot_l_q14(in.normal, l);
        if (nl <= 0 && !u.material.specular_behind) return compose(u.material, nl, 0, out.rgb);
        // The reflection away from the eye: no highlight, and no V either
        // (gouraud frame 3: M3 2.762 -> 2.752 M, M0 4.163 -> 4.148 M, mcu-profile).
        const Vec3i e = sub(u.eye_in_object, p);
        if (specular_cut_by_signs(u.material, in.normal, l, nl, e)) return compose(u.material, nl, 0, out.rgb);
        phong_light(u.material, in.normal, l, unit(e), nl, true, out.rgb);
    }
};

}  // namespace qr
