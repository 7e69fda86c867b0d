#include "pico_board.h"

#include "rp2040.h"

using namespace rp2040;

namespace pico {

// 12 MHz crystal -> clk_ref; PLL_SYS 12 MHz x 125 = 1500 MHz VCO, / 6 / 2 =
// 125 MHz -> clk_sys; clk_peri = clk_sys; the TIMER ticks every 12 clk_ref.
void clock_init() {
    reg(kXosc + kXoscCtrl) = kXoscRange1To15MHz;
    reg(kXosc + kXoscStartup) = 47;  // ~1 ms: (12 MHz / 1000 + 128) / 256
    reg(kXosc + kSet + kXoscCtrl) = kXoscEnable;
    while (!(reg(kXosc + kXoscStatus) & kXoscStable)) {
    }
    reg(kClocks + kClkRefCtrl) = kClkRefSrcXosc;
    while (!(reg(kClocks + kClkRefSelected) & (1u << kClkRefSrcXosc))) {
    }
    reg(kClocks + kClr + kClkSysCtrl) = kClkSysSrcAux;  // clk_sys from clk_ref while the PLL starts
    while (!(reg(kClocks + kClkSysSelected) & 1u)) {
    }
    reg(kResets + kSet + kResetReset) = kResetPllSys;
    reg(kResets + kClr + kResetReset) = kResetPllSys;
    while (!(reg(kResets + kResetDone) & kResetPllSys)) {
    }
    reg(kPllSys + kPllCs) = 1;  // REFDIV 1
    reg(kPllSys + kPllFbdiv) = 125;
    reg(kPllSys + kClr + kPllPwr) = kPllPwrPd | kPllPwrVcoPd;
    while (!(reg(kPllSys + kPllCs) & kPllLock)) {
    }
    reg(kPllSys + kPllPrim) = (6u << 16) | (2u << 12);
    reg(kPllSys + kClr + kPllPwr) = kPllPwrPostdivPd;
    reg(kClocks + kClkSysDiv) = 1u << 8;
    reg(kClocks + kClkSysCtrl) = kClkSysAuxPllSys;  // AUXSRC = PLL_SYS, SRC still clk_ref
    reg(kClocks + kSet + kClkSysCtrl) = kClkSysSrcAux;
    while (!(reg(kClocks + kClkSysSelected) & 2u)) {
    }
    reg(kClocks + kClkPeriCtrl) = kClkPeriEnable | kClkPeriAuxClkSys;
    reg(kWatchdog + kWatchdogTick) = kWatchdogTickEnable | 12;
}

void uart_init() {
    const uint32_t blocks = kResetUart0 | kResetIoBank0 | kResetPadsBank0 | kResetTimer;
    reg(kResets + kClr + kResetReset) = blocks;
    while ((reg(kResets + kResetDone) & blocks) != blocks) {
    }
    // 125 MHz / (16 x 115200) = 67.817: IBRD 67, FBRD round(0.817 x 64) = 52.
    reg(kUart0 + kUartIbrd) = 67;
    reg(kUart0 + kUartFbrd) = 52;
    reg(kUart0 + kUartLcrH) = (3u << 5) | (1u << 4);  // 8 bits, FIFOs on
    reg(kUart0 + kUartCr) = (1u << 0) | (1u << 8);     // UARTEN, TXE
    reg(gpio_ctrl(0)) = kFuncUart;                      // GP0: UART0 TX
}

void uart_puts(const char* s) {
    for (; *s; ++s) {
        while (reg(kUart0 + kUartFr) & kUartFrTxff) {
        }
        reg(kUart0 + kUartDr) = static_cast<uint8_t>(*s);
    }
}

void uart_flush() {
    while (reg(kUart0 + kUartFr) & kUartFrBusy) {
    }
}

}  // namespace pico
