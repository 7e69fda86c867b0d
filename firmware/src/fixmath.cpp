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
    const uint32_t x_q30 = x_q32 >> 2;
    for (int i = 0; i < QR_RSQRT_NEWTON; ++i) {
        const uint64_t y2 = (static_cast<uint64_t>(y) * y) >> 30;        // Q30, <= 4
        const uint64_t xy2 = (static_cast<uint64_t>(x_q30) * y2) >> 30;  // Q30, ~1
        const uint64_t three_minus = (3ull << 30) - xy2;                 // Q30, in (1, 3)
        y = static_cast<uint32_t>((static_cast<uint64_t>(y) * three_minus) >> 31);
    }
    return y;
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
