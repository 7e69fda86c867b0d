// Core 1 goes wrong right after its launch; the harness (tools/pico/run.mjs)
// must stop with one line naming the ELF, the PC and the cycle count, and
// exit 1. QR_CORE1_FAULT: 0 an undefined instruction on core 1
// (firmware.pico.core1_fault_named), 1 a read of SysTick, which the harness
// gives core 1 none of (firmware.pico.core1_ppb_named), 2 core 1's entry
// returns (it sleeps in the boot ROM for good) while core 0 waits in WFE for
// a value from it: a lockup (firmware.pico.core1_lockup_named).
#include "board.h"
#include "core1.h"
#include "rp2040.h"

#ifndef QR_CORE1_FAULT
#define QR_CORE1_FAULT 0
#endif

namespace {

alignas(8) uint32_t g_core1_stack[64];
volatile uint32_t g_sink;

void core1_main() {
    if (QR_CORE1_FAULT == 1) g_sink = rp2040::reg(rp2040::kSystCvr);
    if (QR_CORE1_FAULT == 2) return;
    __builtin_trap();  // UDF on ARMv6-M
}

}  // namespace

int main() {
    pico::launch_core1(core1_main, g_core1_stack + sizeof g_core1_stack / sizeof g_core1_stack[0]);
    for (;;) g_sink = pico::fifo_pop_blocking();
}
