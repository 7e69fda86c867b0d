// Triangle setup and rasterization (internal to the pipeline).
//
// Coverage: screen coordinates snapped to QR_SUBPIXEL_BITS, edge functions
// evaluated exactly at pixel centres, the top-left fill rule (a centre on an
// edge belongs to the triangle only if it is a top or a left edge), so
// triangles sharing an edge cover each pixel once. Edge functions are 32-bit
// when the bounding box allows and 64-bit otherwise.
//
// Interpolants: every value v is a plane over the screen, stepped in uint32
// arithmetic with 8 guard bits (modular stepping is exact wherever the true
// value fits, i.e. inside the triangle, even where the plane overflows
// outside it). Varyings are perspective-correct:
//     a = a0 + N / D,  N = sum(lambda_i q'_i (a_i - a0)),  D = sum(lambda_i q'_i)
// with q'_i = (1/w_i) / q_ref normalised so that D lies in [1 - e, 1 + e],
// e = (w_max - w_min) / (w_max + w_min). 1/D is found by Newton steps from 1,
// each squaring the error; the setup picks per triangle the fewest steps that
// keep the error under the shader's tolerance (0 steps: affine), so the small,
// nearly fronto-parallel triangles of a mesh pay for no division at all.
#pragma once
#include <stdint.h>

#include "qraster/framebuffer.h"
#include "qraster/pipeline.h"
#include "qraster/q.h"
#include "shaders_cpp/shader.h"

namespace qr {
namespace raster {

constexpr int kOne = 1 << kSubpixelBits;
constexpr int kHalf = kOne >> 1;
constexpr int kGuardBits = 8;                 // fraction bits of stepped values
constexpr int kDepthShift = 32 - QR_DEPTH_BITS;
constexpr int32_t kVaryingLimit = 1 << 21;    // |varying| bound for the perspective form
constexpr int kDFrac = 28;                    // D = q' as Q28 (q' < 2)

struct ScreenVertex {
    int32_t x, y;       // Q.kSubpixelBits
    int32_t w;          // CU, > 0
    Recip rw;           // 1 / w
    uint32_t depth;     // depth << kDepthShift
    const int32_t* varying;
};

struct Plane {  // value(px, py) = start + gx * (px - px0) + gy * (py - py0), modular uint32
    uint32_t start, gx, gy;
};

// The plane through (fixed-point) vertex values f0, f1, f2, given the setup's
// edge steps; values and differences up to 2^32, steps up to 2^28.
struct PlaneSetup {
    int64_t area2;
    Recip inv_area2;
    int64_t a20, a01, b20, b01;  // per-pixel x and y steps of the barycentric numerators of v1, v2
    int64_t dx0, dy0;            // first pixel centre minus vertex 0, subpixels
};

inline Plane make_plane(const PlaneSetup& s, int64_t f0, int64_t f1, int64_t f2) {
    const int64_t d1 = f1 - f0, d2 = f2 - f0;
    const int64_t gx = mul_recip(d1 * s.a20 + d2 * s.a01, s.inv_area2);
    const int64_t gy = mul_recip(d1 * s.b20 + d2 * s.b01, s.inv_area2);
    // Start at the first pixel centre; products wrap modulo 2^64, which keeps
    // the low 32 bits exact (see the header comment).
    const uint64_t off = static_cast<uint64_t>(gx) * static_cast<uint64_t>(s.dx0) +
                         static_cast<uint64_t>(gy) * static_cast<uint64_t>(s.dy0) + static_cast<uint64_t>(kHalf);
    const int64_t off_px = static_cast<int64_t>(off) >> kSubpixelBits;
    return {static_cast<uint32_t>(static_cast<uint64_t>(f0) + static_cast<uint64_t>(off_px)), static_cast<uint32_t>(gx),
            static_cast<uint32_t>(gy)};
}

inline bool is_top_left(int32_t dx, int32_t dy) { return dy < 0 || (dy == 0 && dx > 0); }

// Newton steps for 1/D so that max_delta * e^(2^n) <= tol. Returns -1 if more than 30.
inline int newton_steps(int64_t w_min, int64_t w_max, int64_t max_delta, int64_t tol) {
    const int64_t dw = w_max - w_min, sw = w_max + w_min;
    if (max_delta * dw <= tol * sw) return 0;
    // e in Q30; square it until the bound holds.
    uint64_t e = static_cast<uint64_t>(mul_recip(dw * (int64_t{1} << 30), recip(static_cast<uint64_t>(sw))));
    for (int n = 1; n <= 30; ++n) {
        e = (e * e) >> 30;
        if (static_cast<uint64_t>(max_delta) * e <= static_cast<uint64_t>(tol) << 30) return n;
    }
    return -1;
}

template <typename Shader, typename EdgeT>
struct Rasterizer {
    // Everything the per-pixel loop reads, set up once per triangle.
    EdgeT e0, e1, e2, e0dx, e1dx, e2dx, e0dy, e1dy, e2dy;
    int px0, px1, py0, py1;
    Plane depth, dplane, var[Shader::kVaryings];
    int32_t a0[Shader::kVaryings];
    int steps;     // Newton steps, 0 = affine
    int r_frac;    // fraction bits of r = 1/D
    int32_t d_lo, d_hi;  // D's range over the triangle (its vertex values), inside (0, 2) in Q28

    void draw(Target& t, const Uniforms& u, RenderStats& st) const {
        QR_PROFILE(kStagePixel);
        uint32_t zr = depth.start, dr = dplane.start;
        uint32_t vr[Shader::kVaryings];
        for (int k = 0; k < Shader::kVaryings; ++k) vr[k] = var[k].start;
        EdgeT r0 = e0, r1 = e1, r2 = e2;
        uint32_t fragments = 0, shaded = 0;
        for (int py = py0; py <= py1; ++py) {
            EdgeT c0 = r0, c1 = r1, c2 = r2;
            bool seen = false;
            for (int px = px0; px <= px1; ++px, c0 += e0dx, c1 += e1dx, c2 += e2dx) {
                if ((c0 | c1 | c2) < 0) {
                    if (seen) break;  // convex: the span of this row is over
                    continue;
                }
                seen = true;
                ++fragments;
                const uint32_t n = static_cast<uint32_t>(px - px0);
                const uint32_t z = (zr + depth.gx * n) >> kDepthShift;
                depth_t* zp = t.depth + py * t.width + px;
                if (z >= *zp) continue;
                *zp = static_cast<depth_t>(z);
                ++shaded;
                int32_t v[Shader::kVaryings];
                shade_varyings(vr, dr, n, v);
                qc16_t rgb[3];
                Shader::fragment(u, v, rgb);
                t.color[py * t.width + px] =
                    pack_pixel(Rgb8{colour_to_u8(rgb[0]), colour_to_u8(rgb[1]), colour_to_u8(rgb[2])}, px, py);
            }
            r0 += e0dy;
            r1 += e1dy;
            r2 += e2dy;
            zr += depth.gy;
            dr += dplane.gy;
            for (int k = 0; k < Shader::kVaryings; ++k) vr[k] += var[k].gy;
        }
        st.fragments += fragments;
        st.shaded += shaded;
    }

    void shade_varyings(const uint32_t* vr, uint32_t dr, uint32_t n, int32_t* v) const {
        if (steps == 0) {
            for (int k = 0; k < Shader::kVaryings; ++k)
                v[k] = static_cast<int32_t>(vr[k] + var[k].gx * n + (1u << (kGuardBits - 1))) >> kGuardBits;
            return;
        }
        // r = 1/D by Newton from 1: r <- r (2 - D r), which converges only for
        // 0 < D < 2. Inside the triangle D is a convex combination of its vertex
        // values, but the plane's rounding can carry it a few units past them,
        // and past 2 when w varies by a factor of thousands: hold it to their
        // range (only ever a move towards the exact value).
        int32_t dq = static_cast<int32_t>(dr + dplane.gx * n);  // Q28
        dq = dq < d_lo ? d_lo : dq > d_hi ? d_hi : dq;
        const int64_t d = dq;
        const int64_t one = int64_t{1} << r_frac;
        int64_t r = 2 * one - ((d * one) >> kDFrac);
        for (int i = 1; i < steps; ++i) r = (r * (2 * one - ((d * r) >> kDFrac))) >> r_frac;
        const int shift = r_frac + kGuardBits;
        for (int k = 0; k < Shader::kVaryings; ++k) {
            const int64_t num = static_cast<int32_t>(vr[k] + var[k].gx * n);
            v[k] = a0[k] + static_cast<int32_t>((num * r + (int64_t{1} << (shift - 1))) >> shift);
        }
    }
};

}  // namespace raster
}  // namespace qr
