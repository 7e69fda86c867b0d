// The one C++ runtime hook the firmware needs, so libsupc++'s version (which
// reaches std::terminate and its verbose handler) is never linked.
#include "board.h"

extern "C" void __cxa_pure_virtual() {
    qr_board_fault();
    for (;;) __asm volatile("wfi");
}
