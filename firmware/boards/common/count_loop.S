@ qr_count_loop(n): n > 0 iterations of (subs, bne), exactly 2n instructions,
@ for calibrating the instruction counter (profile.cpp). ARMv6-M and ARMv7-M.
    .syntax unified
    .thumb
    .text
    .global qr_count_loop
    .type qr_count_loop, %function
    .thumb_func
qr_count_loop:
1:  subs r0, r0, #1
    bne 1b
    bx lr
    .size qr_count_loop, . - qr_count_loop
