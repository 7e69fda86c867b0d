#include "qraster/fixmath.h"

namespace qr {
namespace {

constexpr int kRsqrtBits = QR_RSQRT_TABLE_BITS;
constexpr int kRsqrtSize = 3 << (kRsqrtBits - 2);  // x in [1/4, 1): the top bits 01.., 10.., 11..

// Integer square root (floor) by bisection, for the constexpr table build.
constexpr uint64_t isqrt64(uint64_t n) {
    uint64_t lo = 0, hi = 1ull << 32;
    while (hi - lo > 1) {
        const uint64_t mid = (lo + hi) / 2;
        if (mid * mid <= n) lo = mid; else hi = mid;
    }
    return lo;
}

struct RsqrtTable {
    uint32_t y[kRsqrtSize];  // Q30: 1/sqrt of the centre of each input interval
};

constexpr RsqrtTable make_rsqrt_table() {
    RsqrtTable t{};
    for (int i = 0; i < kRsqrtSize; ++i) {
        // Interval [(i + 2^(b-2)) / 2^b, (i + 1 + 2^(b-2)) / 2^b); centre as Q(b+1).
        const uint64_t centre = 2u * static_cast<uint64_t>(i + (1 << (kRsqrtBits - 2))) + 1u;
        // 1/sqrt(c / 2^(b+1)) in Q30 = 2^30 * sqrt(2^(b+1) / c) = sqrt(2^(61+b) / c).
        const uint64_t q = (1ull << (61 + kRsqrtBits - 32)) / centre;  // scaled to stay in 64 bits
        t.y[i] = static_cast<uint32_t>(isqrt64(q << 32) );
    }
    return t;
}
static_assert(61 + kRsqrtBits - 32 < 64 && kRsqrtBits >= 2 && kRsqrtBits <= 12, "rsqrt table bits");
constexpr RsqrtTable kRsqrt = make_rsqrt_table();

}  // namespace

uint32_t rsqrt_q30(uint32_t x_q32) {
    uint32_t y = kRsqrt.y[(x_q32 >> (32 - kRsqrtBits)) - (1u << (kRsqrtBits - 2))];
#if QR_RSQRT_32BIT
    // The same step written y <- y + y e / 2 with e = 1 - x y^2, every
    // product 32x32->32: x as Q16, y as Q15 (both at most 2^16). x y < 2 and
    // x y^2 < 2 hold (the seed is within a few percent, and in exact arithmetic
    // a step never overshoots 1/sqrt(x)), so no product wraps, and |e| < 1 keeps
    // y15 * (e >> 16) inside int32.
    const uint32_t x_q16 = x_q32 >> 16;  // [2^14, 2^16)
    for (int i = 0; i < QR_RSQRT_NEWTON; ++i) {
        const uint32_t y15 = y >> 15;                          // Q15, (2^15, 2^16]
        const uint32_t xy = (x_q16 * y15) >> 15;               // Q16, x y
        const uint32_t xy2 = xy * y15;                         // Q31, x y^2 ~ 1
        const int32_t e = static_cast<int32_t>(0x80000000u - xy2);  // Q31, 1 - x y^2
        const int32_t dy = static_cast<int32_t>(y15) * (e >> 16);   // Q30, y e
        y += static_cast<uint32_t>(dy >> 1);                  // modular: adds a signed step
    }
#else
    const uint32_t x_q30 = x_q32 >> 2;
    for (int i = 0; i < QR_RSQRT_NEWTON; ++i) {
        const uint64_t y2 = (static_cast<uint64_t>(y) * y) >> 30;        // Q30, <= 4
        const uint64_t xy2 = (static_cast<uint64_t>(x_q30) * y2) >> 30;  // Q30, ~1
        const uint64_t three_minus = (3ull << 30) - xy2;                 // Q30, in (1, 3)
        y = static_cast<uint32_t>((static_cast<uint64_t>(y) * three_minus) >> 31);
    }
#endif
    return y;
}

Recip recip(uint64_t d) {
    const int e = 63 - clz64(d);  // 2^e <= d < 2^(e+1)
    // dn = d scaled into [2^31, 2^32): x = dn / 2^32 in [1/2, 1).
    const uint32_t dn = static_cast<uint32_t>(e >= 31 ? d >> (e - 31) : d << (31 - e));
    // Seed y = 1/x as Q31 from a 32/16 division (about 16 bits), then one
    // Newton step y <- y (2 - x y), which squares the relative error.
    const uint64_t y0 = static_cast<uint64_t>(0xFFFFFFFFu / (dn >> 16)) << 15;
    const uint64_t xy = (static_cast<uint64_t>(dn) * y0) >> 32;  // Q31, ~1
    const uint64_t y1 = (y0 * ((1ull << 32) - xy)) >> 31;
    return {y1 > 0xFFFFFFFFull ? 0xFFFFFFFFu : static_cast<uint32_t>(y1), e + 32};
}

Vec3i normalize_unit(Vec3i v) {
    const int64_t x = v.x, y = v.y, z = v.z;
    const uint64_t n2 = static_cast<uint64_t>(x * x) + static_cast<uint64_t>(y * y) + static_cast<uint64_t>(z * z);
    if (n2 == 0) return {0, 0, 0};
    // n2 << s lies in [2^62, 2^64) with s even, so sqrt(n2) = sqrt(m) / 2^(s/2).
    const int s = clz64(n2) & ~1;
    const uint32_t m_hi = static_cast<uint32_t>((n2 << s) >> 32);  // x = m_hi / 2^32 in [1/4, 1)
    const uint32_t r = rsqrt_q30(m_hi);                              // 1/sqrt(x), Q30
    // 1/|v| = r * 2^-30 * 2^-32 * 2^(s/2); unit = v * 2^U / |v|.
    const int shift = 62 - kUnitFrac - s / 2;  // >= 1 since s <= 62 and U <= 30
    const int64_t half = int64_t{1} << (shift - 1);
    return {static_cast<int32_t>((x * r + half) >> shift), static_cast<int32_t>((y * r + half) >> shift),
            static_cast<int32_t>((z * r + half) >> shift)};
}

}  // namespace qr
