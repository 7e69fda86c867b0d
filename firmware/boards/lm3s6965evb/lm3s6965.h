// The few LM3S6965 registers the board layer uses (Stellaris LM3S6965 data
// sheet: System Control, GPIO, SSI, UART).
#pragma once
#include <stdint.h>

namespace lm3s {

inline volatile uint32_t& reg(uint32_t address) { return *reinterpret_cast<volatile uint32_t*>(address); }
inline uint32_t read(uint32_t address) { return reg(address); }

// System control.
constexpr uint32_t kSysctl = 0x400FE000;
constexpr uint32_t kRcc = kSysctl + 0x060, kRcgc1 = kSysctl + 0x104, kRcgc2 = kSysctl + 0x108;
constexpr uint32_t kRccMoscDis = 1u << 0, kRccOscSrcMask = 3u << 4, kRccXtalMask = 0xFu << 6, kRccXtal8MHz = 0xEu << 6,
                   kRccBypass = 1u << 11, kRccUseSysDiv = 1u << 22;
constexpr uint32_t kRcgc1Uart0 = 1u << 0, kRcgc1Ssi0 = 1u << 4;
constexpr uint32_t kRcgc2GpioA = 1u << 0, kRcgc2GpioC = 1u << 2, kRcgc2GpioD = 1u << 3;

// GPIO ports (APB aperture). GPIODATA is masked by address bits 9:2.
constexpr uint32_t kGpioA = 0x40004000, kGpioC = 0x40006000, kGpioD = 0x40007000;
constexpr uint32_t kGpioDir = 0x400, kGpioAfsel = 0x420, kGpioDr8r = 0x508, kGpioPur = 0x510, kGpioDen = 0x51C;
inline volatile uint32_t& gpio_data(uint32_t port, uint32_t pins) { return reg(port + (pins << 2)); }

// SSI0 (an ARM PL022).
constexpr uint32_t kSsi0 = 0x40008000;
constexpr uint32_t kSsiCr0 = 0x00, kSsiCr1 = 0x04, kSsiDr = 0x08, kSsiSr = 0x0C, kSsiCpsr = 0x10, kSsiIm = 0x14;
constexpr uint32_t kSsiSrTfe = 1u << 0, kSsiSrTnf = 1u << 1, kSsiSrRne = 1u << 2, kSsiSrBsy = 1u << 4;
constexpr uint32_t kSsiCr1Sse = 1u << 1;
constexpr uint32_t kSsiImTxim = 1u << 3;  // SSIIM.TXIM: interrupt while the TX FIFO is half empty or less
constexpr uint32_t kSsiFifoDepth = 8;

// Interrupts (data sheet, "Interrupts" table): SSI0 is IRQ 7, vector 23.
constexpr uint32_t kIrqSsi0 = 7;
constexpr uint32_t kIrqCount = 8;  // the device vectors the board provides: IRQ 0..7
constexpr uint32_t kNvicIser0 = 0xE000E100, kNvicIcer0 = 0xE000E180;

// UART0 (an ARM PL011).
constexpr uint32_t kUart0 = 0x4000C000;
constexpr uint32_t kUartDr = 0x000, kUartFr = 0x018, kUartIbrd = 0x024, kUartFbrd = 0x028, kUartLcrh = 0x02C,
                   kUartCtl = 0x030;
constexpr uint32_t kUartFrTxff = 1u << 5, kUartFrBusy = 1u << 3;

constexpr uint32_t kSysClockHz = 8000000;  // the EVB's 8 MHz crystal, PLL bypassed (clock_init)

}  // namespace lm3s
