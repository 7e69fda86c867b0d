#include "qraster/fixmath.h"

namespace qr {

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

Vec3s normalize_q14(Vec3i v) { return normalize_q14_inline(v); }

}  // namespace qr
