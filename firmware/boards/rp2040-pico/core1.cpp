#include "core1.h"

#include "rp2040.h"

using namespace rp2040;

namespace pico {

uint32_t cpu_id() { return reg(kSio + kSioCpuid); }

bool fifo_rvalid() { return (reg(kSio + kSioFifoSt) & kSioFifoVld) != 0; }
bool fifo_wready() { return (reg(kSio + kSioFifoSt) & kSioFifoRdy) != 0; }

void fifo_push_blocking(uint32_t value) {
    while (!fifo_wready()) {
    }
    reg(kSio + kSioFifoWr) = value;
    __asm volatile("sev" ::: "memory");
}

uint32_t fifo_pop_blocking() {
    while (!fifo_rvalid()) __asm volatile("wfe" ::: "memory");
    return reg(kSio + kSioFifoRd);
}

void fifo_drain() {
    while (fifo_rvalid()) {
        const uint32_t discarded = reg(kSio + kSioFifoRd);  // (a named read: a (void) cast of the reference reads nothing)
        (void)discarded;
    }
}

uint32_t fifo_take_errors() {
    const uint32_t e = reg(kSio + kSioFifoSt) & (kSioFifoWof | kSioFifoRoe);
    reg(kSio + kSioFifoSt) = kSioFifoWof | kSioFifoRoe;
    return e;
}

void launch_core1(void (*entry)(), uint32_t* stack_top) {
    const uint32_t seq[6] = {0, 0, 1, reg(kScbVtor), reinterpret_cast<uint32_t>(stack_top),
                             reinterpret_cast<uint32_t>(entry) | 1u};  // (the Thumb bit)
    for (uint32_t i = 0; i < 6;) {
        const uint32_t cmd = seq[i];
        if (cmd == 0) {
            fifo_drain();  // core 1's ROM may have sent 0s since reset
            __asm volatile("sev" ::: "memory");  // it may wait in WFE for room
        }
        fifo_push_blocking(cmd);
        i = fifo_pop_blocking() == cmd ? i + 1 : 0;
    }
}

}  // namespace pico
