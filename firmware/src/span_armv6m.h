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

#undef QR_SPAN_START
#undef QR_SPAN_NEXT
#undef QR_SPAN_HIDDEN
#undef QR_SPAN_LEAVE
#undef QR_PLANE_AT
#undef QR_STR

}  // namespace raster
}  // namespace qr
#endif
