// Stage 3, triangle setup: back-face cull, bounding box, edge functions, and
// the barycentric coordinates' fixed-point form from which every attribute
// (depth and the shader's varyings) is set up as a Plane.
//
// Coverage is exact: screen coordinates snapped to QR_SUBPIXEL_BITS, edge
// functions evaluated exactly at pixel centres, the top-left fill rule (a
// centre on an edge belongs to the triangle only if it is a top or a left
// edge), so triangles sharing an edge cover each pixel once. The edge
// functions are int32 when the bounding box allows ("small" triangles, all of
// the bunny's) and int64 otherwise.
//
// Attributes: a value A is affine in screen space, A = A0 + l1 D1 + l2 D2
// (l1, l2 the barycentric coordinates of vertices 1 and 2, Dk = Ak - A0). At
// the start of each span (traverse.h) it is evaluated from the edge functions
// there; along the span it is stepped by one add per pixel. Both use 16-bit
// operands (32x32->32 products): l as Q15, D cut to 15 bits per triangle, the
// x step of l as a 14-bit mantissa. Along a span l stays in [0, 1], so span
// length * |dl/dx| <= 1 and the stepping error stays below 2^-13 |D| for any
// triangle shape (a sliver too), while the evaluation error is below 2^-14 |D|.
#pragma once
#include <stdint.h>

#include "qraster/fixmath.h"
#include "qraster/pipeline.h"
#include "vertex.h"

namespace qr {
namespace raster {

using vertex::kHalf;
using vertex::kOne;

// What setup needs of a vertex: screen position and depth.
struct Corner {
    int32_t x, y;     // sub-pixels
    uint32_t depth;   // depth_t value
};

inline bool is_top_left(int32_t dx, int32_t dy) { return dy < 0 || (dy == 0 && dx > 0); }

inline int bit_length(uint32_t v) { return v ? 32 - clz32(v) : 0; }

// bit_length(v) for v < 2^15. On ARMv6-M (no CLZ) one test and one byte
// lookup, not clz32_soft's two tests and the test for 0: the M0's frames 0,
// 3 and 6 of pose 0 (diffuse, gouraud, phong) 7.5 k, 5.2 k and 22.2 k
// instructions fewer (mcu-profile).
inline int bit_length15(uint32_t v) {
#if defined(__ARM_ARCH_6M__)
    const uint32_t hi = v >> 8;  // < 2^7
    return hi ? 16 - kClz8.n[hi] : 8 - kClz8.n[v];
#else
    return v ? 32 - clz32(v) : 0;
#endif
}

// One attribute over a triangle, in the units the shader steps it in (the
// values and their differences below 2^30). Values are stepped modulo 2^32
// (uint32): exact wherever the true value fits, i.e. inside the triangle,
// even where gx alone would not.
struct Plane {
    int32_t base;       // value at vertex 0
    int32_t d1, d2;     // (A1 - A0) >> (15 - row_shift), (A2 - A0) >> ...: |d| < 2^15
    int32_t row_shift;  // A = base + ((L1 d1 + L2 d2) >> row_shift), 0..15
    uint32_t gx;        // per-pixel step
};

// The barycentric coordinates (Q15) of a span's first pixel from the edge
// functions there: l1 = (E2 + bias2) / area2, l2 = (E0 + bias0) / area2 as
// ((E + bias) >> shift) * inv >> 15, E_k(x, y) + bias_k = e + x ex + y ey
// (pixel x, y; e the value at pixel (0, 0)). Set up with the triangle
// (Setup::bary): traverse's spans read it there.
struct Bary {
    int32_t e2, ex2, ey2, e0, ex0, ey0;  // E + bias at pixel (0, 0) and the steps
    int shift;
    uint32_t inv;
    int32_t px0, py0;  // the box's corner, for PrecisePlane

    // Modulo 2^32: the terms may not fit int32 for a long thin triangle, the
    // edge value inside it does (setup.cpp's small-triangle bound).
    static uint32_t at(int32_t e, int32_t x, int32_t ex, int32_t y, int32_t ey) {
        return static_cast<uint32_t>(e) + static_cast<uint32_t>(x) * static_cast<uint32_t>(ex) +
               static_cast<uint32_t>(y) * static_cast<uint32_t>(ey);
    }
    int32_t l1(int32_t x, int32_t y) const { return static_cast<int32_t>((at(e2, x, ex2, y, ey2) >> shift) * inv >> 15); }
    int32_t l2(int32_t x, int32_t y) const { return static_cast<int32_t>((at(e0, x, ex0, y, ey0) >> shift) * inv >> 15); }
};

struct Setup {
    int px0, px1, py0, py1;  // pixels, clipped to the target
    bool wide;               // int64 edge functions (traverse finds them from the corners: edge64)
    bool clipped_box;        // the box was cut by the target's edges
    // Edge k runs from vertex k to vertex k+1; E >= 0 inside after the bias
    // (1 where the edge is not top-left, subtracted from E).
    int32_t e[3], ex[3], ey[3];  // at the centre of (px0, py0) (small), and per-pixel steps
    // Barycentrics: l1 = E2 / area2 (edge 2->0, opposite vertex 1), l2 = E0 / area2.
    Bary bary;
    int64_t area2;
    int32_t a1, a2;  // dl1/dx, dl2/dx = a 2^-a_exp, |a| < 2^14
    int a_exp;
    int32_t x0, y0;  // vertex 0, sub-pixels
    int row_first, row_last;  // the box's rows before the target's clip (clip_rows)
};

// A wide triangle's edge k at the centre of pixel (px, py) in 64 bits,
// before the bias, and the bias (traverse: wide triangles are rare).
inline int64_t edge64(const Corner c[3], int k, int px, int py) {
    const Corner& a = c[k];
    const Corner& b = c[k == 2 ? 0 : k + 1];
    return static_cast<int64_t>(b.x - a.x) * (py * kOne + kHalf - a.y) - static_cast<int64_t>(b.y - a.y) * (px * kOne + kHalf - a.x);
}
inline int32_t edge_bias(const Corner c[3], int k) {
    const Corner& a = c[k];
    const Corner& b = c[k == 2 ? 0 : k + 1];
    return is_top_left(b.x - a.x, b.y - a.y) ? 0 : 1;
}

// An attribute for a fragment program that needs its values to full 32-bit
// precision wherever they are (a w ratio of hundreds across the triangle
// leaves the far end's weighted values hundreds of times smaller than the
// near end's): exact 64-bit gradients, value(x, y) = start + gx (x - px0) +
// gy (y - py0) modulo 2^32 with an error of half a unit per step, for
// values below 2^29. Rare, so the setup's 64-bit work does not matter.
struct PrecisePlane {
    uint32_t start, gx, gy;
};

inline PrecisePlane make_precise_plane(const Setup& s, int64_t f0, int64_t f1, int64_t f2) {
    const Recip inv = recip(static_cast<uint64_t>(s.area2));
    const int64_t d1 = f1 - f0, d2 = f2 - f0;
    // l1 = E2 / area2, l2 = E0 / area2; their per-pixel steps are the edges' ex, ey.
    const int64_t gx = mul_recip(d1 * s.ex[2] + d2 * s.ex[0], inv);
    const int64_t gy = mul_recip(d1 * s.ey[2] + d2 * s.ey[0], inv);
    // Start at the first pixel centre; products wrap modulo 2^64, which keeps
    // the low 32 bits exact.
    const int64_t dx0 = static_cast<int64_t>(s.px0) * kOne + kHalf - s.x0, dy0 = static_cast<int64_t>(s.py0) * kOne + kHalf - s.y0;
    const uint64_t off = static_cast<uint64_t>(gx) * static_cast<uint64_t>(dx0) + static_cast<uint64_t>(gy) * static_cast<uint64_t>(dy0) +
                         static_cast<uint64_t>(kHalf);
    const int64_t off_px = static_cast<int64_t>(off) >> kSubpixelBits;
    return {static_cast<uint32_t>(static_cast<uint64_t>(f0) + static_cast<uint64_t>(off_px)), static_cast<uint32_t>(gx),
            static_cast<uint32_t>(gy)};
}

// Cull, box and edges for a triangle in the rasterizer's winding: the mesh's
// corners 0, 2, 1 (kWinding), which a front face runs through counter-clockwise
// on the y-down screen. Returns false (nothing to draw) for a back face, a
// zero-area triangle or an empty box.
bool setup_triangle(const Corner c[3], int rows_lo, int rows_hi, int width, Setup& s);

// A set-up triangle's box clipped to rows [rows_lo, rows_hi) instead of the
// target's it was set up for (another strip of the frame), the edge functions
// moved to its new first row: exactly what setup_triangle would give there.
// False when the box has none of those rows.
inline bool clip_rows(Setup& s, int rows_lo, int rows_hi) {
    const int py0 = s.row_first < rows_lo ? rows_lo : s.row_first;
    const int py1 = s.row_last >= rows_hi ? rows_hi - 1 : s.row_last;
    if (py0 > py1) return false;
    const int32_t dy = py0 - s.py0;
    if (!s.wide)  // (wide: traverse finds its edges at (px0, py0))
        for (int k = 0; k < 3; ++k) s.e[k] += dy * s.ey[k];  // E at a pixel centre of the box: below 2^30 (setup.cpp)
    s.py0 = py0, s.py1 = py1;
    s.bary.py0 = py0;
    return true;
}

// The mesh corner each of the rasterizer's corners is.
constexpr int kWinding[3] = {0, 2, 1};

// g 2^n modulo 2^32 for n in (-256, 256): g << n, 0 from n = 32 on; g >> -n
// (arithmetic), the sign from -n = 32 on. On ARM a shift by a register
// (its low byte) gives both ends by itself, no tests of n's range: make_planes
// in the diffuse frame of pose 0 115,689 -> 107,521 instructions on the M3,
// 181,078 -> 177,207 on the M0 (mcu-profile).
inline uint32_t scale_pow2(int32_t g, int n) {
#if defined(__ARM_ARCH_6M__) || defined(__ARM_ARCH_7M__)
    uint32_t r = static_cast<uint32_t>(g);
    // (Unified syntax, then back to GCC's mode for inline asm.)
    if (n >= 0) __asm__(".syntax unified\n\tlsls %0, %1\n\t.syntax divided" : "+l"(r) : "l"(n) : "cc");
    else __asm__(".syntax unified\n\tasrs %0, %1\n\t.syntax divided" : "+l"(r) : "l"(-n) : "cc");
    return r;
#else
    return n >= 0 ? (n > 31 ? 0u : static_cast<uint32_t>(g) << n) : static_cast<uint32_t>(n < -31 ? g >> 31 : g >> -n);
#endif
}

// The planes of kCount attributes with corner values v[0..2][first ..]
// (|v_k - v_0| < 2^30), one shift for the group: for attributes that share a
// scale (the three colour channels, a vector's components).
template <int kCount>
__attribute__((always_inline)) inline void make_planes(const Setup& s, const int32_t* const v[3], int first, Plane* out) {
    const int32_t* const v0 = v[0] + first;
    const int32_t* const v1 = v[1] + first;
    const int32_t* const v2 = v[2] + first;
    int32_t d1[kCount], d2[kCount];
    uint32_t m = 0;
    for (int j = 0; j < kCount; ++j) {
        d1[j] = v1[j] - v0[j], d2[j] = v2[j] - v0[j];
        m |= static_cast<uint32_t>(d1[j] < 0 ? -d1[j] : d1[j]) | static_cast<uint32_t>(d2[j] < 0 ? -d2[j] : d2[j]);
    }
    const uint32_t top = m >> 15;  // bit_length(m) - 15 bits above 15, if any: no count for m < 2^15
    const int shift = bit_length15(top);  // <= 15
    const int gs = shift - s.a_exp;
    const int32_t a1 = s.a1, a2 = s.a2;
    for (int j = 0; j < kCount; ++j) {
        Plane& p = out[j];
        p.base = v0[j];
        p.d1 = d1[j] >> shift;
        p.d2 = d2[j] >> shift;
        p.row_shift = 15 - shift;
        // gx = a1 D1 + a2 D2 2^-a_exp = (a1 d1 + a2 d2) 2^(shift - a_exp), modulo 2^32
        const int32_t g = a1 * p.d1 + a2 * p.d2;  // |g| < 2^30
        p.gx = scale_pow2(g, gs);
    }
}

// The value at a span start from its barycentrics (Q15).
inline uint32_t plane_at(const Plane& p, int32_t l1, int32_t l2) {
    return static_cast<uint32_t>(p.base + ((l1 * p.d1 + l2 * p.d2) >> p.row_shift));
}

}  // namespace raster
}  // namespace qr
