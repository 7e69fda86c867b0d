// Stage 1, the vertex stage: object space (MU) to camera space, the clip
// outcode, and the projection to sub-pixel screen coordinates and depth.
// Per-frame constants come from make_view (64-bit allowed: once a frame);
// per-vertex work uses 32x32->32 products and umul_hi/smul_hi only (and,
// where one instruction does it, the transform's 32x32->64 multiply-accumulates).
#pragma once
#include <stddef.h>
#include <stdint.h>

#include "qraster/clip.h"
#include "qraster/fixmath.h"
#include "qraster/framebuffer.h"
#include "qraster/pipeline.h"
#include "qraster/scene.h"

namespace qr {
namespace vertex {

constexpr int kOne = 1 << kSubpixelBits;  // one pixel in sub-pixels
constexpr int kHalf = kOne >> 1;

// Object (MU) to camera (MU) space for int32 positions with |p| < 2^23 and
// 32x32->32 products only. The Q2.30 rotation is split as R = Rh 2^15 + Rl
// (Rh Q15, |Rl| <= 2^14) and p = ph 2^8 + pl (pl in [0, 256)); the product
// Rl pl (below 0.02 MU) is dropped, everything else kept, so the result is
// within 0.03 MU of the exact rounding (far below a sub-pixel, 2^8 MU).
// The form of ARMv6-M (no 32x32->64 product); TransformWide gives the same bits.
struct TransformHalves {
    int32_t rh[3][3], rl[3][3];  // at 0 and 36 (apply_thumb's offsets)
    int32_t t[3];                // MU (saturated to int32), at 72

#if defined(__ARM_ARCH_6M__) && defined(__GNUC__)
    __attribute__((always_inline)) Vec3i apply(const Vec3i& p) const { return apply_thumb(p); }
#else
    __attribute__((always_inline)) Vec3i apply(const Vec3i& p) const { return apply_cpp(p); }
#endif

    __attribute__((always_inline)) Vec3i apply_cpp(const Vec3i& p) const {
        const int32_t ph[3] = {p.x >> 8, p.y >> 8, p.z >> 8};
        const uint32_t pu[3] = {static_cast<uint32_t>(p.x), static_cast<uint32_t>(p.y), static_cast<uint32_t>(p.z)};
        int32_t r[3];
        for (int i = 0; i < 3; ++i) {
            const int32_t a = rh[i][0] * ph[0] + rh[i][1] * ph[1] + rh[i][2] * ph[2];  // |a| < 2^30.8
            const int32_t c = rl[i][0] * ph[0] + rl[i][1] * ph[1] + rl[i][2] * ph[2];  // < 2^30.6
            // R p / 2^30 = a / 2^7 + b / 2^15 + c / 2^22, b = Rh pl < 2^24.6:
            // frac = ((a & 127) << 8) + b + (c >> 7). Its first two terms are
            // 2^8 a + b - 2^15 (a >> 7) = Rh p - 2^15 (a >> 7), which fits
            // int32, so Rh p modulo 2^32 gives them (p itself, not pl; no mask).
            const uint32_t s = static_cast<uint32_t>(rh[i][0]) * pu[0] + static_cast<uint32_t>(rh[i][1]) * pu[1] +
                               static_cast<uint32_t>(rh[i][2]) * pu[2];  // Rh p modulo 2^32
            const int32_t h = a >> 7;
            const int32_t frac = static_cast<int32_t>(s - (static_cast<uint32_t>(h) << 15)) + (c >> 7);
            // (frac + 2^14) >> 15 as ((frac >> 14) + 1) >> 1, the same floor
            // without the constant (two Thumb-1 instructions a row to build).
            r[i] = h + (((frac >> 14) + 1) >> 1) + t[i];
        }
        return {r[0], r[1], r[2]};
    }

#if defined(__ARM_ARCH_6M__) && defined(__GNUC__)
    // apply_cpp in Thumb-1, the same operations modulo 2^32 in the same
    // order of terms: column by column, ph_j (then p_j) in r5 kept across
    // the three rows' products, so no product needs a copy of an operand
    // (MULS overwrites one); a in r2-r4, c and then frac in r8-r10. GCC's code
    // took about 153 instructions a vertex, this 126 (M0 gouraud frame 3:
    // TransformHalves::apply 146 k -> 122 k, frame 4.148 -> 4.106 M,
    // mcu-profile). r7 is not used.
    __attribute__((always_inline)) Vec3i apply_thumb(const Vec3i& p) const {
        register const TransformHalves* r0 __asm("r0") = this;
        register const Vec3i* r1 __asm("r1") = &p;
        register int32_t r2 __asm("r2"), r3 __asm("r3"), r4 __asm("r4");
#define QR_TH_COLUMN(P, RH0, RH1, RH2, RL0, RL1, RL2)                  \
        "ldr r5, [r1, #" P "]\n\t"                                       \
        "asrs r5, r5, #8\n\t"                                            \
        "ldr r6, [r0, #" RH0 "]\n\t" "muls r6, r5\n\t" "adds r2, r2, r6\n\t" \
        "ldr r6, [r0, #" RL0 "]\n\t" "muls r6, r5\n\t" "add r8, r6\n\t"      \
        "ldr r6, [r0, #" RH1 "]\n\t" "muls r6, r5\n\t" "adds r3, r3, r6\n\t" \
        "ldr r6, [r0, #" RL1 "]\n\t" "muls r6, r5\n\t" "add r9, r6\n\t"      \
        "ldr r6, [r0, #" RH2 "]\n\t" "muls r6, r5\n\t" "adds r4, r4, r6\n\t" \
        "ldr r6, [r0, #" RL2 "]\n\t" "muls r6, r5\n\t" "add r10, r6\n\t"
#define QR_TH_FRAC(A, C)                                                 \
        "asrs " A ", " A ", #7\n\t"             /* h = a >> 7 */            \
        "mov r6, " C "\n\t" "asrs r6, r6, #7\n\t" /* c >> 7 */             \
        "lsls r5, " A ", #15\n\t" "subs r6, r6, r5\n\t" "mov " C ", r6\n\t"
#define QR_TH_S(P, RH0, RH1, RH2)                                        \
        "ldr r5, [r1, #" P "]\n\t"                                       \
        "ldr r6, [r0, #" RH0 "]\n\t" "muls r6, r5\n\t" "add r8, r6\n\t"      \
        "ldr r6, [r0, #" RH1 "]\n\t" "muls r6, r5\n\t" "add r9, r6\n\t"      \
        "ldr r6, [r0, #" RH2 "]\n\t" "muls r6, r5\n\t" "add r10, r6\n\t"
#define QR_TH_ROUND(A, C, T)                                             \
        "mov r6, " C "\n\t" "asrs r6, r6, #14\n\t" "adds r6, r6, #1\n\t"   \
        "asrs r6, r6, #1\n\t" "adds " A ", " A ", r6\n\t"                    \
        "ldr r6, [r0, #" T "]\n\t" "adds " A ", " A ", r6\n\t"
        __asm(".syntax unified\n\t"
              // the first column starts the sums
              "ldr r5, [r1, #0]\n\t"
              "asrs r5, r5, #8\n\t"
              "ldr r2, [r0, #0]\n\t" "muls r2, r5\n\t"
              "ldr r6, [r0, #36]\n\t" "muls r6, r5\n\t" "mov r8, r6\n\t"
              "ldr r3, [r0, #12]\n\t" "muls r3, r5\n\t"
              "ldr r6, [r0, #48]\n\t" "muls r6, r5\n\t" "mov r9, r6\n\t"
              "ldr r4, [r0, #24]\n\t" "muls r4, r5\n\t"
              "ldr r6, [r0, #60]\n\t" "muls r6, r5\n\t" "mov r10, r6\n\t"
              QR_TH_COLUMN("4", "4", "16", "28", "40", "52", "64")
              QR_TH_COLUMN("8", "8", "20", "32", "44", "56", "68")
              // frac without Rh p: (c >> 7) - 2^15 h
              QR_TH_FRAC("r2", "r8") QR_TH_FRAC("r3", "r9") QR_TH_FRAC("r4", "r10")
              // + Rh p modulo 2^32
              QR_TH_S("0", "0", "12", "24") QR_TH_S("4", "4", "16", "28") QR_TH_S("8", "8", "20", "32")
              // h + (((frac >> 14) + 1) >> 1) + t
              QR_TH_ROUND("r2", "r8", "72") QR_TH_ROUND("r3", "r9", "76") QR_TH_ROUND("r4", "r10", "80")
              ".syntax divided\n\t"
              : "=&l"(r2), "=&l"(r3), "=&l"(r4)
              : "l"(r0), "l"(r1)
              : "r5", "r6", "r8", "r9", "r10", "cc", "memory");  // reads *this and p
#undef QR_TH_COLUMN
#undef QR_TH_FRAC
#undef QR_TH_S
#undef QR_TH_ROUND
        return {r2, r3, r4};
    }
#endif
};
static_assert(offsetof(TransformHalves, rl) == 36 && offsetof(TransformHalves, t) == 72, "apply_thumb's offsets");

// TransformHalves' bits in 32x32->64 multiply-accumulates (one SMLAL each on
// ARMv7-M). With S = 2^8 a + b = Rh p, its result is floor((S + floor(c / 2^7)
// + 2^14) / 2^15) + t = floor((2^7 S + c + 2^21) / 2^22) + t (nested floors),
// and 2^7 S + c = R ph + 2^7 Rh pl (R = Rh 2^15 + Rl): one 64-bit sum of six
// products, started at t 2^22 + 2^21.
// M3 gouraud frame 3: the transform 100 k -> 56 k instructions (mcu-profile).
struct TransformWide {
    int32_t r[3][3];    // R, Q2.30
    int32_t rh7[3][3];  // Rh 2^7
    int64_t base[3];    // t 2^22 + 2^21 (t in MU, saturated to int32)

    __attribute__((always_inline)) Vec3i apply(const Vec3i& p) const {
        const int32_t ph[3] = {p.x >> 8, p.y >> 8, p.z >> 8};
        const int32_t pl[3] = {p.x & 255, p.y & 255, p.z & 255};
        int32_t out[3];
        for (int i = 0; i < 3; ++i) {
            int64_t acc = base[i];
            for (int j = 0; j < 3; ++j) acc += static_cast<int64_t>(r[i][j]) * ph[j];
            for (int j = 0; j < 3; ++j) acc += static_cast<int64_t>(rh7[i][j]) * pl[j];
            out[i] = static_cast<int32_t>(acc >> 22);
        }
        return {out[0], out[1], out[2]};
    }
};

#if defined(__ARM_ARCH_6M__)
using Transform = TransformHalves;
#else
using Transform = TransformWide;
#endif

// The transform's rotation split as above and its translation saturated to int32 (once a frame).
void set_transform(const RigidTransform& o2c, TransformHalves& t);
void set_transform(const RigidTransform& o2c, TransformWide& t);

// A positive quantity as a normalised 32-bit mantissa: v = m * 2^e, m in [2^31, 2^32).
struct Mantissa {
    uint32_t m;
    int32_t e;
};

struct View {
    Transform object_to_camera;
    Mantissa focal;            // focal length in sub-pixels
    int64_t f_q16;             // focal length in pixels, Q16
    int32_t cx, cy;            // screen centre, sub-pixels
    int32_t znear;             // CU
    int32_t depth_near;        // CU: the scene's bounding spheres in depth (>= znear)
    Mantissa depth_k;          // kDepthMax * far / (far - near)
    int32_t guard_lo_x, guard_hi_x, guard_lo_y, guard_hi_y;  // sub-pixels
    ClipPlanes planes;         // the same guard band in camera space, for the clipper
    bool outcodes;             // false: every vertex of the mesh is inside the guard band and beyond znear
    int width, height;
};

// The vertex after the stage, in the caller's workspace (pipeline.h). The
// record of a vertex not projected (outcode != 0) holds only w and outcode.
struct Record {
    int32_t x, y;     // screen, sub-pixels
    int32_t w;        // CU, w = -z
    uint32_t rw;      // 1/w = rw * 2^-(rw_shift), rw in [2^31, 2^32)
    depth_t depth;    // 0 = nearest
    uint8_t outcode;  // clip planes the vertex is outside of (bit 0: near)
    uint8_t rw_shift_state;  // bits 2-7: rw_shift (32..63); bits 0-1: kProjected / kLit
};
static_assert(sizeof(Record) == (QR_DEPTH_BITS == 16 ? 20 : 24), "Record layout");
constexpr uint8_t kProjected = 0x01, kLit = 0x02, kStateMask = 0x03;

// The shift above the flags: one shift to read, where shift - 32 below them
// took a mask and an add, three instructions on ARMv6-M (shader_in reads it
// for every corner: gouraud frame 3 M0 4.202 -> 4.185 M, M3 2.784 -> 2.781 M
// instructions, mcu-profile).
inline int rw_shift(const Record& r) { return r.rw_shift_state >> 2; }

// x * 2^s for s of either sign (s <= 31), arithmetic.
inline int32_t shift_by(int32_t x, int s) { return s >= 0 ? x * (1 << s) : x >> -s; }

// The w range (CU) the frame's depth maps: every object's bounding sphere,
// from znear on, so the objects share one depth buffer. Once a frame.
struct DepthRange {
    int64_t near, far;  // znear <= near < far
};
DepthRange depth_range(const FixedScene& s, const SceneGraph& g);

// The view of object m of scene s, its depth mapped onto depth.
View make_view(const FixedScene& s, const FixedMesh& m, const SceneGraph& g, const DepthRange& depth, int width,
               int height);

// f x / w in sub-pixels for f / w = 2 kp 2^-kshift (out of line: project's
// rare path, for a kshift outside 34..62 or a saturating x): x normalised to 31 bits,
// its product with kp rounded; saturated (and `wide` set) where it passes
// 2^31, far outside the guard band, so that the outcode stays right.
__attribute__((noinline)) inline int32_t project_axis(int32_t x, int32_t kp, int kshift, bool& wide) {
    const uint32_t ax = static_cast<uint32_t>(x < 0 ? -static_cast<int64_t>(x) : x);
    if (ax == 0) return 0;
    const int up = clz32(ax) - 1;  // |x << up| in [2^30, 2^31)
    const int32_t p = smul_hi(x * (1 << up), kp);  // x k / 2^33 scaled
    // x f / w = p 2^(33 - up - kshift)
    const int e = kshift + up - 33;  // right shift
    if (e >= 31) return p < 0 ? -1 : 0;
    if (e > 0) return (p + (1 << (e - 1))) >> e;
    // f x / w at least 2^31 >> -e sub-pixels away from the centre: far
    // outside the guard band, so saturating keeps the outcode right.
    wide = true;
    const uint32_t ap = static_cast<uint32_t>(p < 0 ? -static_cast<int64_t>(p) : p);
    const bool fits = -e < 31 && ap < (0x80000000u >> -e);
    return fits ? p * (1 << -e) : (p > 0 ? INT32_MAX : (p < 0 ? INT32_MIN : 0));
}

// project_axis for kshift in 34..62 without normalising x. project_axis
// rounds p = smul_hi(x 2^up, kp) by e = kshift + up - 33; for 0 < e < 31
// that is floor((x kp 2^up + 2^(31 + e)) / 2^(32 + e)) (the floors nest) =
// floor((x kp + 2^(kshift - 2)) / 2^(kshift - 1)) whatever up is:
// (smul_hi(x, kp) + 2^(lo - 1)) >> lo with lo = kshift - 33, and no count of
// leading zeros. As e = kshift - 2 - bit_length(|x|), e >= 31 is |x| < 2^lo
// (project_axis gives x's sign) and e <= 0 is |x| >= 2^(kshift - 3), only
// possible for kshift = 34 (project_axis itself).
inline int32_t project_axis_unnormalised(int32_t x, int32_t kp, int kshift, bool& wide) {
    const int lo = kshift - 33;  // 1..29
    const uint32_t ax = static_cast<uint32_t>(x < 0 ? -static_cast<int64_t>(x) : x);
    if ((ax >> lo) == 0) return x < 0 ? -1 : 0;
    if (kshift > 34 || ax < 0x80000000u) return (smul_hi(x, kp) + (1 << (lo - 1))) >> lo;
    return project_axis(x, kp, kshift, wide);
}

// Camera space to the record: outcode, and for a vertex inside every clip
// plane the projection (rounded to the sub-pixel grid) and the depth.
__attribute__((always_inline)) inline void project(const View& v, Vec3i c, Record& r) {
    const int32_t w = -c.z;
    r.w = w;
    uint8_t code = w < v.znear ? 1u : 0u;
    if (code) {
        // In front of the camera no more: no screen position, but the guard
        // planes still say where the near plane's cut lands (camera space,
        // 64-bit: rare), so the clipper cuts those too.
        ClipVertex cv{};
        cv.x = c.x, cv.y = c.y, cv.w = w;
        r.outcode = static_cast<uint8_t>(code | (outcode(v.planes, cv) & ~1u));
        r.rw_shift_state = kProjected;
        return;
    }
#if defined(__ARM_ARCH_6M__)
    const Recip rw = recip_halves(static_cast<uint32_t>(w));  // recip, inline
#else
    const Recip rw = recip(static_cast<uint32_t>(w));
#endif
    r.rw = rw.m;
    r.rw_shift_state = static_cast<uint8_t>(kProjected | (rw.shift << 2));
    // f x / w: k = f / w as a mantissa, x normalised so the product keeps 30 bits.
    const uint32_t k = umul_hi(v.focal.m, rw.m);  // f/w = k 2^(32 + e_f - shift)
    const int kshift = rw.shift - 32 - v.focal.e;  // f/w = k 2^-kshift
    const int32_t kp = static_cast<int32_t>(k >> 1);
    int32_t s[2];
    const int32_t xy[2] = {c.x, -c.y};
    bool wide = false;  // a coordinate saturated: the centre's add may overflow
    if (kshift >= 34 && kshift <= 62) {
        s[0] = project_axis_unnormalised(xy[0], kp, kshift, wide);
        s[1] = project_axis_unnormalised(xy[1], kp, kshift, wide);
    } else {
        s[0] = project_axis(xy[0], kp, kshift, wide);
        s[1] = project_axis(xy[1], kp, kshift, wide);
    }
    // Unsaturated, |s| < 2^30 and the centre below 2^18: the sum fits.
    static_assert(static_cast<int64_t>(kMaxTargetSize) * kHalf < (1 << 29), "the centre plus an unsaturated offset fits int32");
    if (!wide) {
        r.x = v.cx + s[0];
        r.y = v.cy + s[1];
    } else {
        r.x = s[0] > INT32_MAX - v.cx ? INT32_MAX : (s[0] < INT32_MIN + v.cx ? INT32_MIN : v.cx + s[0]);
        r.y = s[1] > INT32_MAX - v.cy ? INT32_MAX : (s[1] < INT32_MIN + v.cy ? INT32_MIN : v.cy + s[1]);
    }
    if (v.outcodes) {
        code |= r.x < v.guard_lo_x ? 2u : 0u;
        code |= r.x > v.guard_hi_x ? 4u : 0u;
        code |= r.y < v.guard_lo_y ? 8u : 0u;
        code |= r.y > v.guard_hi_y ? 16u : 0u;
    }
    r.outcode = code;
    // Depth, affine in 1/w: kDepthMax * far (w - near) / (w (far - near)) =
    // K (w - near) / w, with (w - near) / w kept to 30 bits.
    const int32_t q = w - v.depth_near;
    uint32_t z = 0;
    if (q > 0) {
        const int up = clz32(static_cast<uint32_t>(q));
        const uint32_t f = umul_hi(static_cast<uint32_t>(q) << up, rw.m);  // (q/w) 2^(shift + up - 32)
        const uint32_t kz = umul_hi(f, v.depth_k.m);                       // K q/w 2^(shift + up - 64 - e_k)
        const int e = rw.shift + up - 64 - v.depth_k.e;
        z = e >= 32 ? 0 : (e > 0 ? ((kz >> (e - 1)) + 1) >> 1 : kz);
        if (e < 0) z = kDepthMax;
    }
    r.depth = static_cast<depth_t>(z >= kDepthMax ? kDepthMax - 1 : z);  // kDepthMax is the cleared value
}

// A mesh vertex (object space, MU) through the stage into its record: one
// call with the transform and the projection inline, the position by
// reference (a Vec3i by value and as a result goes through the stack). With
// TransformWide and light_vertex (pipeline.cpp): gouraud frame 3 M3 2.942 ->
// 2.827 M, M0 4.352 -> 4.241 M instructions (mcu-profile).
__attribute__((noinline)) inline void transform_project(const View& v, const Vec3i& p, Record& r) {
    project(v, v.object_to_camera.apply(p), r);
}

}  // namespace vertex
}  // namespace qr
