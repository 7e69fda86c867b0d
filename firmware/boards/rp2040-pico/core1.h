// The RP2040's second core: its id, the inter-core FIFOs and the launch of
// code on it (datasheet 2.3.1.3 and 2.8.2; the pico-sdk's multicore_* calls
// do the same). Blocking FIFO calls sleep in WFE; a push is followed by SEV,
// so the other core's blocking pop wakes. No heap, integer only.
#pragma once
#include <stdint.h>

namespace pico {

// 0 on core 0, 1 on core 1 (SIO CPUID).
uint32_t cpu_id();

bool fifo_rvalid();  // this core's RX FIFO has a value
bool fifo_wready();  // this core's TX FIFO has room
void fifo_push_blocking(uint32_t value);  // waits for room, pushes, SEV
uint32_t fifo_pop_blocking();             // WFE until a value is there, pops it
void fifo_drain();                        // empties this core's RX FIFO
// WOF | ROE of this core's FIFO_ST (rp2040.h: kSioFifoWof, kSioFifoRoe), then clears them.
uint32_t fifo_take_errors();

// From core 0, with core 1 in its boot ROM (after reset): starts core 1 at
// entry with SP = stack_top (8-byte aligned, the top of a stack core 1 owns)
// and VTOR = core 0's vector table. The datasheet's sequence 0, 0, 1, VTOR,
// SP, entry, each echoed by core 1's ROM, restarting on a wrong echo; the RX
// FIFO is drained and SEV sent before each 0. entry must not return (if it
// does, core 1 sleeps in the ROM for good). Returns once core 1 echoed the entry.
void launch_core1(void (*entry)(), uint32_t* stack_top);

}  // namespace pico
