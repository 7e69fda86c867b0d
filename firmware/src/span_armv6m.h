// Stage 4's span loop on ARMv6-M for the programs that write their stepped
// levels unchanged (Frag::kLevels: rgb = v >> 16, the per-vertex modes'
// affine colour), into an RGB565 target with a 16-bit depth buffer: each
// span's start from the barycentrics, then its pixels.
//
// The same arithmetic as run_spans in traverse.h, so the same bits: l1, l2
// from the edge functions at the span's first pixel (Bary::l1, l2), the
// depth and each level as base + ((l1 d1 + l2 d2) >> row_shift) (plane_at),
// then per pixel the depth z >> 14 tested against the buffer (unsigned,
// nearer is smaller), each level v >> 16 clamped to [0, 255] by one unsigned
// test (out of range: 0 or 255 by its sign), the RGB565 store's rounding
// tables, every value stepped by one add modulo 2^32. What differs is only
// where the values live: the Cortex-M0 has 8 low registers for its
// arithmetic and loads, and GCC's allocation of run_spans kept the steps and
// the table bases on the stack and shuffled the starts through the high
// registers. Here the four values and the two pointers the loads use stay in
// r0-r7, the four steps, the span's last pixel and the 6-bit table in r8-r12
// and lr, which ADD and CMP reach directly: 31 instructions a covered pixel,
// 16 a hidden one, about 90 a span's start (mcu-profile, mps2-m0 build,
// pose 0: the pixels alone in assembly took gouraud from 6.165 M to 6.007 M
// instructions a frame; the starts too, 5.296 M to 5.128 M).
// firmware.mps2.m0.level_span checks it on the device against the C++.
#pragma once
#include <stddef.h>
#include <stdint.h>

#include "qraster/framebuffer.h"

#if defined(__ARM_ARCH_6M__) && QR_PIXEL_FORMAT == QR_FMT_RGB565 && QR_DEPTH_BITS == 16
#define QR_SPAN_ARMV6M 1

namespace qr {
namespace raster {

// A triangle's spans for level_spans: the walker's spans (count >= 1), the
// barycentrics and planes their starts come from (traverse.h's Bary, setup.h's
// Plane: depth, then the three levels), and what the pixels need. The asm
// reads it, Bary, Plane and SpanStart by the offsets checked in traverse.h.
struct LevelJob {
    const void* span;        // 0: SpanStart[count]
    int32_t count;           // 4
    const void* bary;        // 8: Bary
    const void* depth;       // 12: Plane
    const void* levels;      // 16: Plane[3]
    uint8_t* depth_row0;     // 20: the depth buffer's row 0 (of the frame), bytes
    int32_t row_bytes;       // 24
    int32_t colour_offset;   // 28: colour buffer - depth buffer, bytes
    uint32_t hidden;         // 32: fragments that failed the depth test (added to)
    uint32_t fragments;      // 36: fragments (added to)
    const uint8_t* to5;      // 40
    const uint8_t* to6;      // 44
};
static_assert(offsetof(LevelJob, hidden) == 32 && offsetof(LevelJob, to6) == 44, "LevelJob layout");

// level_spans' and flat_spans' span start (label 20): with r0 the job, the
// span's fragments counted, its first pixel in r5, its last in r12, l1 in r4,
// l2 in r6 (r1-r3 and r7 clobbered).
#define QR_SPAN_START \
        "20:\n\t"  /* the next span: r2 y, r3 x0, r4 x1 */ \
        "ldr r1, [r0, #0]\n\t" \
        "ldmia r1!, {r2, r3, r4}\n\t" \
        "str r1, [r0, #0]\n\t" \
        "subs r5, r4, r3\n\t" \
        "adds r5, #1\n\t" \
        "ldr r6, [r0, #36]\n\t" \
        "adds r6, r6, r5\n\t" \
        "str r6, [r0, #36]\n\t" \
        "ldr r5, [r0, #24]\n\t"  /* its row, its last pixel (r12) and its first (r5) */ \
        "muls r5, r2\n\t" \
        "ldr r6, [r0, #20]\n\t" \
        "adds r5, r5, r6\n\t" \
        "lsls r4, r4, #1\n\t" \
        "adds r4, r4, r5\n\t" \
        "mov r12, r4\n\t" \
        "lsls r6, r3, #1\n\t" \
        "adds r5, r5, r6\n\t" \
        "ldr r1, [r0, #8]\n\t"  /* l1 = ((e2 + x0 ex2 + y ey2) >> shift) inv >> 15 (unsigned), in r4 */ \
        "ldr r4, [r1, #4]\n\t" \
        "muls r4, r3\n\t" \
        "ldr r6, [r1, #8]\n\t" \
        "muls r6, r2\n\t" \
        "adds r4, r4, r6\n\t" \
        "ldr r6, [r1, #0]\n\t" \
        "adds r4, r4, r6\n\t" \
        "ldr r6, [r1, #24]\n\t" \
        "lsrs r4, r6\n\t" \
        "ldr r7, [r1, #28]\n\t" \
        "muls r4, r7\n\t" \
        "lsrs r4, r4, #15\n\t" \
        "ldr r6, [r1, #16]\n\t"  /* l2 from e0, ex0, ey0, in r6 */ \
        "muls r6, r3\n\t" \
        "ldr r3, [r1, #20]\n\t" \
        "muls r3, r2\n\t" \
        "adds r6, r6, r3\n\t" \
        "ldr r3, [r1, #12]\n\t" \
        "adds r6, r6, r3\n\t" \
        "ldr r3, [r1, #24]\n\t" \
        "lsrs r6, r3\n\t" \
        "muls r6, r7\n\t" \
        "lsrs r6, r6, #15\n\t"

// The value of the plane at r1 at the span's start, l1 in r4 and l2 in r6:
// base + ((l1 d1 + l2 d2) >> row_shift), into DST (r2, r3 clobbered).
#define QR_STR(x) #x
#define QR_PLANE_AT(DST, BASE, D1, D2, RS) \
        "ldr r2, [r1, #" QR_STR(D1) "]\n\t" \
        "muls r2, r4\n\t" \
        "ldr r3, [r1, #" QR_STR(D2) "]\n\t" \
        "muls r3, r6\n\t" \
        "adds r2, r2, r3\n\t" \
        "ldr r3, [r1, #" QR_STR(RS) "]\n\t" \
        "asrs r2, r3\n\t" \
        "ldr r3, [r1, #" QR_STR(BASE) "]\n\t" \
        "adds " QR_STR(DST) ", r2, r3\n\t"

// After a span: the next one (label 20) while spans are left, else out (label 10).
#define QR_SPAN_NEXT \
        "ldr r0, [sp]\n\t"  /* the spans left */ \
        "ldr r1, [r0, #4]\n\t" \
        "subs r1, #1\n\t" \
        "str r1, [r0, #4]\n\t" \
        "bne 20b\n\t" \
        "b 10f\n\t"

// Label 5, a fragment behind the buffer: counted, then the steps (label 9).
#define QR_SPAN_HIDDEN \
        "5:\n\t"  /* hidden */ \
        "ldr r6, [sp]\n\t" \
        "ldr r7, [r6, #32]\n\t" \
        "adds r7, #1\n\t" \
        "str r7, [r6, #32]\n\t" \
        "b 9b\n\t"

// Label 10: the asm's frame, r7 and lr restored.
#define QR_SPAN_LEAVE \
        "10:\n\t" \
        "add sp, #8\n\t" \
        "pop {r6, r7}\n\t"  /* the saved r7 and lr */ \
        "mov lr, r7\n\t" \
        "mov r7, r6\n\t" \
        ".syntax divided\n\t"  /* GCC's mode for inline asm */

// Every span of the job: its start (l1, l2 from the edge functions, then
// base + ((l1 d1 + l2 d2) >> row_shift) for the depth and each level, as
// run_spans does), then its pixels.
inline void level_spans(LevelJob* job) {
    register LevelJob* r0 __asm("r0") = job;
    __asm volatile(
        ".syntax unified\n\t"
        // lr is not a register GCC lets an asm name: saved here, with r7 (the
        // frame pointer of an unoptimised build); then [sp] = job and
        // [sp + 4] = the colour offset.
        "push {r7, lr}\n\t"
        "ldr r1, [r0, #28]\n\t"
        "push {r0, r1}\n\t"
        "ldr r1, [r0, #12]\n\t"  // the steps: depth, the three levels (Plane::gx)
        "ldr r2, [r1, #16]\n\t"
        "mov r8, r2\n\t"
        "ldr r1, [r0, #16]\n\t"
        "ldr r2, [r1, #16]\n\t"
        "mov r9, r2\n\t"
        "ldr r2, [r1, #36]\n\t"
        "mov r10, r2\n\t"
        "ldr r2, [r1, #56]\n\t"
        "mov r11, r2\n\t"
        "ldr r2, [r0, #44]\n\t"
        "mov lr, r2\n\t"
        QR_SPAN_START
        "ldr r1, [r0, #16]\n\t"  // the levels' starts, the last first, on the stack
        QR_PLANE_AT(r2, 40, 44, 48, 52)
        "push {r2}\n\t"
        QR_PLANE_AT(r2, 20, 24, 28, 32)
        "push {r2}\n\t"
        QR_PLANE_AT(r2, 0, 4, 8, 12)
        "push {r2}\n\t"
        "ldr r1, [r0, #12]\n\t"  // the depth's
        QR_PLANE_AT(r2, 0, 4, 8, 12)
        "push {r2}\n\t"
        "ldr r7, [r0, #40]\n\t"
        "movs r0, r5\n\t"
        "movs r5, r7\n\t"
        "pop {r1, r2, r3, r4}\n\t"
        "1:\n\t"  // r0 depth pointer, r1 z, r2-r4 levels, r5 to5, lr to6, r12 the last pixel
        "ldrh r6, [r0]\n\t"
        "lsrs r7, r1, #14\n\t"
        "cmp r7, r6\n\t"
        "bhs 5f\n\t"
        "strh r7, [r0]\n\t"
        "asrs r6, r2, #16\n\t"
        "cmp r6, #255\n\t"
        "bhi 6f\n\t"
        "2:\n\t"
        "ldrb r7, [r5, r6]\n\t"
        "lsls r7, r7, #11\n\t"
        "asrs r6, r3, #16\n\t"
        "cmp r6, #255\n\t"
        "bhi 7f\n\t"
        "3:\n\t"
        "add r6, lr\n\t"
        "ldrb r6, [r6]\n\t"
        "lsls r6, r6, #5\n\t"
        "orrs r7, r6\n\t"
        "asrs r6, r4, #16\n\t"
        "cmp r6, #255\n\t"
        "bhi 8f\n\t"
        "4:\n\t"
        "ldrb r6, [r5, r6]\n\t"
        "orrs r7, r6\n\t"
        "ldr r6, [sp, #4]\n\t"
        "strh r7, [r0, r6]\n\t"
        "9:\n\t"
        "add r1, r8\n\t"
        "add r2, r9\n\t"
        "add r3, r10\n\t"
        "add r4, r11\n\t"
        "adds r0, #2\n\t"
        "cmp r0, r12\n\t"
        "bls 1b\n\t"
        QR_SPAN_NEXT
        QR_SPAN_HIDDEN
        "6:\n\t"  // a level outside [0, 255]: 0 below, 255 above
        "asrs r6, r2, #31\n\t"
        "mvns r6, r6\n\t"
        "lsrs r6, r6, #24\n\t"
        "b 2b\n\t"
        "7:\n\t"
        "asrs r6, r3, #31\n\t"
        "mvns r6, r6\n\t"
        "lsrs r6, r6, #24\n\t"
        "b 3b\n\t"
        "8:\n\t"
        "asrs r6, r4, #31\n\t"
        "mvns r6, r6\n\t"
        "lsrs r6, r6, #24\n\t"
        "b 4b\n\t"
        QR_SPAN_LEAVE
        : "+l"(r0)
        :
        : "r1", "r2", "r3", "r4", "r5", "r6", "r8", "r9", "r10", "r11", "r12", "cc", "memory");
}

// The same for a flat program (no varyings, one pixel value for the
// triangle): each span's depth start, then the depth test and the store.
// LevelJob's levels, to5 and to6 unused; `pixel` the value stored.
inline void flat_spans(LevelJob* job, uint32_t pixel) {
    register LevelJob* r0 __asm("r0") = job;
    register uint32_t r1 __asm("r1") = pixel;
    __asm volatile(
        ".syntax unified\n\t"
        // [sp] = job, [sp + 4] = the colour offset; the pixel value in r9,
        // the depth's step in r8.
        "push {r7, lr}\n\t"
        "mov r9, r1\n\t"
        "ldr r1, [r0, #28]\n\t"
        "push {r0, r1}\n\t"
        "ldr r1, [r0, #12]\n\t"
        "ldr r2, [r1, #16]\n\t"
        "mov r8, r2\n\t"
        QR_SPAN_START
        "ldr r1, [r0, #12]\n\t"  // the depth's start in r1
        QR_PLANE_AT(r1, 0, 4, 8, 12)
        "ldr r4, [sp, #4]\n\t"  // r4 the colour offset, r5 the depth pointer
        "mov r2, r9\n\t"        // r2 the pixel
        "1:\n\t"
        "ldrh r6, [r5]\n\t"
        "lsrs r7, r1, #14\n\t"
        "cmp r7, r6\n\t"
        "bhs 5f\n\t"
        "strh r7, [r5]\n\t"
        "strh r2, [r5, r4]\n\t"
        "9:\n\t"
        "add r1, r8\n\t"
        "adds r5, #2\n\t"
        "cmp r5, r12\n\t"
        "bls 1b\n\t"
        QR_SPAN_NEXT
        QR_SPAN_HIDDEN
        QR_SPAN_LEAVE
        : "+l"(r0), "+l"(r1)
        :
        : "r2", "r3", "r4", "r5", "r6", "r8", "r9", "r10", "r11", "r12", "cc", "memory");
}

// The fragment program of the Phong mode's triangles that no highlight can
// reach (PhongFrag<2>, shaders_cpp/phong.h) over every span of a triangle,
// the same bits as its C++: per pixel N = v[0..2] >> 14 and L = v[3..5] >>
// 14 (arithmetic), |N|^2, |L|^2 and N.L in 32-bit products, 1/|N| and 1/|L|
// from the seed table's entry q >> 21 and one Newton step (phong::inv_length:
// y = ((e >> 16) (((3 << 26) - (q >> 14) (e & 0xFFFF)) >> 12)) >> 15), n_cos
// = (((((N.L + 2^13) >> 14) yl) >> 14) yn) >> 14 and each level (ambient +
// ((diffuse max(n_cos, 0)) >> diffuse_shift)) >> 16, then level_spans' clamp
// and store. The six varyings live in r8-r12 and lr, where one ADD steps
// each from the steps loaded by one LDM; the depth pointer, depth, its step
// and the span's last pixel sit on the stack, loaded and stored by LDM/STM.
// firmware.mps2.m0.level_span checks it on the device against the C++.
struct UnitDiffuseJob {
    LevelJob level;          // levels: Plane[6] (N, then L)
    const uint32_t* seeds;   // 48: phong::kLengthSeeds.e
    const void* material;    // 52: MaterialLevels: ambient[3] at 0, diffuse[3] at 12, diffuse_shift at 36
};
static_assert(offsetof(UnitDiffuseJob, seeds) == 48 && offsetof(UnitDiffuseJob, material) == 52, "UnitDiffuseJob layout");

// The asm's frame (bytes from sp): 0 the job, 4 the colour offset, 8 the
// seeds, 12 3 << 26, 16 2^13, 20 the material, 24 to5, 28 to6, 32 the six
// steps, 56 the depth pointer, 60 the depth, 64 the span's last pixel, 68
// the depth's step.
inline void unit_diffuse_spans(UnitDiffuseJob* job) {
    register UnitDiffuseJob* r0 __asm("r0") = job;
    __asm volatile(
        ".syntax unified\n\t"
        "push {r7, lr}\n\t"
        "sub sp, #72\n\t"
        "str r0, [sp, #0]\n\t"
        "ldr r1, [r0, #28]\n\t"
        "str r1, [sp, #4]\n\t"
        "ldr r1, [r0, #48]\n\t"
        "str r1, [sp, #8]\n\t"
        "movs r1, #3\n\t"
        "lsls r1, r1, #26\n\t"
        "str r1, [sp, #12]\n\t"
        "movs r1, #1\n\t"
        "lsls r1, r1, #13\n\t"
        "str r1, [sp, #16]\n\t"
        "ldr r1, [r0, #52]\n\t"
        "str r1, [sp, #20]\n\t"
        "ldr r1, [r0, #40]\n\t"
        "str r1, [sp, #24]\n\t"
        "ldr r1, [r0, #44]\n\t"
        "str r1, [sp, #28]\n\t"
        "ldr r1, [r0, #16]\n\t"  // the varyings' steps (Plane::gx)
        "ldr r2, [r1, #16]\n\t"
        "str r2, [sp, #32]\n\t"
        "ldr r2, [r1, #36]\n\t"
        "str r2, [sp, #36]\n\t"
        "ldr r2, [r1, #56]\n\t"
        "str r2, [sp, #40]\n\t"
        "ldr r2, [r1, #76]\n\t"
        "str r2, [sp, #44]\n\t"
        "ldr r2, [r1, #96]\n\t"
        "str r2, [sp, #48]\n\t"
        "ldr r2, [r1, #116]\n\t"
        "str r2, [sp, #52]\n\t"
        "ldr r1, [r0, #12]\n\t"  // the depth's
        "ldr r2, [r1, #16]\n\t"
        "str r2, [sp, #68]\n\t"
        QR_SPAN_START
        "mov r7, r12\n\t"        // the last pixel
        "ldr r1, [r0, #16]\n\t"  // the varyings' starts into r8-r12, lr
        QR_PLANE_AT(r2, 0, 4, 8, 12)
        "mov r8, r2\n\t"
        QR_PLANE_AT(r2, 20, 24, 28, 32)
        "mov r9, r2\n\t"
        QR_PLANE_AT(r2, 40, 44, 48, 52)
        "mov r10, r2\n\t"
        QR_PLANE_AT(r2, 60, 64, 68, 72)
        "mov r11, r2\n\t"
        QR_PLANE_AT(r2, 80, 84, 88, 92)
        "mov r12, r2\n\t"
        QR_PLANE_AT(r2, 100, 104, 108, 112)
        "mov lr, r2\n\t"
        "ldr r1, [r0, #12]\n\t"  // the depth's, in r1
        QR_PLANE_AT(r1, 0, 4, 8, 12)
        "movs r0, r5\n\t"        // r0 the depth pointer
        "add r2, sp, #56\n\t"
        "stmia r2!, {r0, r1, r7}\n\t"
        "b 1f\n\t"
        "5:\n\t"  // hidden: counted, then the steps
        "ldr r6, [sp]\n\t"
        "ldr r7, [r6, #32]\n\t"
        "adds r7, #1\n\t"
        "str r7, [r6, #32]\n\t"
        "b 9f\n\t"
        "6:\n\t"  // a level outside [0, 255]: 0 below, 255 above
        "asrs r0, r0, #31\n\t"
        "mvns r0, r0\n\t"
        "lsrs r0, r0, #24\n\t"
        "b 2f\n\t"
        "7:\n\t"
        "asrs r1, r1, #31\n\t"
        "mvns r1, r1\n\t"
        "lsrs r1, r1, #24\n\t"
        "b 3f\n\t"
        "8:\n\t"
        "asrs r2, r2, #31\n\t"
        "mvns r2, r2\n\t"
        "lsrs r2, r2, #24\n\t"
        "b 4f\n\t"
        "1:\n\t"  // r0 the depth pointer, r1 the depth
        "lsrs r2, r1, #14\n\t"
        "ldrh r3, [r0]\n\t"
        "cmp r2, r3\n\t"
        "bhs 5b\n\t"
        "strh r2, [r0]\n\t"
        "mov r0, r8\n\t"  // N in r0-r2, L in r3-r5
        "asrs r0, r0, #14\n\t"
        "mov r1, r9\n\t"
        "asrs r1, r1, #14\n\t"
        "mov r2, r10\n\t"
        "asrs r2, r2, #14\n\t"
        "mov r3, r11\n\t"
        "asrs r3, r3, #14\n\t"
        "mov r4, r12\n\t"
        "asrs r4, r4, #14\n\t"
        "mov r5, lr\n\t"
        "asrs r5, r5, #14\n\t"
        "movs r6, r0\n\t"  // N.L in r6
        "muls r6, r3\n\t"
        "movs r7, r1\n\t"
        "muls r7, r4\n\t"
        "adds r6, r6, r7\n\t"
        "movs r7, r2\n\t"
        "muls r7, r5\n\t"
        "adds r6, r6, r7\n\t"
        "muls r0, r0\n\t"  // |N|^2 in r0
        "muls r1, r1\n\t"
        "adds r0, r0, r1\n\t"
        "muls r2, r2\n\t"
        "adds r0, r0, r2\n\t"
        "muls r3, r3\n\t"  // |L|^2 in r3
        "muls r4, r4\n\t"
        "adds r3, r3, r4\n\t"
        "muls r5, r5\n\t"
        "adds r3, r3, r5\n\t"
        "ldr r4, [sp, #8]\n\t"  // yl = inv_length(|L|^2) in r3
        "lsrs r1, r3, #21\n\t"
        "lsls r1, r1, #2\n\t"
        "ldr r1, [r4, r1]\n\t"
        "lsrs r3, r3, #14\n\t"
        "uxth r2, r1\n\t"
        "muls r3, r2\n\t"
        "ldr r2, [sp, #12]\n\t"
        "subs r3, r2, r3\n\t"
        "asrs r3, r3, #12\n\t"
        "lsrs r1, r1, #16\n\t"
        "muls r3, r1\n\t"
        "asrs r3, r3, #15\n\t"
        "lsrs r1, r0, #21\n\t"  // yn = inv_length(|N|^2) in r0
        "lsls r1, r1, #2\n\t"
        "ldr r1, [r4, r1]\n\t"
        "lsrs r0, r0, #14\n\t"
        "uxth r5, r1\n\t"
        "muls r0, r5\n\t"
        "subs r0, r2, r0\n\t"
        "asrs r0, r0, #12\n\t"
        "lsrs r1, r1, #16\n\t"
        "muls r0, r1\n\t"
        "asrs r0, r0, #15\n\t"
        "ldr r1, [sp, #16]\n\t"  // n_cos, then max(n_cos, 0), in r6
        "adds r6, r6, r1\n\t"
        "asrs r6, r6, #14\n\t"
        "muls r6, r3\n\t"
        "asrs r6, r6, #14\n\t"
        "muls r6, r0\n\t"
        "asrs r6, r6, #14\n\t"
        "asrs r1, r6, #31\n\t"
        "bics r6, r1\n\t"
        "ldr r7, [sp, #20]\n\t"  // the levels in r0-r2
        "ldmia r7!, {r0, r1, r2, r3, r4, r5}\n\t"
        "ldr r7, [r7, #12]\n\t"
        "muls r3, r6\n\t"
        "asrs r3, r7\n\t"
        "adds r0, r0, r3\n\t"
        "asrs r0, r0, #16\n\t"
        "muls r4, r6\n\t"
        "asrs r4, r7\n\t"
        "adds r1, r1, r4\n\t"
        "asrs r1, r1, #16\n\t"
        "muls r5, r6\n\t"
        "asrs r5, r7\n\t"
        "adds r2, r2, r5\n\t"
        "asrs r2, r2, #16\n\t"
        "ldr r4, [sp, #24]\n\t"  // the store
        "cmp r0, #255\n\t"
        "bhi 6b\n\t"
        "2:\n\t"
        "ldrb r0, [r4, r0]\n\t"
        "lsls r0, r0, #11\n\t"
        "cmp r1, #255\n\t"
        "bhi 7b\n\t"
        "3:\n\t"
        "ldr r3, [sp, #28]\n\t"
        "ldrb r1, [r3, r1]\n\t"
        "lsls r1, r1, #5\n\t"
        "orrs r0, r1\n\t"
        "cmp r2, #255\n\t"
        "bhi 8b\n\t"
        "4:\n\t"
        "ldrb r2, [r4, r2]\n\t"
        "orrs r0, r2\n\t"
        "ldr r1, [sp, #56]\n\t"
        "ldr r3, [sp, #4]\n\t"
        "strh r0, [r1, r3]\n\t"
        "9:\n\t"  // the steps
        "add r7, sp, #32\n\t"
        "ldmia r7!, {r0, r1, r2, r3, r4, r5}\n\t"
        "add r8, r0\n\t"
        "add r9, r1\n\t"
        "add r10, r2\n\t"
        "add r11, r3\n\t"
        "add r12, r4\n\t"
        "add lr, r5\n\t"
        "ldmia r7!, {r0, r1, r2, r3}\n\t"  // depth pointer, depth, last pixel, depth step
        "adds r0, #2\n\t"
        "adds r1, r1, r3\n\t"
        "subs r7, #16\n\t"
        "stmia r7!, {r0, r1}\n\t"
        "cmp r0, r2\n\t"
        "bls 1b\n\t"
        "ldr r0, [sp]\n\t"  // the spans left (QR_SPAN_NEXT, with a branch beyond bne's reach)
        "ldr r1, [r0, #4]\n\t"
        "subs r1, #1\n\t"
        "str r1, [r0, #4]\n\t"
        "beq 10f\n\t"
        "b 20b\n\t"
        "10:\n\t"
        "add sp, #72\n\t"
        "pop {r6, r7}\n\t"  // the saved r7 and lr
        "mov lr, r7\n\t"
        "mov r7, r6\n\t"
        ".syntax divided\n\t"
        : "+l"(r0)
        :
        : "r1", "r2", "r3", "r4", "r5", "r6", "r8", "r9", "r10", "r11", "r12", "cc", "memory");
}

#undef QR_SPAN_START
#undef QR_SPAN_NEXT
#undef QR_SPAN_HIDDEN
#undef QR_SPAN_LEAVE
#undef QR_PLANE_AT
#undef QR_STR

}  // namespace raster
}  // namespace qr
#endif
