// The seed's lighting equation (section 1), shared by every shader:
//   I = LC*Ka*Ca + LC*Kd*Cd*max(N.L, 0) + LC*Ks*Cs*max(R.V, 0)^s,  R = reflect(-L, N)
// with the LC*K*C products premultiplied in FixedMaterial and scaled to
// 8-bit levels once a frame (MaterialLevels).
//
// The specular power is taken of u = 1 - R.V, formed as |R - V|^2 / 2 (for
// unit R, V): with d = R - V = 2 (N.L) N - L - V,
//     u = |d|^2 / 2.
// Near the highlight, where x^s is steep (d/du of 255 Ks (1 - u)^s is up to
// 255 Ks s), u is small and d is small: an error e in each component of d
// moves u by only |d| e, so d in Q14 (e ~ 2^-14) keeps the highlight within
// 0.1 level for s = 100, where forming R.V in Q14 and subtracting it from 1
// would lose up to 2 levels (tests/test_hard_cases.cpp, test_shaders.cpp).
// A light behind the surface (N.L <= 0) lights neither the diffuse nor, by
// default, the specular term: reflect() would otherwise make a highlight on
// the dark side. FixedMaterial::specular_behind keeps the seed's literal
// max(R.V, 0)^s there instead.
#pragma once
#include "qraster/fixmath.h"
#include "qraster/pow_table.h"
#include "qraster/scene.h"
#include "shaders_cpp/shader.h"

namespace qr {

// u = 1 - R.V as Q20 from d = R - V in Q14 (components saturated to 15 bits:
// |d| >= 2 means u >= 2, no highlight either way).
inline uint32_t u_from_d(int32_t dx, int32_t dy, int32_t dz) {
    constexpr int32_t kMax = (1 << 15) - 1;
    dx = dx > kMax ? kMax : (dx < -kMax ? -kMax : dx);
    dy = dy > kMax ? kMax : (dy < -kMax ? -kMax : dy);
    dz = dz > kMax ? kMax : (dz < -kMax ? -kMax : dz);
    const uint32_t d2 = static_cast<uint32_t>(dx * dx) + static_cast<uint32_t>(dy * dy) + static_cast<uint32_t>(dz * dz);
    return d2 >> 9;  // |d|^2 / 2 from Q28 to Q20
}

// The colour of one point, 8-bit levels as Q16: n_dot_l as Q14 (any sign),
// the specular power as Q16.
inline void compose(const MaterialLevels& m, int32_t n_dot_l, uint32_t spec, int32_t rgb[3]) {
    const int32_t d = n_dot_l > 0 ? n_dot_l : 0;
    for (int c = 0; c < 3; ++c)
        rgb[c] = m.ambient[c] + ((m.diffuse[c] * d) >> m.diffuse_shift) +
                 static_cast<int32_t>((static_cast<uint32_t>(m.specular[c]) * spec) >> m.specular_shift);
}

// N.L of unit N and L (Q14), Q14.
inline int32_t n_dot_l_q14(Vec3s n, Vec3s l) { return (n.x * l.x + n.y * l.y + n.z * l.z + (1 << 13)) >> 14; }

// Unit N, L, V (Q14) and nl = n_dot_l_q14(N, L) to the colour, Q16 levels:
// the per-vertex programs and the fragment programs' fallback.
// phong_light's cut-off decided before V is normalised, from the signs of
// E = eye - P: normalize_q14(E)'s components have E's signs (or are 0), so
// where r = 2 (N.L) N - L has a component of at least spec_end_d_q14 in
// magnitude against E's sign (or with E's 0) that component of d = r - V is
// at least as large, and phong_light gives spec 0. True: the specular term is
// 0 (V is not needed); false: no conclusion.
inline bool specular_cut_by_signs(const MaterialLevels& m, Vec3s n, Vec3s l, int32_t nl, Vec3i e) {
    const int32_t k = 2 * nl, end = m.spec_end_d_q14;
    const int32_t r[3] = {((k * n.x) >> 14) - l.x, ((k * n.y) >> 14) - l.y, ((k * n.z) >> 14) - l.z};
    const int32_t ec[3] = {e.x, e.y, e.z};
    for (int i = 0; i < 3; ++i)
        if ((r[i] >= end && ec[i] <= 0) || (r[i] <= -end && ec[i] >= 0)) return true;
    return false;
}

// A component of d at least m.spec_end_d_q14 in magnitude puts u past the
// pow table's end (spec 0): the squares, the lookup and compose's specular
// products are skipped there, most lit vertices away from the highlight
// (gouraud frame 3: M3 2.781 -> 2.762 M, M0 4.185 -> 4.163 M, mcu-profile).
inline void phong_light(const MaterialLevels& m, Vec3s n, Vec3s l, Vec3s v, int32_t nl, bool specular, int32_t rgb[3]) {
    if (specular && (nl > 0 || m.specular_behind)) {
        const int32_t k = 2 * nl;  // d = 2 (N.L) N - L - V
        const int32_t dx = ((k * n.x) >> 14) - l.x - v.x, dy = ((k * n.y) >> 14) - l.y - v.y,
                      dz = ((k * n.z) >> 14) - l.z - v.z;
        // |d_i| < e as d_i + e - 1 in [0, 2 e - 2], unsigned: one compare each.
        const uint32_t e1 = static_cast<uint32_t>(m.spec_end_d_q14 - 1), w = 2 * e1;
        if (static_cast<uint32_t>(dx) + e1 <= w && static_cast<uint32_t>(dy) + e1 <= w && static_cast<uint32_t>(dz) + e1 <= w) {
            const uint32_t spec = pow_lookup_u(*m.pow, u_from_d(dx, dy, dz));
            if (spec) return compose(m, nl, spec, rgb);
        }
    }
    compose(m, nl, 0, rgb);
}
inline void phong_light(const MaterialLevels& m, Vec3s n, Vec3s l, Vec3s v, bool specular, int32_t rgb[3]) {
    phong_light(m, n, l, v, n_dot_l_q14(n, l), specular, rgb);
}

// The material in 8-bit levels, once a frame (64-bit is fine here).
inline MaterialLevels material_levels(const FixedMaterial& fm) {
    MaterialLevels m{};
    int64_t dmax = 0, smax = 0;
    for (int c = 0; c < 3; ++c) {
        m.ambient[c] = static_cast<int32_t>(static_cast<int64_t>(fm.ambient[c]) * 255 + (1 << 15));
        const int64_t d = static_cast<int64_t>(fm.diffuse[c]) * 255, s = static_cast<int64_t>(fm.specular[c]) * 255;
        dmax = d > dmax ? d : dmax;
        smax = s > smax ? s : smax;
    }
    const int ed = dmax >= (1 << 15) ? 49 - clz64(static_cast<uint64_t>(dmax)) : 0;  // dmax >> ed < 2^15
    const int es = smax >= (1 << 15) ? 49 - clz64(static_cast<uint64_t>(smax)) : 0;
    for (int c = 0; c < 3; ++c) {
        const int64_t d = static_cast<int64_t>(fm.diffuse[c]) * 255, s = static_cast<int64_t>(fm.specular[c]) * 255;
        m.diffuse[c] = static_cast<int32_t>(ed ? (d + (int64_t{1} << (ed - 1))) >> ed : d);
        m.specular[c] = static_cast<int32_t>(es ? (s + (int64_t{1} << (es - 1))) >> es : s);
        if (m.diffuse[c] >= (1 << 15)) m.diffuse[c] = (1 << 15) - 1;
        if (m.specular[c] >= (1 << 15)) m.specular[c] = (1 << 15) - 1;
    }
    m.diffuse_shift = 14 - ed;
    m.specular_shift = 16 - es;
    m.pow = &fm.pow;
    m.specular_behind = fm.specular_behind != 0;
    // Where pow_lookup_u gives 0: u >= (count - 1) 2^step (methods 0 and 1;
    // the others only at u = 1). |d| = sqrt(2 u), u as Q20 -> |d| as Q14.
#if QR_POW_METHOD == 0 || QR_POW_METHOD == 1
    const uint64_t u_end = fm.pow.count > 1 ? static_cast<uint64_t>(fm.pow.count - 1) << fm.pow.step_shift : 0;
#else
    const uint64_t u_end = kPowOne;
#endif
    const uint64_t x = 2 * u_end << 8;  // (|d| as Q14)^2
    const uint32_t root = isqrt64(x);
    m.pow_end_d_q14 = static_cast<int32_t>((root < (1u << 20) ? root : (1u << 20) - 1) + 1);  // rounded up
    // phong_light's test: |d_i| >= e gives u_from_d's |d|^2 >= e^2 (e is below
    // its clamp, 2^15 - 1) and u = |d|^2 >> 9 at least u_end (e = pow_end:
    // e^2 > 2 u_end 2^8) or at least 2^20 (e = 23171: 23171^2 >= 2^29), where
    // pow_lookup_u gives 0 either way.
    m.spec_end_d_q14 = m.pow_end_d_q14 < 23171 ? m.pow_end_d_q14 : 23171;
    return m;
}

// Mesh normal (Q1.14, unit by conversion) as a Vec3s.
inline Vec3s unit_normal(const FixedMesh& s, uint16_t i) { return s.normals[i]; }

}  // namespace qr
