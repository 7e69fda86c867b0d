// Fixed-point routines against double: exhaustive where the input space is
// 16 bits or less (or 2^20 for the pow table's Q20 input), dense sweeps
// otherwise, each with an asserted maximum error.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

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

// The relative error rsqrt_q30 may have in this configuration (config.h),
// from its construction rather than from a measurement: the seed table's
// entries are within 2^-bits of 1/sqrt(x) over their interval, and a Newton
// step maps a relative error e to at most 1.5 e^2 (it never overshoots). The
// 32-bit steps cut their operands to 16 bits, which holds them near 2^-14
// whatever the seed.
double rsqrt_newton_bound() {
    double e = std::ldexp(1.0, -QR_RSQRT_TABLE_BITS);
    for (int i = 0; i < QR_RSQRT_NEWTON; ++i) e = 1.5 * e * e;
    return QR_RSQRT_32BIT && QR_RSQRT_NEWTON ? std::max(e, std::ldexp(1.0, -13)) : e;
}
// Plus the Q30 rounding of the steps (below 2^-28).
double rsqrt_error_bound() { return rsqrt_newton_bound() + std::ldexp(1.0, -28); }

TEST(Rsqrt, DenseSweepRelativeError) {
    // x in [1/4, 1) as Q32; result Q30. Every 257th input plus the interval ends.
    double worst = 0;
    for (uint64_t x = 1ull << 30; x < (1ull << 32); x += 257) {
        const double exact = 1.0 / std::sqrt(x / 4294967296.0);
        const double got = qr::rsqrt_q30(static_cast<uint32_t>(x)) / 1073741824.0;
        worst = std::max(worst, std::fabs(got - exact) / exact);
    }
    const double last = 1.0 / std::sqrt(0xFFFFFFFFu / 4294967296.0);
    worst = std::max(worst, std::fabs(qr::rsqrt_q30(0xFFFFFFFFu) / 1073741824.0 - last) / last);
    EXPECT_LT(worst, rsqrt_error_bound());
    // Where the Newton term dominates the rounding, the bound is not loose:
    // the sweep comes within a factor 2 of it (else the analysis above no
    // longer describes the code).
    if (!QR_RSQRT_32BIT && rsqrt_newton_bound() > 16 * std::ldexp(1.0, -28)) EXPECT_GT(worst, rsqrt_newton_bound() / 2);
}

TEST(Normalize, RandomVectorsOfEveryMagnitude) {
    std::mt19937 rng(7);
    double worst = 0;
    for (int bits = 1; bits <= 30; ++bits)
        for (int i = 0; i < 3000; ++i) {
            std::uniform_int_distribution<int32_t> d(-(1 << bits) + 1, (1 << bits) - 1);
            const qr::Vec3i v{d(rng), d(rng), d(rng)};
            if (v.x == 0 && v.y == 0 && v.z == 0) continue;
            const double n = std::sqrt(double(v.x) * v.x + double(v.y) * v.y + double(v.z) * v.z);
            const qr::Vec3i u = qr::normalize_unit(v);
            const double s = std::ldexp(1.0, qr::kUnitFrac);
            worst = std::max({worst, std::fabs(u.x / s - v.x / n), std::fabs(u.y / s - v.y / n), std::fabs(u.z / s - v.z / n)});
        }
    // The rsqrt's relative error scales every component (|component| <= 1),
    // plus a few units of the format's last place and of the 26-bit mantissa
    // normalize_unit keeps.
    EXPECT_LT(worst, rsqrt_error_bound() + 4.0 / std::ldexp(1.0, std::min(qr::kUnitFrac, 26)));
}

TEST(Recip, QuotientsOverEveryMagnitude) {
    std::mt19937_64 rng(11);
    for (int bits = 0; bits < 62; ++bits)
        for (int i = 0; i < 2000; ++i) {
            const uint64_t d = (1ull << bits) | (rng() & ((1ull << bits) - 1));
            const qr::Recip r = qr::recip(d);
            const double rel = std::fabs(std::ldexp(double(r.m), -r.shift) * double(d) - 1.0);
            ASSERT_LT(rel, std::ldexp(1.0, -29)) << d;
            const int64_t v = static_cast<int64_t>(rng() >> 3) - (int64_t{1} << 60);
            for (int extra : {0, 8}) {
                const long double exact = (long double)v / ((long double)d * std::ldexp(1.0L, extra));
                const long double got = (long double)qr::mul_recip(v, r, extra);
                ASSERT_LE(std::fabs(got - exact), 1.0L + std::fabs(exact) * std::ldexp(1.0L, -28)) << v << " / " << d;
            }
        }
}

TEST(Normalize, ZeroVectorGivesZero) {
    const qr::Vec3i u = qr::normalize_unit({0, 0, 0});
    EXPECT_EQ(u.x, 0);
    EXPECT_EQ(u.y, 0);
    EXPECT_EQ(u.z, 0);
}

TEST(Normalize, ExtremeComponents) {
    for (const qr::Vec3i v : {qr::Vec3i{INT32_MAX, INT32_MAX, INT32_MAX}, qr::Vec3i{INT32_MIN + 1, 0, 0}, qr::Vec3i{1, 0, 0},
                              qr::Vec3i{0, -1, 0}, qr::Vec3i{1, 1, 1}}) {
        const qr::Vec3i u = qr::normalize_unit(v);
        const double s = std::ldexp(1.0, qr::kUnitFrac);
        const double len = std::sqrt(double(u.x) * u.x + double(u.y) * u.y + double(u.z) * u.z) / s;
        EXPECT_NEAR(len, 1.0, rsqrt_error_bound() + 1e-7) << v.x << "," << v.y << "," << v.z;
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
