// The fragment side of the per-vertex modes (seed 2.1, 2.2): the vertex
// program's colour, interpolated over the triangle, written to every fragment.
//
// The seed's interpolation is perspective-correct. Two fragment programs:
//   Frag<0>, affine: the colour stepped linearly in screen space. Against the
//     perspective-correct colour it errs by at most max|c_k - c_0| * rho / 2,
//     rho = (r_max - r_min) / r_min for the weights r_k = w_0 / w_k (at a
//     point, sum_k l_k (c_k - c_0)(r_k / D - 1) with D = sum_k l_k r_k, and
//     sum_k l_k (1 - l_k) <= 1/2); chosen when that bound is within
//     QR_AFFINE_COLOUR_MILLI thousandths of a level. For the bunny's small
//     triangles (w varies by about 1 % across each) that is nearly all of them.
//   Frag<1>, Frag<2>, perspective: c = c_0 + N / D with N = sum l_k r_k (c_k - c_0)
//     and D = sum l_k r_k stepped linearly, 1/D by Newton steps from 1 per
//     pixel (the steps chosen per triangle so that max|c_k - c_0| e^(2^n)
//     stays within a sixteenth of a level, e the relative spread of D). Frag<1>
//     for e <= 1/3 in 32x32 products, Frag<2> for any e in 64-bit.
//   Frag<3>, flat: the three corners have the same colour (a triangle the
//     light reaches at none of its corners, lit by the ambient term alone: 41 %
//     of the bunny's at the default pose). Every program above writes that
//     colour unchanged (its planes' differences and steps are 0), so this one
//     gives the same pixels with no varyings: one colour stored per triangle.
#pragma once
#include "qraster/config.h"
#include "shaders_cpp/lighting.h"
#include "shaders_cpp/shader.h"

namespace qr {

struct ColourVertex {
    int32_t rgb[3];  // Q16 levels (+ half a level)
};

template <int V>
struct ColourFrag;

template <>
struct ColourFrag<0> {
    static constexpr int kVaryings = 3;
    static constexpr int kGroups = 1, kGroupSize[1] = {3};  // one scale for the three channels
    static constexpr bool kPrecise = false;
    static constexpr bool kLevels = true;  // shade is rgb = v >> 16, nothing else (traverse.h may inline it)
    struct Const {};
    static void shade(const Uniforms&, const Const&, const uint32_t v[], int32_t rgb[3]) {
        rgb[0] = static_cast<int32_t>(v[0]) >> 16;
        rgb[1] = static_cast<int32_t>(v[1]) >> 16;
        rgb[2] = static_cast<int32_t>(v[2]) >> 16;
    }
};

// The perspective-correct form: N (half the Q16-level colour differences,
// weighted) and D (Q28, in [1 - e, 1 + e]); 1/D by Newton from 1.
struct ColourPerspective {
    int32_t c0[3];
    int steps;
    int r_frac;  // fraction bits of 1/D, so that 1/D stays below 2^30 (Frag<2>)
    int n_up;    // Frag<2>: N scaled by 2^n_up, its largest corner value in [2^27, 2^28)
};

template <>
struct ColourFrag<1> {  // e <= 1/3: 1/D < 1.5, every product 32x32 -> high 32
    static constexpr int kVaryings = 4;
    static constexpr int kGroups = 2, kGroupSize[2] = {3, 1};
    static constexpr bool kPrecise = false;
    using Const = ColourPerspective;
    static void shade(const Uniforms&, const Const& k, const uint32_t v[], int32_t rgb[3]) {
        const int32_t d = static_cast<int32_t>(v[3]) * 4;  // Q30
        int32_t r = (1 << 29) - (d >> 2);                   // Q28: the first step from 1
        for (int i = 1; i < k.steps; ++i) r = smul_hi(r * 4, ((1 << 29) - smul_hi(d, r * 4)) * 4);
        for (int c = 0; c < 3; ++c) rgb[c] = (k.c0[c] + 4 * smul_hi(static_cast<int32_t>(v[c]) * 2, r * 4)) >> 16;
    }
};

template <>
struct ColourFrag<2> {  // any e (a w ratio of thousands across the triangle): 64-bit
    static constexpr int kVaryings = 4;
    static constexpr int kGroups = 2, kGroupSize[2] = {3, 1};
    static constexpr bool kPrecise = true;  // D down to 1/1000 of its largest value: full precision
    using Const = ColourPerspective;
    static void shade(const Uniforms&, const Const& k, const uint32_t v[], int32_t rgb[3]) {
        // r = 1/D by Newton from 1: r <- r (2 - D r), converging for 0 < D < 2.
        // The corners' D = 2 r_k / (rmin + rmax) reach 0 and 2 themselves when a
        // weight r_k rounds to 0 (a w ratio past 2^15), and the plane's rounding
        // (half a unit per step, under 2^11 over a 2048-pixel box) steps D past
        // them (fuzz_raster: D = -347, where the steps grew r past 2^63). Held to
        // [1, 2^29 - 1], inside (0, 2), every step lies in (0, 1/D], so
        // r (2 - D r) < 2^(2 r_frac + 29) / D: below 2^57 for r_frac <= 14, and
        // below 2^60 above, where D >= 2^(r_frac - 3) (its corners' least is
        // 2^29 / (1 + rmax/rmin) > 2^(r_frac - 2) by the choice of r_frac).
        int32_t dq = static_cast<int32_t>(v[3]);  // Q28
        dq = dq < 1 ? 1 : (dq > (2 << 28) - 1 ? (2 << 28) - 1 : dq);
        const int64_t d = dq;
        const int64_t one = int64_t{1} << k.r_frac;
        int64_t r = 2 * one - ((d * one) >> 28);
        for (int i = 1; i < k.steps; ++i) r = (r * (2 * one - ((d * r) >> 28))) >> k.r_frac;
        // N's absolute error is divided by D, down to 1/1000 at the far end of
        // a floor: N carries n_up more fraction bits for it.
        const int sh = k.r_frac - 1 + k.n_up;
        for (int c = 0; c < 3; ++c) {
            const int64_t t = static_cast<int64_t>(static_cast<int32_t>(v[c])) * r;
            rgb[c] = (k.c0[c] + static_cast<int32_t>(sh >= 0 ? t >> sh : t * (int64_t{1} << -sh))) >> 16;
        }
    }
};

template <>
struct ColourFrag<3> {  // the same colour at every corner
    static constexpr int kVaryings = 0;
    static constexpr int kGroups = 0, kGroupSize[1] = {0};
    static constexpr bool kPrecise = false;
    struct Const {
        int32_t c[3];  // Q16 levels
    };
    static void shade(const Uniforms&, const Const& k, const uint32_t*, int32_t rgb[3]) {
        rgb[0] = k.c[0] >> 16;
        rgb[1] = k.c[1] >> 16;
        rgb[2] = k.c[2] >> 16;
    }
};

// The per-triangle choice and corner values of the colour varyings.
struct ColourTriangle {
    ColourFrag<0>::Const affine;
    ColourPerspective perspective;
    ColourFrag<3>::Const flat;

    template <int V>
    const typename ColourFrag<V>::Const& const_of() const {
        if constexpr (V == 0) return affine;
        else if constexpr (V == 3) return flat;
        else return perspective;
    }

    __attribute__((always_inline)) int setup(const Uniforms&, const TriangleIn& t, Corners& out) {
        const int32_t* c[3] = {t.attr[0], t.attr[1], t.attr[2]};  // the colours, Q16 levels
        int32_t dmax = 0;
        for (int k = 1; k < 3; ++k)
            for (int ch = 0; ch < 3; ++ch) {
                const int32_t d = c[k][ch] - c[0][ch];
                dmax = (d < 0 ? -d : d) > dmax ? (d < 0 ? -d : d) : dmax;
            }
        if (dmax == 0) {
            for (int ch = 0; ch < 3; ++ch) flat.c[ch] = c[0][ch];
            return 3;
        }
        // rho = (w_max - w_min) / w_min: the spread of the weights r_k = w_0 / w_k.
        int32_t wmin = t.w[0], wmax = t.w[0];
        int kmin = 0;
        for (int k = 1; k < 3; ++k) {
            if (t.w[k] < wmin) wmin = t.w[k], kmin = k;
            wmax = t.w[k] > wmax ? t.w[k] : wmax;
        }
        // Affine when dmax rho / 2 <= tol (Q16 levels), in 32 bits: dmax in
        // quarter levels (2^14) and w cut to 15 bits, both rounded up.
        constexpr uint32_t kTol = static_cast<uint32_t>(QR_AFFINE_COLOUR_MILLI) * 65536u / 1000u;
#if defined(__ARM_ARCH_6M__)
        // wmin's bit length without a count (no CLZ there): the corner's
        // rw_shift is 31 + bit_length(w).
        const int rs = t.rw_shift[kmin];
        const int ws = rs > 46 ? rs - 46 : 0;  // wmin >> ws < 2^15
#else
        (void)kmin;
        const int ws = wmin >= (1 << 15) ? 17 - clz32(static_cast<uint32_t>(wmin)) : 0;  // wmin >> ws < 2^15
#endif
        const uint32_t spread = (static_cast<uint32_t>(wmax - wmin) >> ws) + 1;
        if (spread < (1u << 15) &&
            ((static_cast<uint32_t>(dmax) >> 14) + 1) * spread <= ((2 * kTol) >> 14) * (static_cast<uint32_t>(wmin) >> ws)) {
            out.v[0] = c[0], out.v[1] = c[1], out.v[2] = c[2];
            return 0;
        }
        return perspective_setup(t, c, dmax, out);
    }

    // Perspective: the rare case, out of line so the affine test stays small.
    __attribute__((noinline)) int perspective_setup(const TriangleIn& t, const int32_t* const c[3], int32_t dmax, Corners& out) {
        // r_k = w_0 / w_k, normalised so that D lies in [1 - e, 1 + e].
        int32_t r[3], rmin = 1 << 14, rmax = 1 << 14;
        r[0] = 1 << 14;
        for (int k = 1; k < 3; ++k) {
            r[k] = weight_q14(t, k);
            rmin = r[k] < rmin ? r[k] : rmin;
            rmax = r[k] > rmax ? r[k] : rmax;
        }
        const int64_t rs = static_cast<int64_t>(rmin) + rmax;  // D = 2 r / (rmin + rmax)
        // The bunny's case in 32x32 products (weights below 2^28, colour
        // differences below 2^27): the same bits as the 64-bit form below.
        const bool small = rs < (1 << 29) && dmax < (1 << 27);
        const Recip rd = small ? recip(static_cast<uint32_t>(rs)) : Recip{0, 0};
        for (int k = 0; k < 3; ++k) {
            if (small) {
                const int32_t q = static_cast<int32_t>(div_by_recip(static_cast<uint32_t>(r[k]), 29, static_cast<uint32_t>(rs), rd));
                for (int ch = 0; ch < 3; ++ch)  // (q d) >> 29; d = 0 at the reference corner
                    out.buf[k][ch] = k == 0 ? 0 : smul_hi(q, (c[k][ch] - c[0][ch]) * 8);
                out.buf[k][3] = q;
            } else {
                const int64_t q = (static_cast<int64_t>(r[k]) << 29) / rs;  // Q28
                for (int ch = 0; ch < 3; ++ch) out.buf[k][ch] = static_cast<int32_t>((q * (c[k][ch] - c[0][ch])) >> 29);
                out.buf[k][3] = static_cast<int32_t>(q);
            }
            out.v[k] = out.buf[k];
        }
        for (int ch = 0; ch < 3; ++ch) perspective.c0[ch] = c[0][ch];
        perspective.n_up = 0;
        if (3 * static_cast<int64_t>(rmax - rmin) > rs) {  // Frag<2>: N with all the bits it can have
            int32_t m = 0;
            for (int k = 0; k < 3; ++k)
                for (int ch = 0; ch < 3; ++ch) m |= out.buf[k][ch] < 0 ? -out.buf[k][ch] : out.buf[k][ch];
            const int up = m ? clz32(static_cast<uint32_t>(m)) - 4 : 0;  // largest in [2^27, 2^28)
            for (int k = 0; k < 3; ++k)
                for (int ch = 0; ch < 3; ++ch) out.buf[k][ch] = up >= 0 ? out.buf[k][ch] * (1 << up) : out.buf[k][ch] >> -up;
            perspective.n_up = up;
        }
        // e = (rmax - rmin) / (rmax + rmin) as Q30; n steps leave dmax e^(2^n),
        // kept within a sixteenth of a level (2^12 in Q16 levels).
        int n = 1;
        if (small) {  // e <= 2^30: e^2 >> 30 = umul_hi(2 e, 2 e), (dmax e) >> 30 = umul_hi(4 dmax, e)
            uint32_t e = div_by_recip(static_cast<uint32_t>(rmax - rmin), 30, static_cast<uint32_t>(rs), rd);
            for (e = umul_hi(e << 1, e << 1); n < 30 && umul_hi(static_cast<uint32_t>(dmax) << 2, e) > (1u << 12); ++n)
                e = umul_hi(e << 1, e << 1);
        } else {
            uint64_t e = static_cast<uint64_t>(((static_cast<int64_t>(rmax) - rmin) << 30) / rs);
            for (e = (e * e) >> 30; n < 30 && (static_cast<uint64_t>(dmax) * e) >> 30 > (1u << 12); ++n) e = (e * e) >> 30;
        }
        perspective.steps = n;
        // 1/D <= (1 + e) / (1 - e) = rmax / rmin: keep it below 2^30.
        const int64_t ratio = rmax / (rmin > 0 ? rmin : 1) + 1;
        int rf = 28;
        while (rf > 8 && (ratio << rf) >= (int64_t{1} << 30)) --rf;
        perspective.r_frac = rf;
        return 3 * static_cast<int64_t>(rmax - rmin) <= rs ? 1 : 2;  // e <= 1/3
    }
};

}  // namespace qr
