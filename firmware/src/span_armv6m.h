// Stage 4's pixel loop on ARMv6-M for the programs that write their stepped
// levels unchanged (Frag::kLevels: rgb = v >> 16, the per-vertex modes'
// affine colour), into an RGB565 target with a 16-bit depth buffer.
//
// The same arithmetic as run_spans' loop in traverse.h, so the same bits:
// depth z >> 14 tested against the buffer (unsigned, nearer is smaller), each
// level v >> 16 clamped to [0, 255] by one unsigned test (out of range: 0 or
// 255 by its sign), the RGB565 store's rounding tables, every value stepped
// by one add modulo 2^32. What differs is only where the values live: the
// Cortex-M0 has 8 low registers for its arithmetic and loads, and GCC's
// allocation of run_spans' loop kept the steps and the table bases on the
// stack. Here the four values and the two pointers the loads use stay in
// r0-r7, the four steps, the span's last pixel and the 6-bit table in r8-r12
// and lr, which ADD and CMP reach directly: 31 instructions a covered pixel,
// 16 a hidden one, 18 to enter and leave a span (mcu-profile, mps2-m0 build:
// gouraud pose 0 6.165 M to 6.007 M instructions a frame, diffuse 5.865 M to
// 5.733 M).
#pragma once
#include <stddef.h>
#include <stdint.h>

#include "qraster/framebuffer.h"

#if defined(__ARM_ARCH_6M__) && QR_PIXEL_FORMAT == QR_FMT_RGB565 && QR_DEPTH_BITS == 16
#define QR_SPAN_ARMV6M 1

namespace qr {
namespace raster {

// What a triangle's spans share; the asm below reads it by these offsets.
struct LevelSteps {
    uint32_t dz;            // 0: the depth's step (depth << 14)
    uint32_t dc[3];         // 4, 8, 12: the levels' steps (Q16)
    int32_t colour_offset;  // 16: colour buffer - depth buffer, bytes
    uint32_t hidden;        // 20: fragments that failed the depth test (added to)
    const uint8_t* to6;     // 24
};
static_assert(offsetof(LevelSteps, hidden) == 20 && offsetof(LevelSteps, to6) == 24, "LevelSteps layout");

// The pixels depth[0 .. last - depth] of one span: its first pixel's depth
// z (depth << 14, plus half a unit) and levels c (Q16).
inline void level_span(LevelSteps* k, uint16_t* depth, const uint16_t* last, uint32_t z, uint32_t c0, uint32_t c1,
                       uint32_t c2) {
    register uint16_t* r0 __asm("r0") = depth;
    register uint32_t r1 __asm("r1") = z;
    register uint32_t r2 __asm("r2") = c0;
    register uint32_t r3 __asm("r3") = c1;
    register uint32_t r4 __asm("r4") = c2;
    register const uint8_t* r5 __asm("r5") = kRgb565Tables.to5;
    register LevelSteps* r6 __asm("r6") = k;
    register const uint16_t* r12 __asm("r12") = last;
    __asm volatile(
        ".syntax unified\n\t"
        // lr is not a register GCC lets an asm name: saved here, with r7 (the
        // frame pointer of an unoptimised build); then [sp] = k and
        // [sp + 4] = the colour offset.
        "push {r7, lr}\n\t"
        "ldr r7, [r6, #16]\n\t"
        "push {r6, r7}\n\t"
        "ldr r7, [r6, #0]\n\t"
        "mov r8, r7\n\t"
        "ldr r7, [r6, #4]\n\t"
        "mov r9, r7\n\t"
        "ldr r7, [r6, #8]\n\t"
        "mov r10, r7\n\t"
        "ldr r7, [r6, #12]\n\t"
        "mov r11, r7\n\t"
        "ldr r7, [r6, #24]\n\t"
        "mov lr, r7\n\t"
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
        "b 10f\n\t"
        "5:\n\t"  // hidden
        "ldr r6, [sp]\n\t"
        "ldr r7, [r6, #20]\n\t"
        "adds r7, #1\n\t"
        "str r7, [r6, #20]\n\t"
        "b 9b\n\t"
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
        "10:\n\t"
        "add sp, #8\n\t"
        "pop {r6, r7}\n\t"  // the saved r7 and lr
        "mov lr, r7\n\t"
        "mov r7, r6\n\t"
        ".syntax divided\n\t"  // GCC's mode for inline asm
        : "+l"(r0), "+l"(r1), "+l"(r2), "+l"(r3), "+l"(r4), "+l"(r6), "+r"(r12)
        : "l"(r5)
        : "r8", "r9", "r10", "r11", "cc", "memory");
}

}  // namespace raster
}  // namespace qr
#endif
