// Startup shared by the boards: the vector table and the reset handler.
// Reset copies .data from flash, zeroes .bss, paints the stack (for the
// high-water mark), runs the C++ static constructors and calls main. No heap:
// there is no _sbrk, so anything that pulls in malloc fails to link (and the
// linker script and the symbol check refuse it by name as well).
#include <stdint.h>

#include "board.h"

extern uint32_t __data_load[], __data_start[], __data_end[], __bss_start[], __bss_end[];
extern uint32_t __stack_bottom[], __stack_top[];
extern void (*__init_array_start[])(void);
extern void (*__init_array_end[])(void);
int main(void);

#define STACK_PAINT 0xA5A5A5A5u

__attribute__((weak)) void qr_board_fault(void) {}
__attribute__((weak)) void qr_board_exit(int status) { (void)status; }

void Reset_Handler(void) {
    for (uint32_t *src = __data_load, *dst = __data_start; dst < __data_end;) *dst++ = *src++;
    for (uint32_t* dst = __bss_start; dst < __bss_end;) *dst++ = 0;
    // Paint the stack below the current frame (the reset handler's own use is tiny).
    const uintptr_t paint_end = (uintptr_t)__stack_top - 256;
    for (volatile uint32_t* p = __stack_bottom; (uintptr_t)p < paint_end;) *p++ = STACK_PAINT;
    for (void (**f)(void) = __init_array_start; f < __init_array_end; ++f) (*f)();
    qr_board_exit(main());
    for (;;) __asm volatile("wfi");
}

uint32_t qr_stack_size(void) { return (uint32_t)((__stack_top - __stack_bottom) * 4); }

uint32_t qr_stack_used(void) {
    const uint32_t* p = __stack_bottom;
    while (p < __stack_top && *p == STACK_PAINT) ++p;
    return (uint32_t)((__stack_top - p) * 4);
}

// Faults (and any unexpected exception) end in the board's fault hook.
void qr_default_handler(void) {
    qr_board_fault();
    for (;;) __asm volatile("wfi");
}

// The 16 system vectors. A board that enables device interrupts puts their
// vectors in section .vectors.device as qr_device_vectors (sections.ld places
// them right after these; lm3s6965evb: SSI0); the others stop here.
__attribute__((section(".vectors"), used)) void (*const qr_vectors[16])(void) = {
    (void (*)(void))__stack_top,                   // initial SP
    Reset_Handler,      qr_default_handler,        // reset, NMI
    qr_default_handler, qr_default_handler,        // HardFault, MemManage
    qr_default_handler, qr_default_handler,        // BusFault, UsageFault
    0, 0, 0, 0,                                    // reserved
    qr_default_handler, qr_default_handler, 0,     // SVCall, DebugMonitor, reserved
    qr_default_handler, qr_default_handler,        // PendSV, SysTick
};
