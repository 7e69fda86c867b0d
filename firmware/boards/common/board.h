// What the shared startup code and the boards' main programs share.
#pragma once
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

// Board hooks (weak defaults in startup.c do nothing, then the CPU idles).
void qr_board_fault(void);        // a fault or an unexpected exception
void qr_board_exit(int status);   // main returned
// The handler of every vector the board does not handle: calls qr_board_fault, then idles.
void qr_default_handler(void);

// Bytes of stack used so far (the painted stack's high-water mark; equal to
// qr_stack_size() when the stack overflowed into .bss).
uint32_t qr_stack_used(void);
uint32_t qr_stack_size(void);

#ifdef __cplusplus
}
#endif
