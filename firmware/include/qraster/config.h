// Compile-time switches of the integer core. Every point of the
// speed-against-error sweep (tools/report) is this same code built with other
// values; the defaults are the configuration the project ships and measures.
#pragma once

// Framebuffer format: QR_FMT_RGB565 (what the SPI panels take), QR_FMT_RGB888
// (for analysis) or QR_FMT_GRAY4 (16 grey levels, the SSD0323 OLED).
#define QR_FMT_RGB565 1
#define QR_FMT_RGB888 2
#define QR_FMT_GRAY4 3
#ifndef QR_PIXEL_FORMAT
#define QR_PIXEL_FORMAT QR_FMT_RGB565
#endif

// Sub-pixel bits of snapped screen coordinates. 8 (as GPUs do) keeps the
// position error below 1/512 pixel, so a steep s = 100 highlight moves by less
// than a tenth of a level; the edge functions widen to 64 bits only for
// triangles too large for 32 bits (see raster.h).
#ifndef QR_SUBPIXEL_BITS
#define QR_SUBPIXEL_BITS 8
#endif

// Depth buffer bits: 16 or 24. Depth is 1/w mapped per frame onto the mesh's
// bounding-sphere depth range, so 16 bits are spent only where the mesh is.
#ifndef QR_DEPTH_BITS
#define QR_DEPTH_BITS 16
#endif

// Fraction bits of unit vectors in the fragment program (N, L, V, R). 30 uses
// 32x32->64 products; 14 keeps every product inside 32 bits.
#ifndef QR_UNIT_FRAC
#define QR_UNIT_FRAC 30
#endif

// Reciprocal square root: index bits of the seed table (2..12; the table has
// 3 * 2^(bits - 2) entries) and Newton steps (0..3; 0 returns the seed). The
// relative error is about 2^-bits from the table and 1.5 e^2 after each step:
// 2^-15.4 with the defaults. One step is the default because the sweep
// (docs/report.md) finds a second one changes no image of the s = 100 scene
// beyond rounding luck while it costs 4% of phong's M3 instructions per pixel.
// The normalised vectors then come out slightly short, which lowers R.V: the
// hard case PeakHighlightThroughNormalisation (tests/test_hard_cases.cpp)
// bounds what that does to a Ks = 0.4 highlight at a quarter level for
// s = 100 and one level for s = 1000.
#ifndef QR_RSQRT_TABLE_BITS
#define QR_RSQRT_TABLE_BITS 8
#endif
#ifndef QR_RSQRT_NEWTON
#define QR_RSQRT_NEWTON 1
#endif
// 1: the Newton steps of rsqrt_q30 use 32x32->32 products only (what ARMv6-M
// multiplies in one instruction; 64-bit products call __aeabi_lmul there).
// The operands are cut to 16 bits, so the result keeps about 14 significant
// bits (relative error below 2^-14) however many steps run. 0 (the default):
// 64-bit products, 2^-15.4 relative error with the default table and one
// step, about 1e-8 with two.
#ifndef QR_RSQRT_32BIT
#define QR_RSQRT_32BIT 0
#endif

// Specular power: 0 = table indexed by 1 - x with linear interpolation (the
// default), 1 = table without interpolation (nearest entry), 2 = repeated
// squaring (exact for integer s, no table), 3 = table indexed by x itself,
// uniform over [0, 1], with linear interpolation: about the same step as
// method 0 for the same error bound, but it spans all of [0, 1] instead of
// the highlight's u < ln(1020) / s, so it is roughly s / 7 times larger.
#ifndef QR_POW_METHOD
#define QR_POW_METHOD 0
#endif
// Error bound of the generated pow table, in thousandths of an 8-bit level of
// a full-scale specular term (host/pow_table_gen.h's make_pow_table default):
// the generator picks the largest power-of-two step whose exhaustive error
// over every Q20 input stays within it, and methods 0 and 1 end their table
// where x^s falls below half the bound (at most a quarter level). Smaller
// bounds give larger tables. 100 (170 entries for s = 100): the sweep finds
// the phong image as close to the reference as with exact x^s (repeated
// squaring) within rounding luck, where 450 (72 entries) adds 21% to the mean
// error.
#ifndef QR_POW_TABLE_ERROR_MILLI
#define QR_POW_TABLE_ERROR_MILLI 100
#endif
