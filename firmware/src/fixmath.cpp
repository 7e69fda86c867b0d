#include "qraster/fixmath.h"

namespace qr {
namespace {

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
constexpr RsqrtTable kRsqrt = make_rsqrt_table();

}  // namespace

// recip_halves (fixmath.h) on ARMv6-M, 64-bit high words elsewhere: the same bits.
#if defined(__ARM_ARCH_6M__)
Recip recip(uint32_t d) { return recip_halves(d); }
#else
Recip recip(uint32_t d) {
    const int e = clz32(d);
    const uint32_t dn = d << e;  // x = dn / 2^32 in [1/2, 1)
    uint32_t y = kRecip.y[(dn >> 23) & 0xFFu];  // 1/x as Q31, within 2^-9
    // Two Newton steps y <- y (2 - x y), each squaring the relative error.
    for (int step = 0; step < 2; ++step) {
        const uint32_t p = umul_hi(dn, y);  // x y as Q31, ~2^31
        if (p <= 0x80000000u) {
            const uint32_t up = umul_hi(y, (0x80000000u - p) << 1);
            y = y + up < y ? 0xFFFFFFFFu : y + up;  // 1/x = 2 (x = 1/2) saturates
        } else {
            y -= umul_hi(y, (p - 0x80000000u) << 1);
        }
    }
    if (y < 0x80000000u) y = 0x80000000u;  // x just below 1: keep the mantissa normalised
    return {y, 63 - e};
}
#endif

Recip recip(uint64_t d) {
    if ((d >> 32) == 0) return recip(static_cast<uint32_t>(d));
    const int e = clz64(d);
    const Recip r = recip(static_cast<uint32_t>((d << e) >> 32));
    return {r.m, r.shift + 32 - e};
}

uint32_t recip_q30(uint32_t a) {
    // a << up in [2^14, 2^15); 2^30 / a = (2^30 / (a << up)) << up.
    const int up = clz32(a) - 17;
    return recip_q30_norm(a << up) << up;
}

uint32_t rsqrt_q15(uint32_t x) {
    const uint32_t y0 = kRsqrt.y[(x >> 24) - kRsqrtFirst];  // Q15, within 2^-8
    // One Newton step y <- y (3 - x y^2) / 2 with 32x32->32 products: x as
    // Q16, x y as Q15 (< 2^16.1), x y^2 as Q30 (~2^30).
    const uint32_t x16 = x >> 16;
    const uint32_t xy = (x16 * y0) >> 16;
    const uint32_t xy2 = xy * y0;
    const uint32_t three_minus = 0xC0000000u - xy2;     // Q30, ~2^31
    return (y0 * (three_minus >> 16)) >> 15;            // Q15 * Q14 / 2 -> Q15
}

Vec3s normalize_q14(Vec3i v) {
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

}  // namespace qr
