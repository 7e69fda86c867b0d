// Integer vector math: 3-vectors, count-leading-zeros, reciprocal square root
// and normalisation into the unit-vector format.
#pragma once
#include <stdint.h>

#include "qraster/q.h"

namespace qr {

struct Vec3i {  // int32 components; the format is the caller's (LU, Q14, unit_t...)
    int32_t x, y, z;
};
struct Vec3s {  // int16 components (mesh positions in LU, normals in Q1.14)
    int16_t x, y, z;
};

constexpr Vec3i sub(Vec3i a, Vec3i b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }

// Leading zeros of a non-zero value. ARMv6-M has no CLZ instruction; the
// compiler's builtin then calls libgcc, which is integer-only.
inline int clz32(uint32_t v) { return __builtin_clz(v); }
inline int clz64(uint64_t v) {
    const uint32_t hi = static_cast<uint32_t>(v >> 32);
    return hi ? clz32(hi) : 32 + clz32(static_cast<uint32_t>(v));
}

// 1/sqrt(x) for x in [1/4, 1) given as Q32 (x_q32 in [2^30, 2^32)): returns
// Q30 in (1, 2]. Seed from a table of 2^QR_RSQRT_TABLE_BITS entries built by
// integer constexpr code at compile time, then QR_RSQRT_NEWTON Newton steps
// y <- y (3 - x y^2) / 2, each roughly squaring the relative error.
uint32_t rsqrt_q30(uint32_t x_q32);

// v / |v| in the unit-vector format (Q.QR_UNIT_FRAC). A zero vector gives the
// zero vector: the lighting terms that use it become 0 (the defined output for
// a light or eye exactly at a vertex, or a normal interpolated through zero).
Vec3i normalize_unit(Vec3i v);

// The reciprocal of a positive integer as a 32-bit mantissa and a shift:
// 1/d = m * 2^-shift with m in [2^31, 2^32), relative error below 2^-29.
// One 32/16-bit division (a single UDIV on ARMv7-M) and one Newton step, so
// the setup code divides by w and by a triangle's area without 64-bit division.
struct Recip {
    uint32_t m;
    int32_t shift;  // >= 32
};
Recip recip(uint64_t d);  // d > 0

// round(v / (d * 2^extra)) for the Recip of d, |v| < 2^62, extra >= 0.
inline int64_t mul_recip(int64_t v, Recip r, int extra = 0) {
    // v * m needs 96 bits: split v into a signed high and an unsigned low word.
    const int64_t hi = v >> 32;
    const uint64_t lo = static_cast<uint32_t>(v);
    const int64_t t = hi * static_cast<int64_t>(r.m) + static_cast<int64_t>((lo * r.m) >> 32);  // v*m / 2^32
    const int s = r.shift - 32 + extra;
    if (s > 62) return 0;  // |v / d| < 1/2
    return s == 0 ? t : (t + (int64_t{1} << (s - 1))) >> s;
}

// Dot product of two unit vectors, result in the unit format.
inline int32_t dot_unit(Vec3i a, Vec3i b) {
    const unit_wide_t s = static_cast<unit_wide_t>(a.x) * b.x + static_cast<unit_wide_t>(a.y) * b.y +
                          static_cast<unit_wide_t>(a.z) * b.z;
    return static_cast<int32_t>((s + (unit_wide_t{1} << (kUnitFrac - 1))) >> kUnitFrac);
}

}  // namespace qr
