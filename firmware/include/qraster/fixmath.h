// Integer vector math: 3-vectors, count-leading-zeros, exact high words of
// 32x32-bit products, reciprocals and reciprocal square roots.
//
// Every routine here gives the same bits on every target. Where a target has
// no instruction for an exact operation (ARMv6-M: no 32x32->64 multiply, no
// CLZ, no divide), the operation is built from what it has (32x32->32
// products), never from a libgcc 64-bit helper such as __aeabi_lmul.
#pragma once
#include <stdint.h>

#include "qraster/q.h"

namespace qr {

struct Vec3i {  // int32 components; the format is the caller's (LU, Q14, ...)
    int32_t x, y, z;
};
struct Vec3s {  // int16 components (mesh normals in Q1.14, scaled vectors)
    int16_t x, y, z;
};

constexpr Vec3i sub(Vec3i a, Vec3i b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }

// Leading zeros of a value (32 for 0) without a CLZ instruction: two
// halvings and a 256-entry table, inline.
struct Clz8Table {
    uint8_t n[256];  // 8 - bit length
};
constexpr Clz8Table make_clz8_table() {
    Clz8Table t{};
    for (int v = 0; v < 256; ++v) {
        int len = 0;
        while ((v >> len) != 0) ++len;
        t.n[v] = static_cast<uint8_t>(8 - len);
    }
    return t;
}
inline constexpr Clz8Table kClz8 = make_clz8_table();
inline int clz32_soft(uint32_t v) {
    // Tested as shifted values (a shift sets the flags on ARMv6-M), not
    // compared with 2^16, 2^8 (constants it builds in two instructions).
    int n = 24;
    uint32_t t = v >> 16;
    if (t) v = t, n = 8;
    t = v >> 8;
    if (t) v = t, n -= 8;
    return n + kClz8.n[v];
}
// Leading zeros of a non-zero value. ARMv6-M has no CLZ instruction, where
// the builtin is a call of libgcc's __clzsi2: clz32_soft there.
inline int clz32(uint32_t v) {
#if defined(__ARM_ARCH_6M__)
    return clz32_soft(v);
#else
    return __builtin_clz(v);
#endif
}
inline int clz64(uint64_t v) {
    const uint32_t hi = static_cast<uint32_t>(v >> 32);
    return hi ? clz32(hi) : 32 + clz32(static_cast<uint32_t>(v));
}

// The low half of a word. ARMv6-M has UXTH, but GCC forms an AND with
// 0xFFFF there from two shifts: one instruction instead of two.
inline uint32_t lo16(uint32_t v) {
#if defined(__ARM_ARCH_6M__) && defined(__GNUC__)
    uint32_t r;
    __asm__("uxth %0, %1" : "=l"(r) : "l"(v));
    return r;
#else
    return v & 0xFFFFu;
#endif
}

// floor(a * b / 2^32), exact. One UMULL on ARMv7-M and hosts; four 16x16
// products on ARMv6-M, the middle terms added with their carries in two
// sums that cannot overflow (each at most (2^16 - 1)^2 + 2^16 - 1).
inline uint32_t umul_hi_parts(uint32_t a, uint32_t b) {
    const uint32_t al = lo16(a), ah = a >> 16, bl = lo16(b), bh = b >> 16;
    const uint32_t t = al * bh + ((al * bl) >> 16);
    const uint32_t u = ah * bl + lo16(t);
    return ah * bh + (t >> 16) + (u >> 16);
}
// floor(a * b / 2^32) for b < 2^16, exact, in two 16x32 products:
// ah b + ((al b) >> 16) is at most (2^16 - 1)^2 + 2^16 - 1.
inline uint32_t umul_hi_u16_parts(uint32_t a, uint32_t b) {
    return (((lo16(a) * b) >> 16) + (a >> 16) * b) >> 16;
}
inline uint32_t umul_hi(uint32_t a, uint32_t b) {
#if defined(__ARM_ARCH_6M__)
    return umul_hi_parts(a, b);
#else
    return static_cast<uint32_t>((static_cast<uint64_t>(a) * b) >> 32);
#endif
}
// a * b, the whole 64-bit product: on ARMv6-M umul_hi's four 16x16
// products and one 32-bit one, where the plain product would be a call of
// libgcc's 64x64 __aeabi_lmul.
inline uint64_t umul_wide_parts(uint32_t a, uint32_t b) {
    return (static_cast<uint64_t>(umul_hi_parts(a, b)) << 32) | (a * b);
}
inline uint64_t umul_wide(uint32_t a, uint32_t b) {
#if defined(__ARM_ARCH_6M__)
    return umul_wide_parts(a, b);
#else
    return static_cast<uint64_t>(a) * b;
#endif
}
// floor(sqrt(n)), exact, digit by digit: shifts, adds and compares only (no
// product: a bisection's 64-bit squares are libgcc calls on ARMv6-M).
constexpr uint32_t isqrt64(uint64_t n) {
    uint64_t root = 0, bit = uint64_t{1} << 62;
    while (bit > n) bit >>= 2;
    for (; bit; bit >>= 2) {
        if (n >= root + bit) {
            n -= root + bit;
            root = (root >> 1) + bit;
        } else {
            root >>= 1;
        }
    }
    return static_cast<uint32_t>(root);
}
// umul_hi for b < 2^16 (the caller's bound): two products on ARMv6-M.
inline uint32_t umul_hi_u16(uint32_t a, uint32_t b) {
#if defined(__ARM_ARCH_6M__)
    return umul_hi_u16_parts(a, b);
#else
    return umul_hi(a, b);
#endif
}
// floor(a * b / 2^32) for signed a, b, exact (arithmetic shift of the 64-bit product).
// ARMv6-M: signed high halves (a >> 16, |.| <= 2^15) and unsigned low ones,
// so every partial product and both carry sums fit int32 (al bh + 2^16 - 1
// and ah bl + 2^16 - 1 lie in (-2^31, 2^31)) and no sign correction follows.
inline int32_t smul_hi_parts(int32_t a, int32_t b) {
    const int32_t ah = a >> 16, bh = b >> 16;
    const uint32_t al = lo16(static_cast<uint32_t>(a)), bl = lo16(static_cast<uint32_t>(b));
    const int32_t t = static_cast<int32_t>(al) * bh + static_cast<int32_t>((al * bl) >> 16);
    const int32_t u = ah * static_cast<int32_t>(bl) + static_cast<int32_t>(lo16(static_cast<uint32_t>(t)));
    return ah * bh + (t >> 16) + (u >> 16);
}
inline int32_t smul_hi(int32_t a, int32_t b) {
#if defined(__ARM_ARCH_6M__)
    return smul_hi_parts(a, b);
#else
    return static_cast<int32_t>((static_cast<int64_t>(a) * b) >> 32);
#endif
}

// The reciprocal of a positive integer as a 32-bit mantissa and a shift:
// 1/d = m * 2^-shift with m in [2^31, 2^32), relative error below 2^-30.
// A 256-entry seed table and two Newton steps in umul_hi: no division, so it
// costs the same on a core without a divider.
struct Recip {
    uint32_t m;
    int32_t shift;  // >= 32
};
Recip recip(uint32_t d);  // d > 0
Recip recip(uint64_t d);  // d > 0 (the top 32 significant bits of d)

// Seeds of 1/x for x = dn / 2^32 in [1/2, 1), by the 8 bits after the leading
// one: 2^31 / (centre of the interval), so the seed is within 2^-9.
struct RecipTable {
    uint32_t y[256];
};
constexpr RecipTable make_recip_table() {
    RecipTable t{};
    for (uint64_t i = 0; i < 256; ++i) t.y[i] = static_cast<uint32_t>((1ull << 41) / (513 + 2 * i));
    return t;
}
inline constexpr RecipTable kRecip = make_recip_table();

// One Newton step y <- y (2 - x y) of recip in the products of ARMv6-M
// (umul_hi_parts), with the correction y c / 2^32 in two products instead of
// four when c = 2^32 |1 - x y| < 2^16: nearly always in the second step, as
// the first leaves x y within about 2^-18 of 1 (the four-product form
// otherwise).
inline uint32_t recip_newton_step(uint32_t dn, uint32_t y, bool small_c) {
    const uint32_t p = umul_hi_parts(dn, y);
    const bool below = p <= 0x80000000u;
    const uint32_t c = (below ? 0x80000000u - p : p - 0x80000000u) << 1;
    const uint32_t h = small_c && c < (1u << 16) ? umul_hi_u16_parts(y, c) : umul_hi_parts(y, c);
    if (below) return y + h < y ? 0xFFFFFFFFu : y + h;  // 1/x = 2 (x = 1/2) saturates
    return y - h;
}

// recip(uint32_t) in the products ARMv6-M has (32x32->32 on 16-bit halves):
// the same bits as recip on every target (tests/test_fixmath; checked once
// over all 2^31 mantissas too), and what recip is on ARMv6-M. Inline for
// the vertex stage there.
inline Recip recip_halves(uint32_t d) {  // d > 0
    const int e = clz32(d);
    const uint32_t dn = d << e;  // x = dn / 2^32 in [1/2, 1)
    uint32_t y = kRecip.y[(dn >> 23) & 0xFFu];  // 1/x as Q31, within 2^-9
    y = recip_newton_step(dn, y, false);
    y = recip_newton_step(dn, y, true);
    if (y < 0x80000000u) y = 0x80000000u;  // x just below 1: keep the mantissa normalised
    return {y, 63 - e};
}

// round(v / (d * 2^extra)) for the Recip of d, |v| < 2^62, extra >= 0. 64-bit:
// for per-frame code and the rare paths (large or clipped triangles).
inline int64_t mul_recip(int64_t v, Recip r, int extra = 0) {
    // v * m needs 96 bits: split v into a signed high and an unsigned low word.
    const int64_t hi = v >> 32;
    const uint64_t lo = static_cast<uint32_t>(v);
    const int64_t t = hi * static_cast<int64_t>(r.m) + static_cast<int64_t>((lo * r.m) >> 32);  // v*m / 2^32
    const int s = r.shift - 32 + extra;
    if (s > 62) return 0;  // |v / d| < 1/2
    return s == 0 ? t : (t + (int64_t{1} << (s - 1))) >> s;
}

// floor(a 2^sh / d), exact, in 32x32 products: for 0 < d < 2^29, a < 2^31,
// sh <= 31 and a quotient of at most 2^30, with rd = recip(d). The
// reciprocal's estimate is within 3 of the quotient (rd within 2^-30), and
// the remainder a 2^sh - q d, below 4 d < 2^31 in magnitude, is exact
// modulo 2^32: a few corrections make it exact. For the per-triangle
// divisions of rare paths, which would otherwise call a 64-bit division.
inline uint32_t div_by_recip(uint32_t a, int sh, uint32_t d, Recip rd) {
    if (a == 0) return 0;
    const int u = clz32(a);
    const uint32_t t = umul_hi(a << u, rd.m);  // q 2^e, t in [2^30, 2^32)
    int e = rd.shift + u - 32 - sh;
    e = e < 0 ? 0 : e;
    uint32_t q = e >= 32 ? 0 : t >> e;
    int32_t rem = static_cast<int32_t>((a << sh) - q * d);
    while (rem < 0) --q, rem += static_cast<int32_t>(d);
    while (static_cast<uint32_t>(rem) >= d) ++q, rem -= static_cast<int32_t>(d);
    return q;
}

// 2^30 / c for c the centre of [2^14 + 64 i, 2^14 + 64 (i + 1)): within 2^-9.
struct Recip15Table {
    uint16_t y[256];
};
constexpr Recip15Table make_recip15_table() {
    Recip15Table t{};
    for (uint32_t i = 0; i < 256; ++i) {
        const uint32_t y = static_cast<uint32_t>((1ull << 31) / (2 * ((1u << 14) + 64 * i) + 64));
        t.y[i] = static_cast<uint16_t>(y > 0xFFFF ? 0xFFFF : y);
    }
    return t;
}
inline constexpr Recip15Table kRecip15 = make_recip15_table();

// 2^30 / a for a in [2^14, 2^15): a seed from the table and one Newton step
// in 32-bit products; the result lies in [2^15, 2^16) (every input:
// tests/test_fixmath), so a caller that knows a's normalisation knows the
// result's too.
inline uint32_t recip_q30_norm(uint32_t an) {
    const uint32_t y0 = kRecip15.y[(an >> 6) & 0xFFu];  // an >> 6 in [256, 512): (2^15, 2^16]
    // y <- y (2 - a y / 2^30): a y0 < 2^31, the correction below 2^23.
    const int32_t e = static_cast<int32_t>((1u << 30) - an * y0);
    return y0 + static_cast<uint32_t>((static_cast<int32_t>(y0) * (e >> 8)) >> 22);
}

// 2^30 / a for a in [1, 2^15), relative error below 2^-14.9:
// recip_q30_norm of a normalised into [2^14, 2^15), shifted back.
uint32_t recip_q30(uint32_t a);

// Seeds of 1/sqrt(x), Q15, for x = v / 2^32 in [1/4, 1) by its top 8 bits
// (v >> 24 in [64, 256)): at the centre of each interval. On ARMv6-M the
// table is indexed by v >> 24 itself (its first 64 entries unused, 128 B),
// where GCC spends several instructions subtracting the 64.
#if defined(__ARM_ARCH_6M__)
constexpr uint32_t kRsqrtFirst = 0;
#else
constexpr uint32_t kRsqrtFirst = 64;
#endif
struct RsqrtTable {
    uint16_t y[256 - kRsqrtFirst];
};
constexpr RsqrtTable make_rsqrt_table() {
    RsqrtTable t{};
    for (uint64_t i = 0; i < 192; ++i) {
        // 1/sqrt(c / 512) * 2^15 with c = 2 (i + 64) + 1: sqrt(2^30 * 512 / c).
        const uint64_t y = isqrt64((1ull << 39) / (2 * (i + 64) + 1));
        t.y[i + 64 - kRsqrtFirst] = static_cast<uint16_t>(y > 0xFFFF ? 0xFFFF : y);
    }
    return t;
}
inline constexpr RsqrtTable kRsqrt = make_rsqrt_table();

// 1/sqrt(x) for x in [2^30, 2^32) (x = x / 2^32 in [1/4, 1)) as Q15 in
// (2^15, 2^16]: a 192-entry seed table built at compile time and one Newton
// step in 32-bit products; relative error below 2^-14.5 (tests/test_fixmath).
// Inline: phong's vertex program calls it twice a vertex.
inline uint32_t rsqrt_q15(uint32_t x) {
    const uint32_t y0 = kRsqrt.y[(x >> 24) - kRsqrtFirst];  // Q15, within 2^-8
    // One Newton step y <- y (3 - x y^2) / 2 with 32x32->32 products: x as
    // Q16, x y as Q15 (< 2^16.1), x y^2 as Q30 (~2^30).
    const uint32_t x16 = x >> 16;
    const uint32_t xy = (x16 * y0) >> 16;
    const uint32_t xy2 = xy * y0;
    const uint32_t three_minus = 0xC0000000u - xy2;     // Q30, ~2^31
    return (y0 * (three_minus >> 16)) >> 15;            // Q15 * Q14 / 2 -> Q15
}

// v / |v| as Q1.14 unit vector, |v| < 2^31 per component, products in 32 bits
// only; the zero vector gives the zero vector (the lighting terms it enters
// become 0: the defined output for a light or eye exactly at a vertex, or a
// normal interpolated through zero). Each component is within 2^-13.5 of the
// exact unit vector's. normalize_q14_inline for the per-vertex programs (no
// call, the vectors in registers), normalize_q14 out of line for the rest.
__attribute__((always_inline)) inline Vec3s normalize_q14_inline(Vec3i v) {
    const uint32_t ax = static_cast<uint32_t>(v.x < 0 ? -static_cast<int64_t>(v.x) : v.x);
    const uint32_t ay = static_cast<uint32_t>(v.y < 0 ? -static_cast<int64_t>(v.y) : v.y);
    const uint32_t az = static_cast<uint32_t>(v.z < 0 ? -static_cast<int64_t>(v.z) : v.z);
    const uint32_t m = ax | ay | az;
    if (m == 0) return {0, 0, 0};
    // Scale the largest component into [2^14, 2^15): the squared length then
    // fits 32 bits and keeps 28 significant bits.
    const int up = clz32(m) - 17;
    int32_t c[3] = {v.x, v.y, v.z};
    for (int k = 0; k < 3; ++k) c[k] = up >= 0 ? c[k] * (1 << up) : c[k] >> -up;
    uint32_t n2 = static_cast<uint32_t>(c[0] * c[0]) + static_cast<uint32_t>(c[1] * c[1]) +
                  static_cast<uint32_t>(c[2] * c[2]);  // [2^28, 3 * 2^30)
    int half = 0;  // n2 is scaled by 4^half into [2^30, 2^32)
    if ((n2 >> 30) == 0) n2 <<= 2, half = 1;  // n2 < 2^30, tested as a shift
    const int32_t r = static_cast<int32_t>(rsqrt_q15(n2));  // 2^15 / sqrt(n2 4^half / 2^32)
    // unit = c 2^14 / sqrt(n2) = c r 2^(half - 17)
    const int shift = 17 - half;
    int16_t out[3];
    for (int k = 0; k < 3; ++k) {
        int32_t u = (c[k] * r + (1 << (shift - 1))) >> shift;
        // Held to [-2^14, 2^14]; u + 2^14 below 2^15 (nearly always) needs no more tests.
        if (static_cast<uint32_t>(u + (1 << 14)) >> 15) u = u > (1 << 14) ? (1 << 14) : (u < -(1 << 14) ? -(1 << 14) : u);
        out[k] = static_cast<int16_t>(u);
    }
    return {out[0], out[1], out[2]};
}
Vec3s normalize_q14(Vec3i v);

}  // namespace qr
