// Seed 2.3: per-fragment lighting. The VP outputs N (the vertex normal),
// L = posLum - P and V = eye - P in the object frame, unnormalised: L and V
// are affine in P, so their interpolation gives their exact value at each
// fragment. The FP re-normalises all three and lights with the seed's
// equation (lighting.h: the specular power of u = |2 (N.L) N - L - V|^2 / 2).
//
// Fragment programs, chosen per triangle (PhongTriangle::setup):
//   Frag<0>, fast (the bunny's triangles): N, L and V interpolated
//     perspective-correctly (corner values weighted by r_k = w_0 / w_k; only
//     their directions matter), L and V scaled per triangle by 1 / |L_0|,
//     1 / |V_0| (vertex 0's lengths), so all three arrive with a length in
//     [0.52, 1.38] (Q14). Each is re-normalised per fragment by one Newton
//     step from the same 256-entry seed table over |x|^2 (seed within 0.73 %,
//     so the step leaves 2^-13.6 at worst, 2^-15 for L and V). The triangle
//     is drawn so when its weights lie in [0.9, 1.1], the frame's eps (the
//     chord between the L or V directions at two corners) is below 1/4 and
//     its vertex normals are less than 90 degrees apart: then |N| stays above
//     0.52, and |L|, |V| (r_k |L_k| / |L_0| at the corners, within 1 +- eps
//     of r_k, and the interpolation's shortening cos(eps)) in
//     [0.65, 1.38], inside the table. Per fragment, a test of 5 products
//     against a per-triangle threshold (PhongTriangle::highlight_room)
//     proves most fragments beyond the pow table's end, where x^s is 0:
//     they skip V's normalisation, d and the specular term, with the same
//     colour as the full path.
//   Frag<2>, unlit by the highlight: as Frag<0> without V and the specular
//     term, for a triangle where no fragment can reach the highlight: |S|^2 -
//     4 (N.L)(N.V) (= |d|^2) stays above the square of the pow table's end,
//     where x^s is 0, with N.L and N.V bounded over the triangle from its
//     corners' values, the normals' spread and the frame's eps; where that
//     fails, Frag<0>'s fragment test holds over the whole triangle, from each
//     pair of corners and the triangle's own spread of L and V
//     (PhongTriangle::no_highlight, spread).
//   Frag<4>, Frag<0> for a material with specular_behind: the specular
//     term where N.L <= 0 too (the seed's literally), chosen per triangle so
//     the default's pixel loop does not test the flag.
//   Frag<3>, facing away from the light: N.L < 0 at every fragment (its
//     corners' N.L plus the frame's or the triangle's chord of L): the
//     ambient colour, flat.
//   Frag<1>, exact: N, L and V weighted perspective-correctly and each
//     normalised per fragment (normalize_q14): any triangle, any magnitude.
// The error budget of the whole program is in docs/numerics.md and checked
// against double arithmetic in tests/test_shaders.cpp.
#pragma once
#include "shaders_cpp/lighting.h"
#include "shaders_cpp/shader.h"

namespace qr {
namespace phong {

// The seed of 1/|x| for one Newton step, |x|^2 = q / 2^28 (x in Q14) in
// [0, 2): entry i covers q in [i, i + 1) 2^21 and holds ln << 16 | sq, ln =
// 2^14 / sqrt(q_c / 2^28) at its centre q_c = (i + 1/2) 2^21 (saturated to 16
// bits below i = 8, entries no program reads) and sq = ln^2 >> 16: one load.
struct LengthSeeds {
    uint32_t e[256];
};
constexpr uint32_t isqrt32(uint64_t n) {
    uint64_t lo = 0, hi = 1ull << 32;
    while (hi - lo > 1) {
        const uint64_t mid = (lo + hi) / 2;
        if (mid * mid <= n) lo = mid; else hi = mid;
    }
    return static_cast<uint32_t>(lo);
}
constexpr LengthSeeds make_length_seeds() {
    LengthSeeds t{};
    for (uint64_t i = 0; i < 256; ++i) {
        // 2^14 / sqrt((i + 1/2) / 128) = sqrt(2^42 / (64 (2 i + 1)))
        uint32_t ln = isqrt32((1ull << 42) / (64 * (2 * i + 1)));
        ln = ln > 0xFFFF ? 0xFFFF : ln;
        t.e[i] = ln << 16 | static_cast<uint32_t>((static_cast<uint64_t>(ln) * ln) >> 16);
    }
    return t;
}
inline constexpr LengthSeeds kLengthSeeds = make_length_seeds();

// |x|^2 of a varying vector (components below 2^15 in magnitude): Q28 for x in Q14.
inline uint32_t length2(int32_t x, int32_t y, int32_t z) {
    return static_cast<uint32_t>(x * x) + static_cast<uint32_t>(y * y) + static_cast<uint32_t>(z * z);
}

// 2^28 / |x| (1/|x| as Q14 for x in Q14) from q = |x|^2 (Q28) with |x| in
// [0.52, 1.38] (q < 2^29: the entry q >> 21 is inside the table): the table's
// seed (relative error e <= 2^-9 / |x|^2 <= 0.73 %) and one Newton step y (3 -
// q y^2) / 2, which leaves 1.5 e^2 + 2^-14 (arithmetic) = 2^-13.6 at |x| =
// 0.52, 2^-14.9 from |x| = 0.65. Every operand stays below 2^31: nn16 < 2^15,
// sq < 2^14, ln, f < 2^15.
inline int32_t inv_length(uint32_t q) {
    const uint32_t e = kLengthSeeds.e[q >> 21];
    const int32_t nn16 = static_cast<int32_t>(q >> 14);  // |x|^2 as Q14, below 2^15
    const int32_t t = nn16 * static_cast<int32_t>(e & 0xFFFF);  // q y^2 2^26
    return (static_cast<int32_t>(e >> 16) * (((3 << 26) - t) >> 12)) >> 15;
}

// What the vertex program leaves: L and V scaled by the frame's shifts
// (Uniforms::light_field, eye_field), their inverse lengths, and for the
// triangle's choice of program N.L, N.V and |S|^2 of the unit vectors
// (S = L + V).
struct Vertex {
    int16_t l[3], v[3];
    uint16_t il, iv;  // 2^27 / |L|, 2^27 / |V| (valid when ok)
    int16_t n_dot_l;  // N.L, Q14
    uint16_t s2;      // |S|^2, Q14, saturated (|S| <= 2)
    int16_t n_dot_v;  // N.V, Q14
    uint8_t ok;       // |L|, |V| >= 4579: the fast programs' range
    uint8_t unused;
};
static_assert(sizeof(Vertex) % 4 == 0, "phong::Vertex: whole words");

// The full programs' per-fragment test for the highlight
// (PhongTriangle::highlight_room): S = L^ + V^ at corner 0 (Q14) and the
// largest a (N^.S - a) (a = N^.L^, Q28) at which a fragment is sure to have
// no specular term; fragments at or below it skip V and d.
struct HighlightTest {
    int32_t s[3];
    int32_t t;
};

}  // namespace phong

template <int V>
struct PhongFrag;

// Frag<0> (kBehind false) and Frag<4> (true: FixedMaterial::specular_behind,
// the specular term where N.L <= 0 too), a choice per triangle, not per pixel.
template <bool kBehind>
struct PhongFastLit {
    // N' (r-weighted, |N'| in [0.52, 1.1] 2^14), L', V' (r-weighted and scaled
    // per triangle, lengths in [0.65, 1.38] 2^14): each value << 14 (plus
    // half, so the shift rounds).
    static constexpr int kVaryings = 9;
    static constexpr int kGroups = 3, kGroupSize[3] = {3, 3, 3};
    static constexpr bool kPrecise = false;
    using Const = phong::HighlightTest;
    static void shade(const Uniforms& u, const Const& k, const uint32_t v[], int32_t rgb[3]) {
        const int32_t nx = static_cast<int32_t>(v[0]) >> 14, ny = static_cast<int32_t>(v[1]) >> 14,
                      nz = static_cast<int32_t>(v[2]) >> 14;
        const int32_t lx = static_cast<int32_t>(v[3]) >> 14, ly = static_cast<int32_t>(v[4]) >> 14,
                      lz = static_cast<int32_t>(v[5]) >> 14;
        // 1/|N|, 1/|L| as Q14: the table's seeds and one Newton step each.
        const int32_t yn = phong::inv_length(phong::length2(nx, ny, nz));
#if QR_PHONG_LV_PER_VERTEX
        const int32_t yl = 1 << 14;  // unit per vertex, not re-normalised (not the seed's model)
#else
        const int32_t yl = phong::inv_length(phong::length2(lx, ly, lz));
#endif
        const int32_t nl = nx * lx + ny * ly + nz * lz;              // |N||L| (N^.L^) < 1.52 2^28
        const int32_t nl16 = (((nl + (1 << 13)) >> 14) * yl) >> 14;  // |N| (N^.L^), Q14
        const int32_t n_cos = (nl16 * yn) >> 14;                     // N^.L^, Q14
        const MaterialLevels& m = u.material;
        const int32_t dif = n_cos > 0 ? n_cos : 0;
        int32_t r = m.ambient[0] + ((m.diffuse[0] * dif) >> m.diffuse_shift);
        int32_t g = m.ambient[1] + ((m.diffuse[1] * dif) >> m.diffuse_shift);
        int32_t b = m.ambient[2] + ((m.diffuse[2] * dif) >> m.diffuse_shift);
        if (n_cos > 0 || kBehind) {
            // |2 (N^.L^) N^ - S_0|^2 = |S_0|^2 - 4 (N^.L^)(N^.S_0 - N^.L^): where
            // the product is at most k.t, |d| is beyond the pow table's end
            // (x^s = 0). N^.S_0 as Q14 (|N'.S_0| < 2.2 2^28, the product below 2^31).
            const int32_t q = (((nx * k.s[0] + ny * k.s[1] + nz * k.s[2]) >> 14) * yn) >> 14;
            if (n_cos * (q - n_cos) > k.t) {
                const int32_t ex = static_cast<int32_t>(v[6]) >> 14, ey = static_cast<int32_t>(v[7]) >> 14,
                              ez = static_cast<int32_t>(v[8]) >> 14;
#if QR_PHONG_LV_PER_VERTEX
                const int32_t ye = 1 << 14;
#else
                const int32_t ye = phong::inv_length(phong::length2(ex, ey, ez));
#endif
                // d = 2 (N^.L^) N^ - L^ - V^ (Q14): a = 2 (N^.L^) / |N| (Q14, below
                // 2^16), each product below 2^29 (a nx is 2 (N^.L^) N^x), the sum
                // of three below 2^30. |d| <= 2 + 2^-10 for vectors within
                // 2^-13 of unit length, so |d|^2 (Q28) stays below 2^30.1: no
                // component needs a clamp.
                const int32_t a = (2 * n_cos * yn) >> 14;
                const int32_t dx = (a * nx - yl * lx - ye * ex) >> 14, dy = (a * ny - yl * ly - ye * ey) >> 14,
                              dz = (a * nz - yl * lz - ye * ez) >> 14;
                const uint32_t d2 = static_cast<uint32_t>(dx * dx) + static_cast<uint32_t>(dy * dy) + static_cast<uint32_t>(dz * dz);
                const uint32_t spec = pow_lookup_u(*m.pow, d2 >> 9);  // u = |d|^2 / 2, Q20
                if (spec) {
                    r += static_cast<int32_t>((static_cast<uint32_t>(m.specular[0]) * spec) >> m.specular_shift);
                    g += static_cast<int32_t>((static_cast<uint32_t>(m.specular[1]) * spec) >> m.specular_shift);
                    b += static_cast<int32_t>((static_cast<uint32_t>(m.specular[2]) * spec) >> m.specular_shift);
                }
            }
        }
        rgb[0] = r >> 16, rgb[1] = g >> 16, rgb[2] = b >> 16;
    }
};

template <>
struct PhongFrag<0> : PhongFastLit<false> {};
template <>
struct PhongFrag<4> : PhongFastLit<true> {};

template <>
struct PhongFrag<2> {
    // Frag<0>'s N' and L': the diffuse term only.
    static constexpr int kVaryings = 6;
    static constexpr int kGroups = 2, kGroupSize[2] = {3, 3};
    static constexpr bool kPrecise = false;
    struct Const {};
#if !QR_PHONG_LV_PER_VERTEX
    // On ARMv6-M, traverse.h draws its spans with span_armv6m.h's
    // unit_diffuse_spans: this shade in assembly, the same bits, from this table.
    static constexpr const uint32_t* kUnitDiffuseSeeds = phong::kLengthSeeds.e;
#endif
    static void shade(const Uniforms& u, const Const&, const uint32_t v[], int32_t rgb[3]) {
        const int32_t nx = static_cast<int32_t>(v[0]) >> 14, ny = static_cast<int32_t>(v[1]) >> 14,
                      nz = static_cast<int32_t>(v[2]) >> 14;
        const int32_t lx = static_cast<int32_t>(v[3]) >> 14, ly = static_cast<int32_t>(v[4]) >> 14,
                      lz = static_cast<int32_t>(v[5]) >> 14;
#if QR_PHONG_LV_PER_VERTEX
        const int32_t yl = 1 << 14;
#else
        const int32_t yl = phong::inv_length(phong::length2(lx, ly, lz));
#endif
        const int32_t nl = nx * lx + ny * ly + nz * lz;
        const int32_t nl16 = (((nl + (1 << 13)) >> 14) * yl) >> 14;
        const int32_t n_cos = (nl16 * phong::inv_length(phong::length2(nx, ny, nz))) >> 14;
        const MaterialLevels& m = u.material;
        const int32_t d = n_cos > 0 ? n_cos : 0;
        for (int c = 0; c < 3; ++c) rgb[c] = (m.ambient[c] + ((m.diffuse[c] * d) >> m.diffuse_shift)) >> 16;
    }
};

template <>
struct PhongFrag<3> {
    // The ambient colour: N.L < 0 over the whole triangle.
    static constexpr int kVaryings = 0;
    static constexpr int kGroups = 0, kGroupSize[1] = {0};
    static constexpr bool kPrecise = false;
    struct Const {};
    static void shade(const Uniforms& u, const Const&, const uint32_t*, int32_t rgb[3]) {
        for (int c = 0; c < 3; ++c) rgb[c] = u.material.ambient[c] >> 16;
    }
};

template <>
struct PhongFrag<1> {
    static constexpr int kVaryings = 9;  // N, L, V weighted, each group's largest component in [2^27, 2^28)
    static constexpr int kGroups = 3, kGroupSize[3] = {3, 3, 3};
    static constexpr bool kPrecise = true;  // its weights may span a w ratio of hundreds
    struct Const {};
    static void shade(const Uniforms& u, const Const&, const uint32_t v[], int32_t rgb[3]) {
        const Vec3s n = normalize_q14({static_cast<int32_t>(v[0]), static_cast<int32_t>(v[1]), static_cast<int32_t>(v[2])});
        const Vec3s l = normalize_q14({static_cast<int32_t>(v[3]), static_cast<int32_t>(v[4]), static_cast<int32_t>(v[5])});
        const Vec3s e = normalize_q14({static_cast<int32_t>(v[6]), static_cast<int32_t>(v[7]), static_cast<int32_t>(v[8])});
        phong_light(u.material, n, l, e, true, rgb);
        rgb[0] >>= 16, rgb[1] >>= 16, rgb[2] >>= 16;
    }
};

// N (Q1.14), L = posLum - P and V = eye - P (LU) of mesh vertex `index`.
inline const int32_t* attributes_of(const Uniforms& u, uint16_t index, int32_t out[9]) {
    const Vec3s n = u.mesh->normals[index];
    const Vec3i p = position_lu(u.mesh->positions[index]);
    const Vec3i l = sub(u.light_in_object, p), e = sub(u.eye_in_object, p);
    const int32_t a[9] = {n.x, n.y, n.z, l.x, l.y, l.z, e.x, e.y, e.z};
    for (int j = 0; j < 9; ++j) out[j] = a[j];
    return out;
}

struct PhongTriangle {
    phong::HighlightTest c0;  // Frag<0>'s and Frag<4>'s (one of them draws the triangle)
    PhongFrag<1>::Const c1;
    PhongFrag<2>::Const c2;
    PhongFrag<3>::Const c3;

    template <int V>
    const typename PhongFrag<V>::Const& const_of() const {
        if constexpr (V == 0 || V == 4) return c0;
        else if constexpr (V == 1) return c1;
        else if constexpr (V == 2) return c2;
        else return c3;
    }

    int setup(const Uniforms& u, const TriangleIn& t, Corners& out) {
        out.v[0] = out.buf[0], out.v[1] = out.buf[1], out.v[2] = out.buf[2];
        const phong::Vertex* pv[3] = {reinterpret_cast<const phong::Vertex*>(t.data[0]),
                                      reinterpret_cast<const phong::Vertex*>(t.data[1]),
                                      reinterpret_cast<const phong::Vertex*>(t.data[2])};
        // Mesh corners whose L and V are in range, normals less than 90 degrees apart (chord < sqrt 2).
        if (QR_PHONG_FAST && !t.clipped && t.face && t.face->normal_chord < 23170 && pv[0]->ok && pv[1]->ok && pv[2]->ok) {
            const int variant = fast(u, t, pv, out);
            if (variant >= 0) return variant;
        }
        return exact(u, t, out);
    }

    // The fast programs (Frag<0>, <2>, <3>), or -1 where they do not apply.
    __attribute__((always_inline)) int fast(const Uniforms& u, const TriangleIn& t, const phong::Vertex* const pv[3], Corners& out) {
        // The highlight bound: how far N.L and d can move inside the triangle
        // (Q14), from the normals' spread and the frame's eps for L and V.
        const int32_t chord_n = t.face->normal_chord;
        const int32_t el = static_cast<int32_t>(u.light_field.eps_q14), ev = static_cast<int32_t>(u.eye_field.eps_q14);
        const int32_t cos_max = (pv[0]->n_dot_l > pv[1]->n_dot_l ? pv[0]->n_dot_l : pv[1]->n_dot_l) > pv[2]->n_dot_l
                                    ? (pv[0]->n_dot_l > pv[1]->n_dot_l ? pv[0]->n_dot_l : pv[1]->n_dot_l)
                                    : pv[2]->n_dot_l;
        // Facing away from the light: N = sum mu_k N_k (mu_k >= 0; its length
        // does not change the sign) has N.L = sum mu_k N_k.L <= max N_k.L_k +
        // eps_L (L moves by at most eps from a corner's), so where that (plus
        // 16 for the vertex values' rounding, 32 for the fragment arithmetic)
        // is below 0, N^.L^ < 0 at every fragment: ambient only (unless a
        // light behind the surface still lights the specular). The normals'
        // spread does not enter.
        if (QR_PHONG_UNLIT && !u.material.specular_behind && cos_max + el + 48 < 0) return 3;
        // The same with the triangle's own spread of L (spread(): its
        // corners' directions, a tighter bound than the frame's eps).
        int32_t tl = el, tv = ev;  // the triangle's eps_L, eps_V (Q14), once known
        bool spreads = false;   // tl, tv: the triangle's (spread) or the frame's
        if (QR_PHONG_UNLIT && !u.material.specular_behind && cos_max + 48 < 0) {
            spread(u, pv, tl, tv), spreads = true;
            if (cos_max + tl + 48 < 0) return 3;
        }
        int32_t r[3], rmin = 1 << 14, rmax = 1 << 14;
        r[0] = 1 << 14;
        for (int k = 1; k < 3; ++k) {
            r[k] = weight_q14(t, k, 0);
            rmin = r[k] < rmin ? r[k] : rmin;
            rmax = r[k] > rmax ? r[k] : rmax;
        }
        if (rmin < 14746 || rmax > 18022) return -1;  // r in [0.9, 1.1]
        // The L and V directions at two corners at most eps apart (chord):
        // below 1/4 keeps their lengths inside the seed table (Frag<0>).
        const uint32_t e_max = static_cast<uint32_t>(el > ev ? el : ev);  // Q14
        if (e_max >= (1u << 12)) return -1;
        // The highlight. At a fragment (unit N, L, V; S = L + V)
        //   |d|^2 = |2 (N.L) N - S|^2 = |S|^2 - 4 (N.L)(N.V),
        // and 4 (N.L)(N.V) <= (N.S)^2. Over the triangle N = sum mu_k N_k /
        // |sum mu_k N_k| (mu_k >= 0, summing to 1) with |sum mu_k N_k|^2 >=
        // min N_j.N_k = 1 - chord_n^2 / 2 =: m; L and V move from a corner's by
        // at most eps_L, eps_V (+ the vertex values' rounding: dl, dv), S by
        // ds = dl + dv, so sum mu_k N_k.L lies below A = max a_k + dl (a_k =
        // N_k.L_k), .V below B = max b_k + dv, .S within [min c_k - ds, max c_k
        // + ds] (c_k = a_k + b_k), and |S|^2 >= (|S_k| - ds)^2 >= |S_k|^2 - 2 ds |S_k|
        // >= |S_k|^2 - ds (|S_k|^2 + 1) (2 |S_k| <= |S_k|^2 + 1; the product rounded
        // down, raised by one).
        // Where N.L <= 0 there is no specular term (unless specular_behind),
        // so where N.L > 0: 4 (N.L)(N.V) <= min(4 A+ B+, max(hi, 0)^2) / m
        // (x+ = max(x, 0)); with specular_behind max(|hi|, |lo|)^2 / m. No
        // fragment has a highlight where |S|^2 minus that exceeds the square
        // of the pow table's end plus the fragment arithmetic's 2^-9 in |d|:
        // (min |S_k|^2 - ds (min |S_k|^2 + 1) - e^2) m >= P, in Q14 x Q14 (every term below
        // 2^32: A, B < 2^14 + 2^12 + 16, |hi|, |lo| < 2^15 + 2^13 + 32).
        // The corners' normals (Q14): the corner's attributes, or for a mesh
        // corner without (lazy) its mesh normal.
        int32_t nm[3][3];
        for (int k = 0; k < 3; ++k) {
            if (t.attr[k]) {
                for (int j = 0; j < 3; ++j) nm[k][j] = t.attr[k][j];
            } else {
                const Vec3s nk = u.mesh->normals[t.index[k]];
                nm[k][0] = nk.x, nm[k][1] = nk.y, nm[k][2] = nk.z;
            }
        }
        bool highlight = true;
        int32_t hroom = -1;  // highlight_room's, once known
        bool have_room = false;
        if (QR_PHONG_UNLIT) {
            const int32_t dl = el + 16, dv = ev + 16, ds = dl + dv;  // Q14; 16: the vertex values' rounding
            const int32_t a0 = pv[0]->n_dot_l, a1 = pv[1]->n_dot_l, a2 = pv[2]->n_dot_l;
            const int32_t b0 = pv[0]->n_dot_v, b1 = pv[1]->n_dot_v, b2 = pv[2]->n_dot_v;
            const int32_t c0 = a0 + b0, c1 = a1 + b1, c2 = a2 + b2;
            const int32_t hi = (c0 > c1 ? (c0 > c2 ? c0 : c2) : (c1 > c2 ? c1 : c2)) + ds;
            uint32_t p2;
            if (!u.material.specular_behind) {
                const int32_t A = (a0 > a1 ? (a0 > a2 ? a0 : a2) : (a1 > a2 ? a1 : a2)) + dl;
                const int32_t B = (b0 > b1 ? (b0 > b2 ? b0 : b2) : (b1 > b2 ? b1 : b2)) + dv;
                const uint32_t ab = A > 0 && B > 0 ? 4 * static_cast<uint32_t>(A) * static_cast<uint32_t>(B) : 0;
                const uint32_t h2 = hi > 0 ? static_cast<uint32_t>(hi) * static_cast<uint32_t>(hi) : 0;
                p2 = ab < h2 ? ab : h2;
            } else {
                const int32_t lo = (c0 < c1 ? (c0 < c2 ? c0 : c2) : (c1 < c2 ? c1 : c2)) - ds;
                const uint32_t p = static_cast<uint32_t>(hi > -lo ? (hi < 0 ? -hi : hi) : -lo);
                p2 = p * p;
            }
            const int32_t s0 = pv[0]->s2, s1 = pv[1]->s2, s2 = pv[2]->s2;
            const int32_t smin = s0 < s1 ? (s0 < s2 ? s0 : s2) : (s1 < s2 ? s1 : s2);  // Q14
            const int32_t end = u.material.pow_end_d_q14 + 32;  // below 2^15 for a pow table ending within |d| < 2
            const int32_t e2 = (end * end) >> 14;               // Q14, rounded down: raised by one below
            const int32_t room = smin - (((smin + (1 << 14)) * ds) >> 14) - ds - e2 - 2;  // Q14, below 2^16
            const uint32_t m = (1u << 14) - ((static_cast<uint32_t>(chord_n) * static_cast<uint32_t>(chord_n)) >> 15) - 1;  // Q14, down
            if (end < (1 << 15) && room > 0 && static_cast<uint32_t>(room) * m >= p2) highlight = false;
            if (!QR_PHONG_LV_PER_VERTEX && highlight && end < (1 << 15)) {  // (its bounds take the seed's unit L, V)
                if (!spreads) spread(u, pv, tl, tv), spreads = true;
                hroom = highlight_room(u, *pv[0], tl + tv + 32, this->c0.s), have_room = true;
                highlight = !(hroom > 0 && no_highlight(pv, nm, this->c0.s, tl + 16, hroom));
            }
        }
        // The corner values, each the Q14 vector << 14 (the product's own
        // fraction kept) plus half. N' = r_k N_k: below 1.1 2^28. L' = r_k L_k /
        // |L_0|: L_k times (r_k 2^27 / |L_0|) >> 14 (below 18022 * 29311 < 2^29
        // before the shift, 2^15 after), doubled (the product below 2^30). Its
        // length at a corner is r_k |L_k| / |L_0|, within [0.9, 1.1] (1 +- eps)
        // (|L_k - L_0| <= the longest edge, |L_0| >= the nearest distance), so
        // each value stays below 1.38 2^28.
        const int32_t il0 = pv[0]->il, iv0 = pv[0]->iv;
        for (int k = 0; k < 3; ++k) {
            const int32_t* n = nm[k];
            const phong::Vertex& x = *pv[k];
            const int32_t rk = r[k];
#if QR_PHONG_LV_PER_VERTEX
            // Not the seed's: the unit L, V of the vertex, interpolated as they are.
            const int32_t sl = x.il, sv = x.iv;
            (void)il0, (void)iv0;
#else
            const int32_t sl = (rk * il0) >> 14, sv = (rk * iv0) >> 14;
#endif
            int32_t* o = out.buf[k];
            for (int j = 0; j < 3; ++j) {
                o[j] = n[j] * rk + (1 << 13);
                o[3 + j] = x.l[j] * sl * 2 + (1 << 13);
            }
            if (highlight)
                for (int j = 0; j < 3; ++j) o[6 + j] = x.v[j] * sv * 2 + (1 << 13);
        }
        if (!highlight) return 2;
        if (!have_room) hroom = highlight_room(u, *pv[0], tl + tv + 32, c0.s);
        c0.t = hroom > (1 << 20) ? hroom - (1 << 20) : -(1 << 30);
        return u.material.specular_behind ? 4 : 0;
    }

    // Bounds on the chord between the L (and V) directions of any two
    // fragments of the triangle, Q14, each at most the frame's eps. A
    // fragment's vector is a positive combination of the corners' (scaled,
    // truncated) vectors x_k, so its direction lies in their spherical
    // triangle, whose diameter is its longest side: the chord between two
    // corners' directions is at most |x_j - x_k| / min(|x_j|, |x_k|) (|a^ -
    // b^|^2 |a| |b| <= |a - b|^2), with |x_j - x_k| rounded up and 1/|x_k|
    // the vertex's 2^27 / |x_k| (within 2^-14.5, below 2^15) raised by 3. One edge length
    // serves both: l_k = (light - P_k) >> ls per component, so the edge |P_j -
    // P_k| 2^-ls is within |l_j - l_k| + 2 (sqrt 3 for the truncations), and
    // |v_j - v_k| within that times 2^(ls - es), plus 2.
    static void spread(const Uniforms& u, const phong::Vertex* const pv[3], int32_t& tl, int32_t& tv) {
        const int16_t *a = pv[0]->l, *b = pv[1]->l, *c = pv[2]->l;
        const int32_t d[9] = {a[0] - b[0], a[1] - b[1], a[2] - b[2], b[0] - c[0], b[1] - c[1],
                              b[2] - c[2], c[0] - a[0], c[1] - a[1], c[2] - a[2]};
        // An edge component of 2^13 or more (an eighth of the largest
        // distance): no bound but the frame's.
        uint32_t range = 0;
        for (int i = 0; i < 9; ++i) range |= static_cast<uint32_t>(d[i] + (1 << 13));
        if (range >= (1u << 14)) return;
        uint32_t m2 = 0;  // below 3 2^26
        for (int e = 0; e < 9; e += 3) {
            const uint32_t d2 = static_cast<uint32_t>(d[e] * d[e] + d[e + 1] * d[e + 1] + d[e + 2] * d[e + 2]);
            m2 = d2 > m2 ? d2 : m2;
        }
        const uint32_t len = sqrt_above(m2) + 2;  // below 2^13.8
        const uint32_t il = pv[0]->il > pv[1]->il ? pv[0]->il : pv[1]->il, iv = pv[0]->iv > pv[1]->iv ? pv[0]->iv : pv[1]->iv;
        const uint32_t il_max = (il > pv[2]->il ? il : pv[2]->il) + 3, iv_max = (iv > pv[2]->iv ? iv : pv[2]->iv) + 3;
        const int32_t cl = static_cast<int32_t>(((len * il_max) >> 13) + 1);  // below 2^29 before the shift
        tl = cl < tl ? cl : tl;
        const int sh = u.light_field.shift - u.eye_field.shift;
        if (sh > 1 || sh < -16) return;
        const uint32_t lv = (sh >= 0 ? len << sh : ((len + (1u << -sh) - 1) >> -sh)) + 2;  // below 2^15
        const int32_t cv = static_cast<int32_t>(((lv * iv_max) >> 13) + 1);  // below 2^30
        tv = cv < tv ? cv : tv;
    }

    // An upper bound of sqrt(x) for x < 2^29: x scaled by 4^h into [2^27,
    // 2^29), where inv_length's y = 2^28 / sqrt is within 2^-13.6 (its seed
    // within 2^-8 there); s = (x >> 14) y >> 14 is then within 4.4 units of
    // sqrt (the error, 1.9 units, and two truncations), rounded up after the
    // scaling.
    static uint32_t sqrt_above(uint32_t x) {
        if (x == 0) return 0;
        const int h = (clz32(x) - 3) >> 1;
        const uint32_t q = x << (2 * h);
        const uint32_t s = ((q >> 14) * static_cast<uint32_t>(phong::inv_length(q))) >> 14;
        return (s + 5 + (1u << h) - 1) >> h;
    }

    // No fragment of the triangle reaches the highlight: the fragment test
    // of highlight_room (a (N.S_0 - a) at most room, a = N.L, for the exact
    // unit vectors) over the whole triangle, from each pair of corners. At a
    // fragment N = P / |P|, P = sum mu_k N_k (mu_k >= 0, summing to 1; N_k the
    // mesh normals), and a (N.S_0 - a) = (N.L)(N.W) with W = S_0 - L, so
    //   (N.L)(N.W) = sum_j sum_k mu_j mu_k (N_j.L)(N_k.W) / sum_j sum_k mu_j mu_k N_j.N_k,
    // at most lambda wherever U_jk + U_kj <= 2 lambda N_j.N_k for every pair
    // j <= k, U_jk the largest (N_j.L)(N_k.W) over their intervals: N_j.L
    // within dl (the triangle's eps_L and the vertex values' rounding) of
    // a_j = N_j.L_j (the vertex's N.L), N_k.W = N_k.S_0 - N_k.L within dl + 1
    // of c_k - a_k (c_k = N_k.S_0 rounded); U_jk = max(x+ y+, x- y-) of the
    // intervals' upper and lower ends (x- y- bounded by the largest of each).
    // lambda = room: U_jk + U_kj <= (2 room, Q14 rounded down) (N_j.N_k, Q14
    // rounded down); every term below 2^31 (x < 1.3 2^14, y < 3.3 2^14).
    static bool no_highlight(const phong::Vertex* const pv[3], const int32_t n[3][3], const int32_t st[3], int32_t dl, int32_t room) {
        uint32_t xh[3], yh[3], xl = 0, yl = 0;  // the intervals' upper ends (x+), the largest lower ends' x-
        const int32_t dw = dl + 1;
        for (int k = 0; k < 3; ++k) {
            const int32_t a = pv[k]->n_dot_l;
            const int32_t b = ((n[k][0] * st[0] + n[k][1] * st[1] + n[k][2] * st[2] + (1 << 13)) >> 14) - a;  // N_k.S_0 - a_k
            xh[k] = a + dl > 0 ? static_cast<uint32_t>(a + dl) : 0, yh[k] = b + dw > 0 ? static_cast<uint32_t>(b + dw) : 0;
            const uint32_t la = a - dl < 0 ? static_cast<uint32_t>(dl - a) : 0, lb = b - dw < 0 ? static_cast<uint32_t>(dw - b) : 0;
            xl = la > xl ? la : xl, yl = lb > yl ? lb : yl;
        }
        const uint32_t neg = xl * yl;  // bounds every x- y- term
        const uint32_t rm = static_cast<uint32_t>(room) >> 13;  // 2 lambda, Q14
        auto dot = [&](int j, int k) {  // N_j.N_k, Q14 rounded down
            return (n[j][0] * n[k][0] + n[j][1] * n[k][1] + n[j][2] * n[k][2]) >> 14;
        };
        for (int k = 0; k < 3; ++k) {  // the corners first: the likeliest to fail
            const uint32_t h = xh[k] * yh[k];
            const int32_t kk = dot(k, k);
            if (kk <= 0 || 2 * (h > neg ? h : neg) > rm * static_cast<uint32_t>(kk)) return false;
        }
        for (int j = 0; j < 3; ++j) {
            const int k = j == 2 ? 0 : j + 1;
            const uint32_t h1 = xh[j] * yh[k], h2 = xh[k] * yh[j];
            const int32_t kk = dot(j, k);
            if (kk <= 0 || (h1 > neg ? h1 : neg) + (h2 > neg ? h2 : neg) > rm * static_cast<uint32_t>(kk)) return false;
        }
        return true;
    }

    // The highlight test (the fragment programs', no_highlight's). At a
    // fragment with unit N, L, V (S = L + V, a = N.L) d = 2 a N - S, and S
    // lies within ds = eps_L + eps_V + 32 (the vertex values' rounding) of
    // corner 0's S_0 (the vertex program's unit L + V, Q14), so
    //   |d| >= |2 a N - S_0| - ds,  |2 a N - S_0|^2 = |S_0|^2 - 4 a (N.S_0 - a)
    // (any sign of a). So |d| stays beyond end (the pow table's end plus the
    // fragment arithmetic's 2^-9, where the program's x^s is 0) wherever
    //   a (N.S_0 - a) <= room = (|S_0|^2 - (end + ds)^2) / 4   (Q28),
    // returned (-1: no test; S_0 written in every case), every term below
    // 2^31 (|S_0|^2 <= 4 + rounding, end + ds < 2^15). Per fragment (Frag<0>,
    // <4>: Const::t) the computed a (its N^.L^: 1/|N|, 1/|L| within 2^-13.1
    // together, 4.4 units of truncations, so within 2^-11.3) and q = N^.S_0
    // (within 6 units: 1/|N| and two truncations) move a (q - a) by at most
    // 4 2^-11.3 + 6 2^-14 < 2^-8 (|N.S_0 - 2a| <= 4, |a| <= 1): t = room -
    // 2^-8, the product below 2^31 at the fragment (|a| < 1.01, |q - a| < 3.3).
    static int32_t highlight_room(const Uniforms& u, const phong::Vertex& x, int32_t ds, int32_t s[3]) {
        for (int j = 0; j < 3; ++j) s[j] = ((x.l[j] * x.il) >> 13) + ((x.v[j] * x.iv) >> 13);
        if (!QR_PHONG_UNLIT || QR_PHONG_LV_PER_VERTEX) return -1;
        const int32_t end = u.material.pow_end_d_q14 + 32;
        if (end + ds >= (1 << 15)) return -1;
        const int32_t s0 = static_cast<int32_t>(phong::length2(s[0], s[1], s[2]));  // Q28, below 2^30.1
        return (s0 - (end + ds) * (end + ds)) / 4;
    }

    // Exact: weights r_k = w_0 / w_k as 1 / w_k with one exponent, each
    // group scaled to a largest component in [2^19, 2^20), values with 8
    // guard bits (PrecisePlane).
    static int exact(const Uniforms& u, const TriangleIn& t, Corners& out) {
        int64_t g[3][9];
        for (int k = 0; k < 3; ++k) {
            int32_t mesh_attr[9];  // a mesh corner's N, L, V (PhongShader::kLazyAttributes)
            const int32_t* a = t.attr[k] ? t.attr[k] : attributes_of(u, t.index[k], mesh_attr);
            for (int j = 0; j < 9; ++j) g[k][j] = static_cast<int64_t>(a[j]) * static_cast<int64_t>(t.rw[k] >> 8);
        }
        // Align the corners' exponents (rw_shift differ by at most a few).
        int smin = t.rw_shift[0];
        for (int k = 1; k < 3; ++k) smin = t.rw_shift[k] < smin ? t.rw_shift[k] : smin;
        for (int k = 0; k < 3; ++k) {
            const int d = t.rw_shift[k] - smin;
            for (int j = 0; j < 9; ++j) g[k][j] = d >= 63 ? 0 : g[k][j] >> d;
        }
        for (int grp = 0; grp < 3; ++grp) {
            uint64_t m = 0;
            for (int k = 0; k < 3; ++k)
                for (int j = 3 * grp; j < 3 * grp + 3; ++j) m |= static_cast<uint64_t>(g[k][j] < 0 ? -g[k][j] : g[k][j]);
            const int len = m ? 64 - clz64(m) : 0;
            const int sh = len - 20;
            for (int k = 0; k < 3; ++k)
                for (int j = 3 * grp; j < 3 * grp + 3; ++j)
                    out.buf[k][j] = static_cast<int32_t>((sh >= 0 ? g[k][j] >> sh : g[k][j] * (int64_t{1} << -sh)) * 256);
        }
        return 1;
    }
};

struct PhongShader {
    using VertexData = phong::Vertex;
    using Triangle = PhongTriangle;
    template <int V>
    using Frag = PhongFrag<V>;
    static constexpr int kVariants = 5;
    // RenderStats::variant counts Frag<4> with Frag<0>: the same program.
    static constexpr int stats_slot(int v) { return v == 4 ? 0 : v; }

    // L and V scaled to 15 bits, their inverse lengths, and the unit
    // vectors' N.L and |d|^2 for the triangle's choice of program.
    static void vertex(const Uniforms& u, const VertexIn& in, VertexData& out) {
        const Vec3i p = position_lu(in.position);
        const Vec3i l = sub(u.light_in_object, p), e = sub(u.eye_in_object, p);
        const int32_t ls = u.light_field.shift, es = u.eye_field.shift;
        const int32_t lc[3] = {l.x >> ls, l.y >> ls, l.z >> ls}, ec[3] = {e.x >> es, e.y >> es, e.z >> es};
        for (int j = 0; j < 3; ++j) out.l[j] = static_cast<int16_t>(lc[j]), out.v[j] = static_cast<int16_t>(ec[j]);
        // Each component fits 15 bits, so a square is below 2^30 and the sum of
        // three below 3 2^30: unsigned (an int sum overflows for a light far
        // off along a diagonal, found by fuzz_raster).
        const uint32_t l2 = phong::length2(lc[0], lc[1], lc[2]);
        const uint32_t e2 = phong::length2(ec[0], ec[1], ec[2]);
        // The fast programs' range: |L|, |V| >= 4579, so 2^28 / |r L| (the
        // Newton seed, with r >= 0.9) stays below 2^16.
        constexpr uint32_t kMinLength2 = (1u << 24) + (1u << 22);
        out.ok = l2 >= kMinLength2 && e2 >= kMinLength2;
        // 2^27 / |x| = rsqrt_q15(x2 4^h) 2^(h - 4), x2 4^h in [2^30, 2^32)
        auto inv = [](uint32_t x2) -> uint16_t {
            if (x2 < (1u << 24)) return 0;
            int h = 0;
            while (x2 < (1u << 30)) x2 <<= 2, ++h;
            const uint32_t y = rsqrt_q15(x2) >> (4 - h);
            return static_cast<uint16_t>(y > 0xFFFF ? 0xFFFF : y);
        };
        out.il = inv(l2), out.iv = inv(e2);
        // Unit L, V (Q14) and the lighting's d at the vertex.
        const Vec3s n = in.normal;
        int32_t lu[3], vu[3];  // the unit L, V
        for (int j = 0; j < 3; ++j) lu[j] = (lc[j] * out.il) >> 13, vu[j] = (ec[j] * out.iv) >> 13;
        const int32_t nl = (n.x * lu[0] + n.y * lu[1] + n.z * lu[2] + (1 << 13)) >> 14;
        // N.V and |S|^2 (S = L + V, unit vectors, Q14) for the highlight bound.
        const int32_t nv = (n.x * vu[0] + n.y * vu[1] + n.z * vu[2] + (1 << 13)) >> 14;
        const uint32_t s2 = phong::length2(lu[0] + vu[0], lu[1] + vu[1], lu[2] + vu[2]) >> 14;  // below 2^16.1 (rounding)
        out.s2 = static_cast<uint16_t>(s2 > 0xFFFF ? 0xFFFF : s2);
        out.n_dot_v = static_cast<int16_t>(nv);
        out.n_dot_l = static_cast<int16_t>(nl);
    }

    // N (Q1.14), L = posLum - P and V = eye - P (LU), per mesh vertex: what the
    // clipper interpolates and the exact program starts from.
    static constexpr int kAttributes = 9;
    // Computed by PhongTriangle only where a program needs them (the exact
    // one): the fast programs read N from the mesh and L, V from the vertex data.
    static constexpr bool kLazyAttributes = true;
    static const int32_t* attributes(const Uniforms& u, uint16_t index, const VertexData&, int32_t out[]) {
        return attributes_of(u, index, out);
    }
};

}  // namespace qr
