// Fixed-point routines against double: exhaustive where the input space is
// 16 bits or less (or 2^20 for the pow table's Q20 input), dense sweeps
// otherwise, each with an asserted maximum error.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "firmware/src/vertex.h"
#include "pow_table_gen.h"
#include "qraster/fixmath.h"
#include "qraster/framebuffer.h"
#include "qraster/q.h"

namespace {

TEST(RshiftRound, ExhaustiveInt16AgainstDouble) {
    for (int shift = 1; shift <= 15; ++shift)
        for (int32_t v = -32768; v <= 32767; ++v) {
            const double exact = std::floor(v / std::ldexp(1.0, shift) + 0.5);
            ASSERT_EQ(qr::rshift_round(v, shift), static_cast<int32_t>(exact)) << v << " >> " << shift;
        }
}

// The 32-bit form against the 64-bit sum it replaced, over the whole int32
// range: its edges, and random values of every magnitude, every shift.
TEST(RshiftRound, Int32AgainstTheWideSum) {
    std::mt19937 rng(5);
    auto check = [](int32_t v, int shift) {
        const int64_t wide = (static_cast<int64_t>(v) + (int64_t{1} << (shift - 1))) >> shift;
        ASSERT_EQ(qr::rshift_round(v, shift), wide) << v << " >> " << shift;
    };
    for (int shift = 1; shift <= 31; ++shift) {
        for (const int32_t v : {INT32_MIN, INT32_MIN + 1, INT32_MAX, INT32_MAX - 1, 0, 1, -1})
            check(v, shift);
        for (int i = 0; i < 20000; ++i) check(static_cast<int32_t>(rng() >> (rng() % 32)) * ((i & 1) ? -1 : 1), shift);
        for (const int64_t m : {-7, -5, -3, -1, 1, 3, 5, 7})  // the ties m 2^(shift - 1), m odd, and beside them
            for (const int64_t d : {-1, 0, 1}) {
                const int64_t v = m * (int64_t{1} << (shift - 1)) + d;
                if (v >= INT32_MIN && v <= INT32_MAX) check(static_cast<int32_t>(v), shift);
            }
    }
}

TEST(ColourStore, ExhaustiveQ16ToU8) {
    // Every Q16 input from -2 to +4: clamp to [0, 1], then round(c * 255).
    for (int32_t c = -(2 << 16); c <= (4 << 16); ++c) {
        const double v = std::clamp(c / 65536.0, 0.0, 1.0) * 255.0;
        ASSERT_EQ(qr::colour_to_u8(c), static_cast<int>(std::floor(v + 0.5))) << c;
    }
}

TEST(ColourStore, Rgb565IsTheRoundedRgb888Value) {
    for (int v = 0; v < 256; ++v) {
        const uint16_t p = qr::rgb888_to_rgb565({static_cast<uint8_t>(v), static_cast<uint8_t>(v), static_cast<uint8_t>(v)});
        EXPECT_EQ(p >> 11, static_cast<int>(std::lround(v * 31 / 255.0))) << v;
        EXPECT_EQ((p >> 5) & 63, static_cast<int>(std::lround(v * 63 / 255.0))) << v;
        EXPECT_EQ(p & 31, static_cast<int>(std::lround(v * 31 / 255.0))) << v;
    }
}

// The exact high words every 32-bit target computes alike: the ARMv6-M
// forms (four 16x16 products; signed halves for smul_hi) against the 64-bit
// product, at the edges of the range (each half at its extremes) and at
// random.
TEST(MulHi, PartialProductsAreExact) {
    std::mt19937 rng(3);
    const uint32_t edges[] = {0u,          1u,          2u,          0x7FFFu,     0x8000u,     0xFFFFu,     0x10000u,
                              0x17FFFu,    0x7FFF0000u, 0x7FFF8000u, 0x7FFFFFFFu, 0x80000000u, 0x80008000u, 0x8000FFFFu,
                              0xFFFF0000u, 0xFFFF8000u, 0xFFFFFFFEu, 0xFFFFFFFFu};
    auto check = [](uint32_t a, uint32_t b) {
        ASSERT_EQ(qr::umul_hi_parts(a, b), uint32_t((uint64_t(a) * b) >> 32)) << a << " * " << b;
        ASSERT_EQ(qr::umul_hi(a, b), uint32_t((uint64_t(a) * b) >> 32));
        const int32_t sa = int32_t(a), sb = int32_t(b);
        ASSERT_EQ(qr::smul_hi(sa, sb), int32_t((int64_t(sa) * sb) >> 32)) << sa << " * " << sb;
        ASSERT_EQ(qr::smul_hi_parts(sa, sb), int32_t((int64_t(sa) * sb) >> 32)) << sa << " * " << sb;
    };
    for (uint32_t a : edges)
        for (uint32_t b : edges) check(a, b);
    for (int i = 0; i < 1000000; ++i) check(rng(), rng());
}

// The whole 64-bit product from the partial products (ARMv6-M's umul_wide).
TEST(MulHi, WideProductFromParts) {
    std::mt19937 rng(6);
    const uint32_t edges[] = {0u, 1u, 0xFFFFu, 0x10000u, 0x7FFFFFFFu, 0x80000000u, 0xFFFFFFFFu};
    for (uint32_t a : edges)
        for (uint32_t b : edges) ASSERT_EQ(qr::umul_wide_parts(a, b), uint64_t(a) * b) << a << " * " << b;
    for (int i = 0; i < 1000000; ++i) {
        const uint32_t a = rng(), b = rng();
        ASSERT_EQ(qr::umul_wide_parts(a, b), uint64_t(a) * b) << a << " * " << b;
        ASSERT_EQ(qr::umul_wide(a, b), uint64_t(a) * b);
    }
}

// floor(sqrt(n)): r^2 <= n < (r + 1)^2 at the squares, one either side of
// them, the ends of the range and at random over every magnitude.
TEST(Isqrt, FloorOfTheRootEverywhere) {
    auto check = [](uint64_t n) {
        const uint64_t r = qr::isqrt64(n);
        ASSERT_LE(r * r, n) << n;
        ASSERT_TRUE(r == 0xFFFFFFFFu || (r + 1) * (r + 1) > n) << n;
    };
    for (uint64_t n = 0; n < 70000; ++n) check(n);
    for (uint64_t r : {1ull, 2ull, 3ull, 255ull, 65535ull, 65536ull, 0x7FFFFFFFull, 0x80000000ull, 0xFFFFFFFFull}) {
        check(r * r);
        check(r * r - 1);
        check(r * r + 1);
    }
    check(~0ull);
    check(~0ull - 1);
    std::mt19937_64 rng(7);
    for (int i = 0; i < 200000; ++i) check(rng() >> (rng() % 64));
    static_assert(qr::isqrt64(1ull << 62) == 1u << 31 && qr::isqrt64(99) == 9, "constexpr");
}

// The two-product form for a 16-bit operand (ARMv6-M) against the 64-bit
// product: every b below 2^16 against edge values of a, and at random.
TEST(MulHi, SixteenBitOperandInTwoProducts) {
    const uint32_t edges[] = {0u, 1u, 0xFFFFu, 0x10000u, 0x7FFFFFFFu, 0x80000000u, 0xFFFF0000u, 0xFFFFFFFEu, 0xFFFFFFFFu};
    for (uint32_t b = 0; b < (1u << 16); ++b)
        for (uint32_t a : edges) {
            ASSERT_EQ(qr::umul_hi_u16_parts(a, b), uint32_t((uint64_t(a) * b) >> 32)) << a << " * " << b;
            ASSERT_EQ(qr::umul_hi_u16(a, b), uint32_t((uint64_t(a) * b) >> 32)) << a << " * " << b;
        }
    std::mt19937 rng(4);
    for (int i = 0; i < 1000000; ++i) {
        const uint32_t a = rng(), b = rng() >> 16;
        ASSERT_EQ(qr::umul_hi_u16_parts(a, b), uint32_t((uint64_t(a) * b) >> 32)) << a << " * " << b;
    }
}

// The ARMv6-M count of leading zeros (no CLZ instruction there) against the
// builtin: every power of two, each with every lower bit pattern of its top
// 12 bits, and at random; 0 gives 32.
TEST(Clz, SoftFormMatchesTheBuiltin) {
    ASSERT_EQ(qr::clz32_soft(0u), 32);
    for (int b = 0; b < 32; ++b)
        for (uint32_t low = 0; low < 4096; ++low) {
            const uint32_t v = (1u << b) | (b >= 12 ? low << (b - 12) : low & ((1u << b) - 1));
            ASSERT_EQ(qr::clz32_soft(v), __builtin_clz(v)) << v;
        }
    std::mt19937 rng(5);
    for (int i = 0; i < 1000000; ++i) {
        const uint32_t v = rng() >> (rng() & 31);
        if (v) ASSERT_EQ(qr::clz32_soft(v), __builtin_clz(v)) << v;
    }
}

// The exact quotient from a reciprocal, against 64-bit division: every
// divisor magnitude with quotients up to the 2^30 bound, at random, and at
// the edges (d = 1, a = d, a quotient of exactly 2^30).
TEST(DivByRecip, ExactQuotients) {
    std::mt19937 rng(9);
    auto check = [](uint32_t a, int sh, uint32_t d) {
        const uint64_t want = (uint64_t(a) << sh) / d;
        if (a >= (1u << 31) || want > (1u << 30)) return;
        ASSERT_EQ(qr::div_by_recip(a, sh, d, qr::recip(d)), uint32_t(want)) << a << " << " << sh << " / " << d;
    };
    check(1, 30, 1);
    check(1u << 29, 1, 1);
    for (uint32_t d : {1u, 2u, 3u, 16384u, 32767u, (1u << 29) - 1})
        for (int sh : {0, 1, 29, 30, 31}) check(d, sh, d), check(d / 2 + 1, sh, d), check((d << 1) - 1, sh > 0 ? sh - 1 : 0, d);
    for (int i = 0; i < 2000000; ++i) {
        const uint32_t d = 1 + (rng() >> (3 + rng() % 29));
        const int sh = rng() % 32;
        const uint32_t a = rng() >> (1 + rng() % 31);
        check(a, sh, d);
    }
}

// 1/d: the seed is within 2^-9 of 1/x over its interval and each Newton
// step squares the relative error (2^-18, then below the 2^-31 of the
// truncating products): below 2^-29.9 for every d. Exhaustive to 2^20, then
// every magnitude at random.
TEST(Recip, RelativeErrorForEveryMagnitude) {
    double worst = 0;
    auto check = [&](uint64_t d) {
        const qr::Recip r = qr::recip(d);
        ASSERT_GE(r.m, 0x80000000u) << d;
        worst = std::max(worst, std::fabs(std::ldexp(double(r.m), -r.shift) * double(d) - 1.0));
    };
    for (uint64_t d = 1; d <= (1u << 20); ++d) check(d);
    std::mt19937_64 rng(11);
    for (int bits = 20; bits < 63; ++bits)
        for (int i = 0; i < 20000; ++i) check((1ull << bits) | (rng() & ((1ull << bits) - 1)));
    EXPECT_LT(worst, std::ldexp(1.0, -29.9));
    EXPECT_GT(worst, std::ldexp(1.0, -33.0));  // the bound describes the arithmetic, not far above it
}

// ARMv6-M's recip (recip_halves: 16-bit halves, a two-product correction
// in the second step) gives recip's bits: every d to 2^20, every 64th
// normalised mantissa (d in [2^31, 2^32), which fixes every other d's
// result up to the shift), their neighbours, and at random. (Checked once
// over all 2^31 mantissas as well: no difference.)
TEST(Recip, HalvesFormGivesTheSameBits) {
    auto check = [](uint32_t d) {
        const qr::Recip a = qr::recip(d), b = qr::recip_halves(d);
        ASSERT_EQ(a.m, b.m) << d;
        ASSERT_EQ(a.shift, b.shift) << d;
    };
    for (uint32_t d = 1; d <= (1u << 20); ++d) check(d);
    for (uint64_t d = 1ull << 31; d < (1ull << 32); d += 64) check(uint32_t(d)), check(uint32_t(d + 1)), check(uint32_t(d + 63));
    std::mt19937 rng(13);
    for (int i = 0; i < 2000000; ++i) check(1 + (rng() >> (rng() % 32)));
}

TEST(Recip, MulRecipRoundsTheQuotient) {
    std::mt19937_64 rng(12);
    for (int bits = 0; bits < 62; ++bits)
        for (int i = 0; i < 2000; ++i) {
            const uint64_t d = (1ull << bits) | (rng() & ((1ull << bits) - 1));
            const qr::Recip r = qr::recip(d);
            const int64_t v = static_cast<int64_t>(rng() >> 3) - (int64_t{1} << 60);
            for (int extra : {0, 8}) {
                const long double exact = (long double)v / ((long double)d * std::ldexp(1.0L, extra));
                const long double got = (long double)qr::mul_recip(v, r, extra);
                ASSERT_LE(std::fabs(got - exact), 1.0L + std::fabs(exact) * std::ldexp(1.0L, -28)) << v << " / " << d;
            }
        }
}

// 2^30 / a over every input: a seed within 2^-9 and one Newton step
// (2^-18) in products cut to 16 bits (2^-15.x): below 2^-14.9.
TEST(Recip, Q30OfEverySmallInput) {
    double worst = 0;
    for (uint32_t a = 1; a < (1u << 15); ++a)
        worst = std::max(worst, std::fabs(qr::recip_q30(a) / (1073741824.0 / a) - 1.0));
    EXPECT_LT(worst, std::ldexp(1.0, -14.9));
}

// The normalised form: every input in [2^14, 2^15) gives a result in
// [2^15, 2^16) (what triangle setup relies on instead of counting its
// bits), and recip_q30 of every a is it shifted back.
TEST(Recip, Q30NormalisedFormHasSixteenBits) {
    for (uint32_t an = 1u << 14; an < (1u << 15); ++an) {
        const uint32_t y = qr::recip_q30_norm(an);
        ASSERT_GE(y, 1u << 15) << an;
        ASSERT_LT(y, 1u << 16) << an;
    }
    for (uint32_t a = 1; a < (1u << 15); ++a) {
        int up = 0;
        while ((a << up) < (1u << 14)) ++up;
        ASSERT_EQ(qr::recip_q30(a), qr::recip_q30_norm(a << up) << up) << a;
    }
}

// 1/sqrt(x): a seed within 2^-9, one Newton step (1.5 * 2^-18) in products
// whose operands are cut to 16 bits (four truncations of 2^-16 each): below
// 2^-13.9 over a dense sweep of [2^30, 2^32).
TEST(Rsqrt, DenseSweepRelativeError) {
    double worst = 0;
    for (uint64_t x = 1ull << 30; x < (1ull << 32); x += 257) {
        const double exact = 1.0 / std::sqrt(x / 4294967296.0);
        worst = std::max(worst, std::fabs(qr::rsqrt_q15(static_cast<uint32_t>(x)) / 32768.0 - exact) / exact);
    }
    EXPECT_LT(worst, std::ldexp(1.0, -13.9));
    EXPECT_GT(worst, std::ldexp(1.0, -16.0));
}

// normalize_q14: the input cut to 15 bits (2^-14 of its largest component),
// the rsqrt (2^-13.9) and the output's rounding (2^-15): each component
// within 2^-12.8 of the exact unit vector's, for every magnitude.
TEST(Normalize, RandomVectorsOfEveryMagnitude) {
    std::mt19937 rng(7);
    double worst = 0;
    for (int bits = 1; bits <= 31; ++bits)
        for (int i = 0; i < 3000; ++i) {
            std::uniform_int_distribution<int64_t> d(-(int64_t{1} << bits) + 1, (int64_t{1} << bits) - 1);
            const qr::Vec3i v{int32_t(d(rng)), int32_t(d(rng)), int32_t(d(rng))};
            if (v.x == 0 && v.y == 0 && v.z == 0) continue;
            const double n = std::sqrt(double(v.x) * v.x + double(v.y) * v.y + double(v.z) * v.z);
            const qr::Vec3s u = qr::normalize_q14(v);
            worst = std::max({worst, std::fabs(u.x / 16384.0 - v.x / n), std::fabs(u.y / 16384.0 - v.y / n),
                              std::fabs(u.z / 16384.0 - v.z / n)});
        }
    EXPECT_LT(worst, std::ldexp(1.0, -12.8));
    EXPECT_GT(worst, std::ldexp(1.0, -16.0));
}

TEST(Normalize, ZeroVectorGivesZero) {
    const qr::Vec3s u = qr::normalize_q14({0, 0, 0});
    EXPECT_EQ(u.x, 0);
    EXPECT_EQ(u.y, 0);
    EXPECT_EQ(u.z, 0);
}

TEST(Normalize, ExtremeComponents) {
    for (const qr::Vec3i v : {qr::Vec3i{INT32_MAX, INT32_MAX, INT32_MAX}, qr::Vec3i{INT32_MIN + 1, 0, 0}, qr::Vec3i{1, 0, 0},
                              qr::Vec3i{0, -1, 0}, qr::Vec3i{1, 1, 1}, qr::Vec3i{INT32_MIN, INT32_MIN, INT32_MIN}}) {
        const qr::Vec3s u = qr::normalize_q14(v);
        const double len = std::sqrt(double(u.x) * u.x + double(u.y) * u.y + double(u.z) * u.z) / 16384.0;
        EXPECT_NEAR(len, 1.0, std::ldexp(1.0, -12.8) * 3) << v.x << "," << v.y << "," << v.z;
    }
}

// The object-to-camera transform (vertex.h): the ARMv6-M form in 32x32->32
// products (TransformHalves) and the 64-bit multiply-accumulate form of the
// other targets (TransformWide) give the same bits, for random rotations
// (Q2.30 from unit quaternions, and the axis permutations with entries of
// exactly +-1), positions anywhere in |p| < 2^23 (and at its edges) and
// translations of either sign; both stay within 0.03 MU of R p + t.
TEST(Transform, HalvesAndWideGiveTheSameBits) {
    std::mt19937 rng(23);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    auto check = [&](const qr::RigidTransform& rt, int32_t x, int32_t y, int32_t z) {
        qr::vertex::TransformHalves h;
        qr::vertex::TransformWide w;
        qr::vertex::set_transform(rt, h);
        qr::vertex::set_transform(rt, w);
        const qr::Vec3i a = h.apply({x, y, z}), b = w.apply({x, y, z});
        ASSERT_EQ(a.x, b.x) << x << " " << y << " " << z;
        ASSERT_EQ(a.y, b.y) << x << " " << y << " " << z;
        ASSERT_EQ(a.z, b.z) << x << " " << y << " " << z;
        const int64_t p[3] = {x, y, z}, t[3] = {rt.translation.x, rt.translation.y, rt.translation.z};
        const int32_t got[3] = {a.x, a.y, a.z};
        for (int i = 0; i < 3; ++i) {
            double e = static_cast<double>(t[i]);
            for (int j = 0; j < 3; ++j) e += std::ldexp(static_cast<double>(rt.rotation.m[i][j]), -30) * static_cast<double>(p[j]);
            ASSERT_NEAR(got[i], e, 0.53) << i << ": " << x << " " << y << " " << z;
        }
    };
    const int32_t kMax = (1 << 23) - 1;
    for (int n = 0; n < 3000; ++n) {
        qr::RigidTransform rt{};
        if (n < 48) {  // a signed permutation: entries 0 and +-2^30
            const int perm[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
            for (int i = 0; i < 3; ++i) rt.rotation.m[i][perm[n % 6][i]] = ((n / 6) >> i) & 1 ? -(1 << 30) : (1 << 30);
        } else {
            double q[4], len = 0;
            for (double& c : q) c = unit(rng), len += c * c;
            len = std::sqrt(len);
            for (double& c : q) c /= len;
            const double a = q[0], b = q[1], c = q[2], d = q[3];
            const double m[3][3] = {{a * a + b * b - c * c - d * d, 2 * (b * c - a * d), 2 * (b * d + a * c)},
                                    {2 * (b * c + a * d), a * a - b * b + c * c - d * d, 2 * (c * d - a * b)},
                                    {2 * (b * d - a * c), 2 * (c * d + a * b), a * a - b * b - c * c + d * d}};
            for (int i = 0; i < 3; ++i)
                for (int j = 0; j < 3; ++j) rt.rotation.m[i][j] = static_cast<int32_t>(std::lround(std::ldexp(m[i][j], 30)));
        }
        rt.translation = {static_cast<int64_t>(unit(rng) * (1 << 28)), static_cast<int64_t>(unit(rng) * (1 << 28)),
                          static_cast<int64_t>(unit(rng) * (1 << 28))};
        for (int i = 0; i < 200; ++i) {
            const int32_t lim = (1 << (1 + rng() % 23)) - 1;  // |p| <= lim, lim up to 2^23 - 1
            auto coord = [&]() { return static_cast<int32_t>(rng() % (2u * lim + 1)) - lim; };
            check(rt, coord(), coord(), coord());
        }
        for (const int32_t e : {0, 1, -1, 255, 256, -256, -257, kMax, -kMax, kMax - 255, -kMax + 255})
            check(rt, e, -e, e);
    }
}

// The projection's x and y (vertex.h): the form without the normalisation
// of x (kshift 34..62, every vertex of the default scenes) against the
// normalised one, project_axis, for every magnitude of x and kshift, k
// anywhere in [2^30, 2^32) (the product of two mantissas), and at the edges
// where the rounding shift reaches 31 or 0.
TEST(Projection, UnnormalisedAxisGivesTheSameBits) {
    std::mt19937 rng(17);
    auto check = [](int32_t x, int32_t kp, int kshift) {
        bool wa = false, wb = false;
        const int32_t a = qr::vertex::project_axis(x, kp, kshift, wa);
        const int32_t b = qr::vertex::project_axis_unnormalised(x, kp, kshift, wb);
        ASSERT_EQ(a, b) << x << " " << kp << " " << kshift;
        ASSERT_EQ(wa, wb) << x << " " << kp << " " << kshift;
    };
    for (int kshift = 34; kshift <= 62; ++kshift)
        for (int bits = 0; bits <= 31; ++bits)
            for (int i = 0; i < 2000; ++i) {
                const int32_t kp = int32_t((1u << 29) + (rng() >> 2));
                const uint32_t mag = bits == 0 ? 0u : bits == 31 ? 0x7FFFFFFFu - (rng() >> 1) : (1u << (bits - 1)) + (rng() & ((1u << (bits - 1)) - 1));
                check(int32_t(mag), kp, kshift);
                check(-int32_t(mag), kp, kshift);
            }
    for (int kshift = 34; kshift <= 62; ++kshift)
        for (const int32_t kp : {int32_t(1u << 29), int32_t(0x7FFFFFFFu)})
            for (const int32_t x : {0, 1, -1, 2, -2, 3, -3, INT32_MAX, -INT32_MAX, int32_t(1u << 30), -int32_t(1u << 30)}) {
                check(x, kp, kshift);
                if (kshift - 33 < 31) {
                    const int32_t edge = int32_t(1u << (kshift - 33));
                    for (const int32_t d : {-1, 0, 1}) check(edge + d, kp, kshift), check(-(edge + d), kp, kshift);
                }
            }
}

class PowTable : public ::testing::TestWithParam<double> {};

TEST_P(PowTable, WithinTheBoundOverEveryQ20Input) {
    const double s = GetParam();
    const qr::host::PowTableData t = qr::host::make_pow_table(s);
    // Measured independently of the generator's own check.
    double worst = 0;
    for (uint32_t x = 0; x <= qr::kPowOne; ++x) {
        const double exact = std::pow(x / double(qr::kPowOne), s) * 255.0;
        worst = std::max(worst, std::fabs(qr::pow_lookup(t.view(), int32_t(x)) / 65536.0 * 255.0 - exact));
    }
    const double bound = QR_POW_TABLE_ERROR_MILLI / 1000.0;
    EXPECT_LE(worst, std::min(bound, 0.5)) << "s = " << s;
    EXPECT_NEAR(worst, t.max_error_levels, 1e-9) << "s = " << s;  // the generator reports what it built
#if QR_POW_METHOD == 0
    // Only as large as the bound needs: interpolation error h^2 s^2 / 8 (in
    // full scale) over u < ln(255 / c) / s, c = the cut-off (half the bound,
    // at most a quarter level), needs about ln(255 / c) sqrt(255 / (8 bound))
    // entries whatever s is; the power-of-two step can double that.
    const double cutoff = std::min(0.25, bound / 2);
    const double needed = std::log(255.0 / cutoff) * std::sqrt(255.0 / (8.0 * bound));
    EXPECT_LE(double(t.values.size()), 2.0 * needed + 3) << "s = " << s;
    if (s >= 8) EXPECT_GE(double(t.values.size()), 0.5 * needed) << "s = " << s;  // (s = 1 is linear: exact with 3)
#endif
    // Negative and over-one inputs are clamped, never wrap.
    EXPECT_EQ(qr::pow_lookup(t.view(), -5), 0u);
    EXPECT_EQ(qr::pow_lookup(t.view(), int32_t(qr::kPowOne) + 100), qr::pow_lookup(t.view(), int32_t(qr::kPowOne)));
}

INSTANTIATE_TEST_SUITE_P(Exponents, PowTable, ::testing::Values(1.0, 8.0, 32.0, 100.0, 127.0, 255.0, 1000.0));

TEST(PowTable, PeakIsExactlyOne) {
    for (double s : {100.0, 127.0, 255.0, 1000.0}) {
        const qr::host::PowTableData t = qr::host::make_pow_table(s);
        EXPECT_EQ(qr::pow_lookup(t.view(), int32_t(qr::kPowOne)), 65536u) << s;
        // Just below the peak: within half a level of x^s.
        const double x = (qr::kPowOne - 1) / double(qr::kPowOne);
        EXPECT_NEAR(qr::pow_lookup(t.view(), int32_t(qr::kPowOne - 1)) / 65536.0 * 255.0, std::pow(x, s) * 255.0, 0.5) << s;
    }
}

}  // namespace
