// The seed's lighting equation (section 1), shared by every shader:
//   I = LC*Ka*Ca + LC*Kd*Cd*max(N.L, 0) + LC*Ks*Cs*max(R.V, 0)^s,  R = reflect(-L, N)
// with the LC*K*C products premultiplied in FixedMaterial. N, L and V are unit
// vectors (unit_t); the result is Q16 per channel, not yet clamped.
#pragma once
#include "qraster/fixmath.h"
#include "qraster/pow_table.h"
#include "qraster/scene.h"

namespace qr {

// A light behind the surface (N.L <= 0) lights neither the diffuse nor the
// specular term: reflect() would otherwise make a highlight on the dark side.
inline void phong_light(const FixedMaterial& m, Vec3i n, Vec3i l, Vec3i v, bool specular, qc16_t rgb[3]) {
    const int32_t n_dot_l = dot_unit(n, l);
    const int32_t diffuse = n_dot_l > 0 ? n_dot_l : 0;
    uint32_t spec = 0;
    if (specular && n_dot_l > 0) {
        // R = reflect(-L, N) = 2 (N.L) N - L, so R.V = 2 (N.L)(N.V) - L.V.
        const int32_t n_dot_v = dot_unit(n, v);
        const int32_t l_dot_v = dot_unit(l, v);
        const int64_t r_dot_v = ((2 * static_cast<int64_t>(n_dot_l) * n_dot_v) >> kUnitFrac) - l_dot_v;
        const int64_t x_q20 = kUnitFrac >= kPowInputFrac ? (r_dot_v + ((int64_t{1} << (kUnitFrac - kPowInputFrac)) >> 1)) >> (kUnitFrac - kPowInputFrac)
                                                          : r_dot_v * (int64_t{1} << (kPowInputFrac - kUnitFrac));
        spec = pow_lookup(m.pow, static_cast<int32_t>(clamp_i64(x_q20, INT32_MIN, INT32_MAX)));
    }
    for (int c = 0; c < 3; ++c) {
        const int64_t d = (static_cast<int64_t>(m.diffuse[c]) * diffuse) >> kUnitFrac;
        const int64_t s = (static_cast<int64_t>(m.specular[c]) * spec) >> 16;
        // The host guarantees ambient + diffuse + specular < kColourLimit (convert.cpp).
        rgb[c] = static_cast<qc16_t>(m.ambient[c] + d + s);
    }
}

// Mesh normal (Q1.14) in the unit-vector format.
inline Vec3i normal_to_unit(Vec3s n) {
    constexpr int up = kUnitFrac - kQ14;
    if constexpr (up >= 0) {
        return {n.x * (1 << up), n.y * (1 << up), n.z * (1 << up)};
    } else {
        return {n.x >> -up, n.y >> -up, n.z >> -up};
    }
}

}  // namespace qr
