// Stage 4's span walker in Thumb assembly (ARMv6-M's instructions, which
// ARMv7-M runs too: the Cortex-M0 and M3 builds): a small triangle whose box holds it,
// ordered by y and its two halves walked as traverse.h's walk does
// (walk_triangle), and the rows between two vertex rows for walk itself
// (walk_rows: Walker::half_monotone, all four of its forms), each row's span
// found by stepping the two bounding edges' functions.
//
// The same steps as walk and half_monotone, so the same spans: both
// boundaries walked in from the box's ends on the first row (the left one
// while E_l < 0, the right one while E_r < 0), then on every later row each
// edge's function moved down by its ey and its boundary stepped in its one
// direction (the left one leftwards while E_l - ex_l >= 0 when ey_l > 0,
// else rightwards while E_l < 0; the right one likewise), a span stored where
// xl <= xr. The tests are the signs of the stepped values, as GCC compiles
// the C++ (which relies on them fitting int32, setup.h's small-triangle
// bound). For the outward forms the register holds E_l - ex_l (E_r + ex_r),
// the value tested, so a step is two instructions and a branch either way.
//
// What differs from the C++ is where the values live. The bunny's halves
// are short (2.5 rows on average, about 4.5 steps to walk in on the first),
// so the cost is in the setup of each half and of the triangle, and GCC's
// code for the Cortex-M0 saved and restored all four high registers in both
// walk and half_inside, kept the order, the steps and the row count on the
// stack and moved them through the high registers in the row loop: 163
// instructions a half and 112 a triangle besides (mcu-profile, mps2-m0
// build, the gouraud frame of pose 0: 3114 halves, 1557 triangles, 509 k +
// 174 k instructions; the M3's C++ takes 91 and 88). Here the span's row, its
// ends, the two edge functions and their x steps stay in r0-r7, the two y
// steps in r8, r9, the last row in r12, a span is stored by one STM, and the
// order is six fixed cases of three comparisons: 221 instructions a
// triangle, 344 k for the frame (4.715 M to 4.407 M instructions; the M3's
// walker takes 400 k). walk_triangle is a function of its own, not inlined
// into each fragment program's traverse: inlined it took 30 k instructions
// off that frame at one step of this work, for 15 KB more code.
// On the Cortex-M3 the same code takes the gouraud frame of pose 0 from
// 2.990 M to 2.942 M instructions and phong's from 4.804 M to 4.754 M
// (mcu-profile, against GCC's Thumb-2 code of the C++ walker).
// firmware.mps2.m0.walk and firmware.mps2.m3.walk check both on the device
// against the C++.
#pragma once
#include <stdint.h>

#if defined(__ARM_ARCH_6M__) || defined(__ARM_ARCH_7M__)
#define QR_WALK_THUMB 1

namespace qr {
namespace raster {

// One half: with r0 the Setup, r1 its first row y0, r12 its last (y0 <=
// y1), r2 and r3 the left and right edges' e[k] in the Setup (ex[k] 12 bytes
// on, ey[k] 24) and the next span at [sp + O], its spans stored and that
// advanced (r0-r9 clobbered). The first row: both boundaries walked in from
// the box's ends; then the form by the signs of the y steps, and its rows
// (label 49 the end).
#define QR_WALK_HALF(O) \
        "ldr r4, [r0, #8]\n\t"  /* y0 - py0 */ \
        "subs r4, r1, r4\n\t" \
        "ldr r5, [r3, #24]\n\t"  /* r5 E_r at (px0, y0), r9 ey_r, r7 ex_r */ \
        "mov r9, r5\n\t" \
        "muls r5, r4\n\t" \
        "ldr r6, [r3, #0]\n\t" \
        "adds r5, r5, r6\n\t" \
        "ldr r7, [r3, #12]\n\t" \
        "ldr r6, [r2, #24]\n\t"  /* r4 E_l at (px0, y0), r8 ey_l, r6 ex_l */ \
        "mov r8, r6\n\t" \
        "muls r4, r6\n\t" \
        "ldr r6, [r2, #0]\n\t" \
        "adds r4, r4, r6\n\t" \
        "ldr r6, [r2, #12]\n\t" \
        "ldr r2, [r0, #0]\n\t"  /* r2 xl = px0, r3 xr = px1, r5 E_r there */ \
        "ldr r3, [r0, #4]\n\t" \
        "subs r0, r3, r2\n\t" \
        "muls r0, r7\n\t" \
        "adds r5, r5, r0\n\t" \
        "cmp r4, #0\n\t"  /* the first row's ends */ \
        "bge 2f\n\t" \
        "1:\n\t" \
        "adds r2, #1\n\t" \
        "adds r4, r4, r6\n\t" \
        "bmi 1b\n\t" \
        "2:\n\t" \
        "cmp r5, #0\n\t" \
        "bge 2f\n\t" \
        "1:\n\t" \
        "subs r3, #1\n\t" \
        "subs r5, r5, r7\n\t" \
        "bmi 1b\n\t" \
        "2:\n\t" \
        "mov r0, r8\n\t"  /* the form: each boundary outward where its ey > 0 */ \
        "cmp r0, #0\n\t" \
        "bgt 30f\n\t" \
        "mov r0, r9\n\t" \
        "cmp r0, #0\n\t" \
        "bgt 20f\n\t" \
        QR_WALK_ROWS(O, QR_WALK_LEFT_IN, QR_WALK_RIGHT_IN) \
        "20:\n\t" \
        "adds r5, r5, r7\n\t" \
        QR_WALK_ROWS(O, QR_WALK_LEFT_IN, QR_WALK_RIGHT_OUT) \
        "30:\n\t" \
        "subs r4, r4, r6\n\t" \
        "mov r0, r9\n\t" \
        "cmp r0, #0\n\t" \
        "bgt 40f\n\t" \
        QR_WALK_ROWS(O, QR_WALK_LEFT_OUT, QR_WALK_RIGHT_IN) \
        "40:\n\t" \
        "adds r5, r5, r7\n\t" \
        QR_WALK_ROWS(O, QR_WALK_LEFT_OUT, QR_WALK_RIGHT_OUT) \
        "49:\n\t" \
        "str r0, [sp, #" O "]\n\t"

// One form's rows after the first row's walk-in: LEFT and RIGHT step the
// boundaries of the next row (r1 its y); a span {y, xl, xr} from r1-r3 by one
// STM at r0 (from [sp + O]); label 49 the end.
#define QR_WALK_ROWS(O, LEFT, RIGHT) \
        "ldr r0, [sp, #" O "]\n\t" \
        "1:\n\t" \
        "cmp r2, r3\n\t" \
        "bgt 2f\n\t" \
        "stmia r0!, {r1, r2, r3}\n\t" \
        "2:\n\t" \
        "cmp r1, r12\n\t" \
        "beq 49f\n\t" \
        "adds r1, #1\n\t" \
        "add r4, r8\n\t" \
        "cmp r4, #0\n\t" \
        LEFT \
        "add r5, r9\n\t" \
        "cmp r5, #0\n\t" \
        RIGHT
// The left boundary: inward (rightwards while E_l < 0), or outward with r4 =
// E_l - ex_l (leftwards while that is >= 0).
#define QR_WALK_LEFT_IN \
        "bge 3f\n\t" \
        "0:\n\t" \
        "adds r2, #1\n\t" \
        "adds r4, r4, r6\n\t" \
        "bmi 0b\n\t" \
        "3:\n\t"
#define QR_WALK_LEFT_OUT \
        "blt 3f\n\t" \
        "0:\n\t" \
        "subs r2, #1\n\t" \
        "subs r4, r4, r6\n\t" \
        "bpl 0b\n\t" \
        "3:\n\t"
// The right boundary, then the next row (label 1): inward (leftwards while
// E_r < 0), or outward with r5 = E_r + ex_r (rightwards while that is >= 0).
#define QR_WALK_RIGHT_IN \
        "bge 1b\n\t" \
        "0:\n\t" \
        "subs r3, #1\n\t" \
        "subs r5, r5, r7\n\t" \
        "bmi 0b\n\t" \
        "b 1b\n\t"
#define QR_WALK_RIGHT_OUT \
        "blt 1b\n\t" \
        "0:\n\t" \
        "adds r3, #1\n\t" \
        "adds r5, r5, r7\n\t" \
        "bpl 0b\n\t" \
        "b 1b\n\t"

// With r1 the top of a half and r2 its bottom (sub-pixels), r4 and r5 its
// left and right edges' e[k] as offsets in the Setup (at [sp + S]): its rows, those
// of pixel centres strictly between (traverse.h's rows_between: the first
// ((a - 128) >> 8) + 1 = (a + 128) >> 8, the last (b - 129) >> 8) within the
// box's, then QR_WALK_HALF (label 48 the end).
#define QR_WALK_BETWEEN(O, S) \
        "ldr r0, [sp, #" S "]\n\t" \
        "adds r1, #128\n\t" \
        "asrs r1, r1, #8\n\t" \
        "ldr r3, [r0, #8]\n\t"  /* py0 */ \
        "cmp r1, r3\n\t" \
        "bge 1f\n\t" \
        "movs r1, r3\n\t" \
        "1:\n\t" \
        "subs r2, #129\n\t" \
        "asrs r2, r2, #8\n\t" \
        "ldr r3, [r0, #12]\n\t"  /* py1 */ \
        "cmp r2, r3\n\t" \
        "ble 1f\n\t" \
        "movs r2, r3\n\t" \
        "1:\n\t" \
        "cmp r1, r2\n\t" \
        "ble 1f\n\t" \
        "b 48f\n\t" \
        "1:\n\t" \
        "mov r12, r2\n\t" \
        "adds r2, r0, r4\n\t" \
        "adds r3, r0, r5\n\t" \
        QR_WALK_HALF(O) \
        "48:\n\t"

// Rows y0 <= y1 of a half (traverse.h's Walker::half_inside): `walker` the
// Walker (its Setup* at 0, its next span at 4, which this advances), `el`
// and `er` the left and right edges' e[k] in the Setup, the Setup's px0,
// px1, py0, py1 at 0, 4, 8, 12: offsets checked in traverse.h.
inline void walk_rows(void* walker, int32_t y0, int32_t y1, const int32_t* el, const int32_t* er) {
    register void* r0 __asm("r0") = walker;
    register int32_t r1 __asm("r1") = y0;
    register const int32_t* r2 __asm("r2") = el;
    register const int32_t* r3 __asm("r3") = er;
    register int32_t r12 __asm("r12") = y1;
    __asm volatile(
        ".syntax unified\n\t"
        // r7 (the frame pointer of an unoptimised build) saved, the walker,
        // and [sp] its next span.
        "ldr r4, [r0, #4]\n\t"
        "push {r0, r7}\n\t"
        "push {r4}\n\t"
        "ldr r0, [r0, #0]\n\t"
        QR_WALK_HALF("0")
        "pop {r0, r1, r7}\n\t"  // the walker's next span, r7 restored
        "str r0, [r1, #4]\n\t"
        ".syntax divided\n\t"  // GCC's mode for inline asm
        : "+l"(r0), "+l"(r1), "+l"(r2), "+l"(r3)
        : "r"(r12)
        : "r4", "r5", "r6", "r8", "r9", "cc", "memory");
}

// A whole small triangle inside its box (traverse.h's walk with bounded
// false): false, with nothing stored, if a corner lies on a row of pixel
// centres (its rows need the full test: walk does them). Else its corners
// ordered by y as walk orders them (the top t the first of the lowest y,
// the bottom b the last of the highest), and its two halves: between t and
// the middle one bounded by the edges t - 1 (left) and t (right), between the
// middle one and b by b (left) and b - 1 (right). `corners` traverse.h's
// Corner[3] (y at 4, 12 bytes each), kSubpixelBits 8 (checked there).
// A function of its own (one copy, shared by every fragment program's
// traverse), called as AAPCS has it: r4-r7 and the two high registers saved
// here; 1 in r0 when the spans are stored, 0 when not.
__attribute__((naked, noinline)) inline uint32_t walk_triangle([[maybe_unused]] void* walker,
                                                               [[maybe_unused]] const void* corners) {
    __asm volatile(
        ".syntax unified\n\t"
        "push {r4, r5, r6, r7, lr}\n\t"
        "mov r4, r8\n\t"
        "mov r5, r9\n\t"
        "push {r4, r5}\n\t"
        "ldr r2, [r0, #4]\n\t"  // [sp] the walker, [sp + 4] its next span, [sp + 8] the Setup
        "ldr r3, [r0, #0]\n\t"
        "push {r0, r2, r3}\n\t"
        "ldr r4, [r1, #4]\n\t"  // y0, y1, y2 in r4, r5, r6
        "ldr r5, [r1, #16]\n\t"
        "ldr r6, [r1, #28]\n\t"
        "movs r3, #128\n\t"  // a corner on a row of centres: y = 128 modulo 256
        "adds r0, r4, r3\n\t"
        "lsls r0, r0, #24\n\t"
        "beq 89f\n\t"
        "adds r0, r5, r3\n\t"
        "lsls r0, r0, #24\n\t"
        "beq 89f\n\t"
        "adds r0, r6, r3\n\t"
        "lsls r0, r0, #24\n\t"
        "beq 89f\n\t"
        // The order (t, m, b): r1-r3 their y, r4, r5 the top half's left and
        // right edges (e[k] at 20 + 4k), r6, r7 the bottom half's.
        "cmp r5, r4\n\t"
        "bge 60f\n\t"
        "cmp r6, r5\n\t"  // y1 < y0
        "blt 51f\n\t"
        "cmp r6, r4\n\t"
        "blt 52f\n\t"
        "movs r1, r5\n\t"  // (1, 0, 2)
        "movs r2, r4\n\t"
        "movs r3, r6\n\t"
        "movs r4, #20\n\t"
        "movs r5, #24\n\t"
        "movs r6, #28\n\t"
        "movs r7, #24\n\t"
        "b 70f\n\t"
        "51:\n\t"  // (2, 1, 0)
        "movs r1, r6\n\t"
        "movs r2, r5\n\t"
        "movs r3, r4\n\t"
        "movs r4, #24\n\t"
        "movs r5, #28\n\t"
        "movs r6, #20\n\t"
        "movs r7, #28\n\t"
        "b 70f\n\t"
        "52:\n\t"  // (1, 2, 0)
        "movs r1, r5\n\t"
        "movs r2, r6\n\t"
        "movs r3, r4\n\t"
        "movs r4, #20\n\t"
        "movs r5, #24\n\t"
        "movs r6, #20\n\t"
        "movs r7, #28\n\t"
        "b 70f\n\t"
        "89:\n\t"  // vertex rows: false (in reach of the tests above)
        "add sp, #12\n\t"
        "movs r0, #0\n\t"
        "b 99f\n\t"
        "60:\n\t"  // y1 >= y0
        "cmp r6, r4\n\t"
        "blt 61f\n\t"
        "cmp r6, r5\n\t"
        "blt 62f\n\t"
        "movs r1, r4\n\t"  // (0, 1, 2)
        "movs r2, r5\n\t"
        "movs r3, r6\n\t"
        "movs r4, #28\n\t"
        "movs r5, #20\n\t"
        "movs r6, #28\n\t"
        "movs r7, #24\n\t"
        "b 70f\n\t"
        "61:\n\t"  // (2, 0, 1)
        "movs r1, r6\n\t"
        "movs r2, r4\n\t"
        "movs r3, r5\n\t"
        "movs r4, #24\n\t"
        "movs r5, #28\n\t"
        "movs r6, #24\n\t"
        "movs r7, #20\n\t"
        "b 70f\n\t"
        "62:\n\t"  // (0, 2, 1)
        "movs r1, r4\n\t"
        "movs r2, r6\n\t"
        "movs r3, r5\n\t"
        "movs r4, #28\n\t"
        "movs r5, #20\n\t"
        "movs r6, #24\n\t"
        "movs r7, #20\n\t"
        "70:\n\t"
        "push {r2, r3, r6, r7}\n\t"  // the bottom half's
        QR_WALK_BETWEEN("20", "24")
        "pop {r1, r2, r4, r5}\n\t"
        QR_WALK_BETWEEN("4", "8")
        "pop {r1, r2, r3}\n\t"  // the walker's next span
        "str r2, [r1, #4]\n\t"
        "movs r0, #1\n\t"
        "99:\n\t"
        "pop {r4, r5}\n\t"
        "mov r8, r4\n\t"
        "mov r9, r5\n\t"
        "pop {r4, r5, r6, r7, pc}\n\t"
        ".syntax divided\n\t");
}

#undef QR_WALK_HALF
#undef QR_WALK_BETWEEN
#undef QR_WALK_ROWS
#undef QR_WALK_LEFT_IN
#undef QR_WALK_LEFT_OUT
#undef QR_WALK_RIGHT_IN
#undef QR_WALK_RIGHT_OUT

}  // namespace raster
}  // namespace qr
#endif
