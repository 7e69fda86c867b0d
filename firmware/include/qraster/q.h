// Every fixed-point format of the integer core, its range, and the few
// rounding primitives that move between them. The type names say the format
// (as CMSIS-DSP's q15_t/q31_t do): a reader never guesses the fraction bits.
//
//   Format          type      value                     range / notes
//   --------------  --------  ------------------------  ---------------------------------
//   length (LU)     int32_t   x * 2^-length_frac world   |x| < 2^30; length_frac is chosen
//                             units                      per scene by the host from its
//                                                        bounds (scene.h)
//   mesh position   int32_t   MU = LU * 2^-8             |x| < 2^23: 8 bits finer than LU, so
//                                                        vertices land on the sub-pixel grid
//   camera space    int32_t   CU = MU                    |x| < 2^30 (host refuses cameras
//                                                        farther than 2^22 LU from the mesh)
//   mesh normal     q14_t     Q1.14 (int16)              unit vectors, [-1, 1]
//   rotation        q30_t     Q2.30 (int32)              rotation matrix entries, [-1, 1];
//                                                        split Q15 + 15 bits for the vertex
//                                                        stage (vertex.h)
//   unit vector     Vec3s     Q1.14 (int16)              N, L, V of the lighting (lighting.h)
//   colour          qc16_t    Q15.16 (int32)             1.0 = 65536; may exceed 1 before
//                                                        the clamp at the store
//   colour levels   int32_t   8-bit levels as Q16        what the shaders compute and
//                                                        interpolate (shader.h, MaterialLevels)
//   pow input       uint32_t  Q20                        u = 1 - x in [0, 1] (pow_table.h)
//   screen coord    int32_t   Q.QR_SUBPIXEL_BITS pixels  inside the guard band (setup.h)
//   barycentric     int32_t   Q15                        at span starts (setup.h)
//   stepped value   uint32_t  a varying in its shader's  modular, one add per pixel
//                             units (Frag::kVaryings)    (setup.h Plane, traverse.h)
//   depth           depth_t   unsigned, QR_DEPTH_BITS    0 = nearest
#pragma once
#include <stdint.h>

#include "qraster/config.h"

namespace qr {

typedef int16_t q14_t;
typedef int32_t q30_t;
typedef int32_t qc16_t;

constexpr int kQ14 = 14;
constexpr int kQ30 = 30;
constexpr int kColourFrac = 16;
constexpr qc16_t kColourOne = 1 << kColourFrac;
constexpr int kSubpixelBits = QR_SUBPIXEL_BITS;
constexpr int kMeshFineBits = 8;  // MU = LU * 2^-kMeshFineBits

static_assert(QR_SUBPIXEL_BITS >= 4 && QR_SUBPIXEL_BITS <= 8, "QR_SUBPIXEL_BITS out of range");

#if QR_DEPTH_BITS == 16
typedef uint16_t depth_t;
#elif QR_DEPTH_BITS == 24
typedef uint32_t depth_t;  // 24 significant bits: the interpolants are limited to 2^24 (raster.h)
#else
#error "QR_DEPTH_BITS must be 16 or 24"
#endif
constexpr uint32_t kDepthMax = (1u << QR_DEPTH_BITS) - 1u;

// Round-to-nearest arithmetic shift right (ties toward +infinity), for shift
// in 1..31: floor((v + 2^(shift - 1)) / 2^shift) is floor(v / 2^shift) plus
// bit shift - 1 of v, in 32 bits for every v (the 64-bit sum cost 6
// instructions a call on the M3, 11 on the M0: position_lu, mcu-profile).
// Written without shifting negative values left, so UBSan stays quiet.
constexpr int32_t rshift_round(int32_t v, int shift) {
    return (v >> shift) + ((v >> (shift - 1)) & 1);
}
constexpr int64_t rshift_round64(int64_t v, int shift) {
    return (v + (int64_t{1} << (shift - 1))) >> shift;
}

// Multiply two Q2.30 values, rounding.
constexpr q30_t mul_q30(q30_t a, q30_t b) {
    return static_cast<q30_t>(rshift_round64(static_cast<int64_t>(a) * b, kQ30));
}

constexpr int32_t clamp_i32(int32_t v, int32_t lo, int32_t hi) {
    return v < lo ? lo : (v > hi ? hi : v);
}
constexpr int64_t clamp_i64(int64_t v, int64_t lo, int64_t hi) {
    return v < lo ? lo : (v > hi ? hi : v);
}

}  // namespace qr
