// Stage 4, traversal: the rows of a set-up triangle, the span of covered
// pixel centres on each row, and the pixel loop (depth test, fragment
// program, store), where every value is stepped by one add per pixel.
//
// Spans of small triangles (int32 edges) are found by stepping the edge
// functions in from both ends of the row's box; wide triangles (int64 edges,
// rare) solve each edge for its crossing instead, so a screen-sized triangle
// costs a division per edge and row, not a test per pixel of its box.
// Rows are clipped to the target's window of rows (framebuffer.h), so the same
// traversal renders a whole frame or one strip of it.
#pragma once
#include <stddef.h>
#include <stdint.h>

#include "qraster/framebuffer.h"
#include "qraster/pipeline.h"
#include "setup.h"
#include "span_armv6m.h"
#include "walk_thumb.h"

namespace qr {
namespace raster {
// Everything here depends on the pixel format (the store): one copy per format.
inline namespace QR_FORMAT_NAMESPACE {

// Depth is stepped as depth << kDepthStep (plus half a unit, so the shift
// rounds), below 2^30 as Plane requires.
constexpr int kDepthStep = 30 - QR_DEPTH_BITS;

// The store: 8-bit levels (any int32) clamped, then the target's format.
#if QR_PIXEL_FORMAT == QR_FMT_RGB565
// RGB565 as three lookups of the rounded 5/6-bit value, already in place.
struct Rgb565Store {
    uint16_t r[256], g[256], b[256];
};
constexpr Rgb565Store make_rgb565_store() {
    Rgb565Store t{};
    for (int v = 0; v < 256; ++v) {
        t.r[v] = static_cast<uint16_t>(kRgb565Tables.to5[v] << 11);
        t.g[v] = static_cast<uint16_t>(kRgb565Tables.to6[v] << 5);
        t.b[v] = kRgb565Tables.to5[v];
    }
    return t;
}
inline constexpr Rgb565Store kRgb565Store = make_rgb565_store();
#endif

inline uint32_t clamp_level(int32_t v) {
#if defined(__ARM_ARCH_6M__)
    // No USAT on ARMv6-M: one unsigned test for the common in-range level.
    return static_cast<uint32_t>(v) <= 255u ? static_cast<uint32_t>(v) : (v < 0 ? 0u : 255u);
#else
    return static_cast<uint32_t>(v < 0 ? 0 : (v > 255 ? 255 : v));
#endif
}

inline pixel_t store(const int32_t rgb[3], int x, int y) {
#if QR_PIXEL_FORMAT == QR_FMT_RGB565
    (void)x, (void)y;
    return static_cast<pixel_t>(kRgb565Store.r[clamp_level(rgb[0])] | kRgb565Store.g[clamp_level(rgb[1])] |
                                kRgb565Store.b[clamp_level(rgb[2])]);
#else
    return pack_pixel(Rgb8{static_cast<uint8_t>(clamp_level(rgb[0])), static_cast<uint8_t>(clamp_level(rgb[1])),
                           static_cast<uint8_t>(clamp_level(rgb[2]))},
                      x, y);
#endif
}

// A span of covered pixel centres on one row.
struct SpanStart {
    int32_t y, x0, x1;
};

// A varying's value at a span's first pixel (x, y) with barycentrics l1, l2.
inline uint32_t start_of(const Plane& p, int32_t l1, int32_t l2, int32_t, int32_t, const struct Bary&) {
    return plane_at(p, l1, l2);
}
inline uint32_t start_of(const PrecisePlane& p, int32_t, int32_t, int32_t x, int32_t y, const struct Bary& b);
inline uint32_t step_of(const Plane& p) { return p.gx; }
inline uint32_t step_of(const PrecisePlane& p) { return p.gx; }

// Frag::kLevels, false where it is not declared: the program writes its
// first three varyings >> 16 as the levels.
template <class F, class = void>
struct WritesLevels {
    static constexpr bool value = false;
};
template <class F>
struct WritesLevels<F, decltype(void(F::kLevels))> {
    static constexpr bool value = F::kLevels;
};

// Frag::kUnitDiffuseSeeds, null where it is not declared: a program whose
// shade is span_armv6m.h's unit_diffuse_spans (PhongFrag<2>), with its seed table.
template <class F, class = void>
struct UnitDiffuseSeeds {
    static constexpr const uint32_t* value = nullptr;
};
template <class F>
struct UnitDiffuseSeeds<F, decltype(void(F::kUnitDiffuseSeeds))> {
    static constexpr const uint32_t* value = F::kUnitDiffuseSeeds;
};

// A fragment program over stepped values: `Frag` has kVaryings and
//   static void shade(const Uniforms&, const typename Frag::Const&, const uint32_t v[], int32_t rgb[3])
// writing 8-bit levels (unclamped). Returns the fragments that failed the depth test.
template <class Frag, class P>
uint32_t run_spans(const SpanStart* __restrict sp, int count, const Bary& bary, const Plane& depth, const P* var,
                   const typename Frag::Const& k, const Uniforms& u, Target& t, uint32_t& fragments) {
    constexpr int N = Frag::kVaryings;
    const P* __restrict pl = var;
    const Plane* __restrict dpp = &depth;
    const Plane& dp = *dpp;
    depth_t* const depth_base = t.depth - t.row0 * t.width;
    const int width = t.width;
    const intptr_t colour_from_depth = reinterpret_cast<uint8_t*>(t.color) - reinterpret_cast<uint8_t*>(t.depth);
    uint32_t hidden = 0;
    const Bary& b = bary;
    // A program without varyings (a flat colour) and a store that ignores x, y:
    // the pixel once for the triangle.
    constexpr bool kFlat = N == 0 && sizeof(pixel_t) == sizeof(depth_t) && QR_PIXEL_FORMAT != QR_FMT_GRAY4;
    [[maybe_unused]] pixel_t flat{};
    if constexpr (kFlat) {
        int32_t rgb[3];
        const uint32_t none[1] = {0};
        Frag::shade(u, k, none, rgb);
        flat = store(rgb, 0, 0);
    }
#if defined(QR_SPAN_ARMV6M)
    // On the Cortex-M0 the per-vertex modes' colour, a flat program and the
    // Phong mode's unit diffuse one: every span, its start and its pixels, in
    // span_armv6m.h.
    constexpr bool kLevelAsm = WritesLevels<Frag>::value && N == 3 && !Frag::kPrecise;  // P is Plane
    constexpr bool kUnitDiffuse = UnitDiffuseSeeds<Frag>::value != nullptr && N == 6 && !Frag::kPrecise;
    if constexpr (kLevelAsm || kFlat || kUnitDiffuse) {
        static_assert(kDepthStep == 14, "level_spans shifts the depth by 14");
        static_assert(sizeof(SpanStart) == 12 && offsetof(SpanStart, x1) == 8, "SpanStart as level_spans reads it");
        static_assert(offsetof(Bary, e2) == 0 && offsetof(Bary, ex2) == 4 && offsetof(Bary, ey2) == 8 &&
                          offsetof(Bary, e0) == 12 && offsetof(Bary, ex0) == 16 && offsetof(Bary, ey0) == 20 &&
                          offsetof(Bary, shift) == 24 && offsetof(Bary, inv) == 28,
                      "Bary as level_spans reads it");
        static_assert(sizeof(Plane) == 20 && offsetof(Plane, d1) == 4 && offsetof(Plane, d2) == 8 &&
                          offsetof(Plane, row_shift) == 12 && offsetof(Plane, gx) == 16,
                      "Plane as level_spans reads it");
        if (count <= 0) return 0;
        if constexpr (kUnitDiffuse) {
            static_assert(offsetof(MaterialLevels, ambient) == 0 && offsetof(MaterialLevels, diffuse) == 12 &&
                              offsetof(MaterialLevels, diffuse_shift) == 36,
                          "MaterialLevels as unit_diffuse_spans reads it");
            UnitDiffuseJob job{{sp, count, &b, &dp, pl, reinterpret_cast<uint8_t*>(depth_base), 2 * width,
                                static_cast<int32_t>(colour_from_depth), 0, fragments, kRgb565Tables.to5, kRgb565Tables.to6},
                               UnitDiffuseSeeds<Frag>::value,
                               &u.material};
            unit_diffuse_spans(&job);
            fragments = job.level.fragments;
            return job.level.hidden;
        } else {
            // Field by field: GCC's aggregate initialisation of this one
            // zeroed 32 of its bytes with a call of memset first (53
            // instructions a flat triangle on the M0: 34 k in the gouraud
            // frame of pose 0).
            LevelJob job;
            job.span = sp, job.count = count, job.bary = &b, job.depth = &dp;
            job.levels = kLevelAsm ? pl : nullptr;
            job.depth_row0 = reinterpret_cast<uint8_t*>(depth_base), job.row_bytes = 2 * width;
            job.colour_offset = static_cast<int32_t>(colour_from_depth), job.hidden = 0, job.fragments = fragments;
            job.to5 = kLevelAsm ? kRgb565Tables.to5 : nullptr, job.to6 = kLevelAsm ? kRgb565Tables.to6 : nullptr;
            if constexpr (kLevelAsm) {
                level_spans(&job);
            } else {
                uint16_t value;
                __builtin_memcpy(&value, &flat, 2);
                flat_spans(&job, value);
            }
            fragments = job.fragments;
            return job.hidden;
        }
    }
#endif
    for (; count > 0; --count, ++sp) {
        const int32_t y = sp->y, x0 = sp->x0, x1 = sp->x1;
        fragments += static_cast<uint32_t>(x1 - x0 + 1);
        const int32_t l1 = b.l1(x0, y), l2 = b.l2(x0, y);
        uint32_t v[N > 0 ? N : 1];
        for (int i = 0; i < N; ++i) v[i] = start_of(pl[i], l1, l2, x0, y, b);
        uint32_t z = plane_at(dp, l1, l2);
        depth_t* const row = depth_base + y * width;
        depth_t* zb = row + x0;
        depth_t* const end = row + x1;
        for (;;) {
            const uint32_t zz = z >> kDepthStep;
            if (zz < *zb) {
                *zb = static_cast<depth_t>(zz);
                if constexpr (kFlat) {
                    *reinterpret_cast<pixel_t*>(reinterpret_cast<uint8_t*>(zb) + colour_from_depth) = flat;
                } else {
                    int32_t rgb[3];
                    Frag::shade(u, k, v, rgb);
                    if constexpr (sizeof(pixel_t) == sizeof(depth_t) && QR_PIXEL_FORMAT != QR_FMT_GRAY4) {
                        // The colour plane at the depth pointer's offset: one pointer steps both.
                        *reinterpret_cast<pixel_t*>(reinterpret_cast<uint8_t*>(zb) + colour_from_depth) = store(rgb, 0, 0);
                    } else {
                        const int x = static_cast<int>(zb - row);
                        t.color[(y - t.row0) * width + x] = store(rgb, x, y);
                    }
                }
            } else {
                ++hidden;
            }
            if (zb == end) break;
            ++zb;
            z += dp.gx;
            for (int i = 0; i < N; ++i) v[i] += step_of(pl[i]);
        }
    }
    return hidden;
}

// The spans of rows [y0, y1] of a small triangle by testing all three
// edges from both ends of the box: for rows through a vertex, where a pixel
// centre may lie on an edge the walker below does not follow.
inline bool full_span(const Setup& s, const int32_t r[3], int32_t& xl_out, int32_t& xr_out, int32_t c_out[3]) {
    const int32_t ex0 = s.ex[0], ex1 = s.ex[1], ex2 = s.ex[2];
    int32_t c0 = r[0], c1 = r[1], c2 = r[2];
    int xl = s.px0;
    while ((c0 | c1 | c2) < 0) {
        if (xl == s.px1) return false;
        ++xl, c0 += ex0, c1 += ex1, c2 += ex2;
    }
    const int32_t wb = s.px1 - xl;
    int32_t d0 = c0 + ex0 * wb, d1 = c1 + ex1 * wb, d2 = c2 + ex2 * wb;
    int xr = s.px1;
    while ((d0 | d1 | d2) < 0) --xr, d0 -= ex0, d1 -= ex1, d2 -= ex2;
    xl_out = xl, xr_out = xr;
    c_out[0] = c0, c_out[1] = c1, c_out[2] = c2;
    return true;
}

// The spans of a small triangle, row by row from the top. Between the rows
// through its vertices every row is bounded by one left edge (E rising to
// the right) and one right edge, the ones spanning that row: above the
// middle vertex the two edges at the top vertex, below it the two at the
// bottom vertex. The third edge is positive on the whole row inside them (a
// line through an edge of a convex polygon has the polygon on one side,
// touching it only along the edge). Each boundary moves by its edge's slope
// from row to row, so it is found from the previous row's by stepping that
// edge's function alone: exact, like the full test, and a step or two per
// row. Rows through a vertex, where a pixel centre may lie on the edge not
// followed, get the full test.
struct Walker {
    const Setup* setup;
    // The next span: a pointer, not a count (the count back from a pointer
    // divided by 12 at every half: M3 half_inside 283 k -> 263 k instructions
    // in the gouraud frame of pose 0, mcu-profile).
    SpanStart* o;

    void vertex_row(int y) {
        const Setup& s = *setup;
        const int32_t dy = y - s.py0;
        const int32_t r[3] = {s.e[0] + dy * s.ey[0], s.e[1] + dy * s.ey[1], s.e[2] + dy * s.ey[2]};
        int32_t xl, xr, cc[3];
        if (full_span(s, r, xl, xr, cc)) *o++ = SpanStart{y, xl, xr};
    }

    // Rows [y0, y1] between vertex rows, bounded by edges el (left) and er
    // (right): both boundaries at the first row's ends of the box, and each
    // edge's steps. Everything the row loops read is in locals.
    struct Bounds {
        int32_t exl, exr, eyl, eyr, cl, cr;
        int xl, xr;
        Bounds(const Setup& s, int y0, int el, int er)
            : exl(s.ex[el]), exr(s.ex[er]), eyl(s.ey[el]), eyr(s.ey[er]),
              cl(s.e[el] + (y0 - s.py0) * eyl), cr(s.e[er] + (y0 - s.py0) * eyr + exr * (s.px1 - s.px0)),
              xl(s.px0), xr(s.px1) {}
    };

    // The box was clipped to the target, so a boundary may lie outside it:
    // every step bounded, both directions tested each row.
    void half_clipped(int y0, int y1, int el, int er) {
        if (y0 > y1) return;
        const Setup& s = *setup;
        const int px0 = s.px0, px1 = s.px1;
        Bounds b(s, y0, el, er);
        SpanStart* o = this->o;
        for (int y = y0, rows = y1 - y0 + 1;; ++y) {
            // Left boundary: the first x with E_l >= 0; right: the last with E_r >= 0.
            while (b.cl < 0 && b.xl < px1) ++b.xl, b.cl += b.exl;
            while (b.xl > px0 && b.cl - b.exl >= 0) --b.xl, b.cl -= b.exl;
            while (b.cr < 0 && b.xr > px0) --b.xr, b.cr -= b.exr;
            while (b.xr < px1 && b.cr + b.exr >= 0) ++b.xr, b.cr += b.exr;
            if (b.xl <= b.xr && b.cl >= 0 && b.cr >= 0) *o++ = SpanStart{y, b.xl, b.xr};
            if (--rows == 0) break;
            b.cl += b.eyl, b.cr += b.eyr;
        }
        this->o = o;
    }

    // A box that holds the triangle: each boundary is inside it and moves
    // one way only (an edge is straight), the left one leftwards when E_l
    // grows down the rows (eyl > 0), the right one rightwards when E_r does
    // (eyr > 0). The first row walks both in from the box's ends, every later
    // row steps each boundary in its one direction: two loop tests a row.
    template <bool kLeftOut, bool kRightOut>
    void half_monotone(int y0, int y1, int el, int er) {
        if (y0 > y1) return;
        const Setup& s = *setup;
        Bounds b(s, y0, el, er);
        int32_t cl = b.cl, cr = b.cr;
        int xl = b.xl, xr = b.xr;
        const int32_t exl = b.exl, exr = b.exr, eyl = b.eyl, eyr = b.eyr;
        while (cl < 0) ++xl, cl += exl;
        while (cr < 0) --xr, cr -= exr;
        SpanStart* o = this->o;
        for (int y = y0, rows = y1 - y0 + 1;; ++y) {
            if (xl <= xr) *o++ = SpanStart{y, xl, xr};
            if (--rows == 0) break;
            cl += eyl, cr += eyr;
            if (kLeftOut) {
                while (cl - exl >= 0) --xl, cl -= exl;
            } else {
                while (cl < 0) ++xl, cl += exl;
            }
            if (kRightOut) {
                while (cr + exr >= 0) ++xr, cr += exr;
            } else {
                while (cr < 0) --xr, cr -= exr;
            }
        }
        this->o = o;
    }
    void half_inside(int y0, int y1, int el, int er) {
#if defined(QR_WALK_THUMB)
        const Setup& s = *setup;
        // On the Cortex-M0 and M3 in walk_thumb.h (the C++ below is its reference in
        // firmware.mps2.m0.walk).
        static_assert(sizeof(void*) == 4 && offsetof(Walker, setup) == 0 && offsetof(Walker, o) == 4,
                      "Walker as walk_rows and walk_triangle read it");
        static_assert(offsetof(Setup, px0) == 0 && offsetof(Setup, px1) == 4 && offsetof(Setup, py0) == 8 &&
                          offsetof(Setup, py1) == 12 && offsetof(Setup, e) == 20 &&
                          offsetof(Setup, ex) == offsetof(Setup, e) + 12 &&
                          offsetof(Setup, ey) == offsetof(Setup, e) + 24,
                      "Setup as walk_rows and walk_triangle read it");
        if (y0 <= y1) walk_rows(this, y0, y1, &s.e[el], &s.e[er]);
#else
        half_inside_cpp(y0, y1, el, er);
#endif
    }
    void half_inside_cpp(int y0, int y1, int el, int er) {
        const Setup& s = *setup;
        const bool lo = s.ey[el] > 0, ro = s.ey[er] > 0;
        if (lo) {
            if (ro) half_monotone<true, true>(y0, y1, el, er);
            else half_monotone<true, false>(y0, y1, el, er);
        } else {
            if (ro) half_monotone<false, true>(y0, y1, el, er);
            else half_monotone<false, false>(y0, y1, el, er);
        }
    }
};

// Rows of pixel centres strictly between sub-pixel heights a < b, clipped to [lo, hi].
inline void rows_between(int32_t a, int32_t b, int lo, int hi, int& y0, int& y1) {
    // centre y*256 + 128 > a  <=>  y > (a - 128) / 256
    y0 = ((a - kHalf) >> kSubpixelBits) + 1;
    y1 = ((b - kHalf - 1) >> kSubpixelBits);
    y0 = y0 < lo ? lo : y0;
    y1 = y1 > hi ? hi : y1;
}

constexpr int kWalkRows = 32;  // the walker's rows per triangle (taller small ones take the full test per row)

// W: Walker, or a type with its members (firmware.mps2.m0.walk's C++ walker).
template <class W>
inline void walk(W& w, const Corner c[3], bool bounded) {
    const Setup& s = *w.setup;
    // top t, middle m, bottom b by y (ties in any order: their rows are vertex rows).
    int t = 0, b = 0;
    for (int k = 1; k < 3; ++k) {
        t = c[k].y < c[t].y ? k : t;
        b = c[k].y >= c[b].y ? k : b;
    }
    if (t == b) b = t == 0 ? 1 : 0;
    const int m = 3 - t - b;
    const int tp = t == 0 ? 2 : t - 1, bp = b == 0 ? 2 : b - 1;  // the edges arriving at t and b
    int y0, y1;
    if (((c[0].y - kHalf) & (kOne - 1)) && ((c[1].y - kHalf) & (kOne - 1)) && ((c[2].y - kHalf) & (kOne - 1))) {
        // No corner on a row of pixel centres (a corner lies on one at 1 in 256 of
        // the sub-pixel rows): no vertex rows to test in full.
        rows_between(c[t].y, c[m].y, s.py0, s.py1, y0, y1);
        if (bounded) w.half_clipped(y0, y1, tp, t);
        else w.half_inside(y0, y1, tp, t);
        rows_between(c[m].y, c[b].y, s.py0, s.py1, y0, y1);
        if (bounded) w.half_clipped(y0, y1, b, bp);
        else w.half_inside(y0, y1, b, bp);
        return;
    }
    int vrow[3];
    for (int k = 0; k < 3; ++k) vrow[k] = ((c[k].y - kHalf) & (kOne - 1)) ? -1 : (c[k].y - kHalf) >> kSubpixelBits;
    auto on = [&](int y) { return y >= s.py0 && y <= s.py1; };
    if (on(vrow[t])) w.vertex_row(vrow[t]);
    rows_between(c[t].y, c[m].y, s.py0, s.py1, y0, y1);
    if (bounded) w.half_clipped(y0, y1, tp, t);  // above the middle vertex: the edges at the top vertex
    else w.half_inside(y0, y1, tp, t);
    if (on(vrow[m]) && vrow[m] != vrow[t]) w.vertex_row(vrow[m]);
    rows_between(c[m].y, c[b].y, s.py0, s.py1, y0, y1);
    if (bounded) w.half_clipped(y0, y1, b, bp);  // below: the edges at the bottom vertex
    else w.half_inside(y0, y1, b, bp);
    if (on(vrow[b]) && vrow[b] != vrow[m] && vrow[b] != vrow[t]) w.vertex_row(vrow[b]);
}

// The spans of a small triangle (what traverse stores): walk; on the M0 and M3 a
// triangle inside its box and without vertex rows (1544 of the 1557 walked
// in the gouraud frame of pose 0) whole in walk_thumb.h.
inline void find_spans(Walker& w, const Corner c[3], bool bounded) {
#if defined(QR_WALK_THUMB)
    // (It reads the corners as 8 sub-pixel bits: other QR_SUBPIXEL_BITS take walk.)
    static_assert(sizeof(Corner) == 12 && offsetof(Corner, y) == 4, "Corner as walk_triangle reads it");
    if constexpr (kSubpixelBits == 8)
        if (!bounded && walk_triangle(&w, c)) return;
#endif
    walk(w, c, bounded);
}

inline uint32_t start_of(const PrecisePlane& p, int32_t, int32_t, int32_t x, int32_t y, const Bary& b) {
    return p.start + static_cast<uint32_t>(x - b.px0) * p.gx + static_cast<uint32_t>(y - b.py0) * p.gy;
}

template <class Frag, class P>
void traverse(const Setup& s, const Corner corners[3], const Plane& depth, const P* var,
              const typename Frag::Const& k, const Uniforms& u, Target& t, RenderStats& st) {
    uint32_t fragments = 0, hidden = 0;
    if (!s.wide && s.py1 - s.py0 < kWalkRows) {
        SpanStart spans[kWalkRows];
        Walker w{&s, spans};
        find_spans(w, corners, s.clipped_box);
        hidden = run_spans<Frag, P>(spans, static_cast<int>(w.o - spans), s.bary, depth, var, k, u, t, fragments);
    } else if (!s.wide) {
        // A tall small triangle: the walker's rows in passes of kWalkRows.
        int32_t r[3] = {s.e[0], s.e[1], s.e[2]};
        SpanStart spans[kWalkRows];
        for (int y = s.py0; y <= s.py1;) {
            int n = 0;
            for (; y <= s.py1 && n < kWalkRows; ++y, r[0] += s.ey[0], r[1] += s.ey[1], r[2] += s.ey[2]) {
                int32_t xl, xr, cc[3];
                if (full_span(s, r, xl, xr, cc)) spans[n++] = SpanStart{y, xl, xr};
            }
            hidden += run_spans<Frag, P>(spans, n, s.bary, depth, var, k, u, t, fragments);
        }
    } else {
        const int32_t bias[3] = {edge_bias(corners, 0), edge_bias(corners, 1), edge_bias(corners, 2)};
        int64_t r[3];
        for (int k2 = 0; k2 < 3; ++k2) r[k2] = edge64(corners, k2, s.px0, s.py0) - bias[k2];
        for (int y = s.py0; y <= s.py1; ++y) {
            // Each edge bounds the row on one side: E(x) = r + ex (x - px0) >= 0.
            int64_t lo = s.px0, hi = s.px1;
            for (int k2 = 0; k2 < 3; ++k2) {
                const int64_t ex = s.ex[k2], e = r[k2];
                if (ex > 0) {
                    if (e < 0) lo = lo > s.px0 + (-e + ex - 1) / ex ? lo : s.px0 + (-e + ex - 1) / ex;
                } else if (ex < 0) {
                    if (e < 0) hi = -1;
                    else hi = hi < s.px0 + e / -ex ? hi : s.px0 + e / -ex;
                } else if (e < 0) {
                    hi = -1;
                }
            }
            if (lo <= hi) {
                const int xl = static_cast<int>(lo), xr = static_cast<int>(hi);
                const int64_t off = xl - s.px0;
                Bary b = s.bary;  // the row's start from the int64 edges, already shifted
                b.e2 = static_cast<int32_t>((r[2] + s.ex[2] * off + bias[2]) >> s.bary.shift), b.ex2 = 0, b.ey2 = 0;
                b.e0 = static_cast<int32_t>((r[0] + s.ex[0] * off + bias[0]) >> s.bary.shift), b.ex0 = 0, b.ey0 = 0;
                b.shift = 0;
                const SpanStart one{y, xl, xr};
                hidden += run_spans<Frag, P>(&one, 1, b, depth, var, k, u, t, fragments);
            }
            for (int k2 = 0; k2 < 3; ++k2) r[k2] += s.ey[k2];
        }
    }
    st.fragments += fragments;
    st.shaded += fragments - hidden;
}

}  // namespace QR_FORMAT_NAMESPACE
}  // namespace raster
}  // namespace qr
