// The RP2040 registers the Pico board uses (RP2040 datasheet, chapter 2 and
// 4), as addresses. Each APB/AHB register has atomic aliases: +0x1000 XOR,
// +0x2000 set bits, +0x3000 clear bits.
#pragma once
#include <stdint.h>

namespace rp2040 {

inline volatile uint32_t& reg(uint32_t addr) { return *reinterpret_cast<volatile uint32_t*>(addr); }
constexpr uint32_t kSet = 0x2000, kClr = 0x3000;

// RESETS: a block leaves reset when its bit is cleared; RESET_DONE says it has.
constexpr uint32_t kResets = 0x4000C000, kResetReset = 0x0, kResetDone = 0x8;
constexpr uint32_t kResetDma = 1u << 2, kResetIoBank0 = 1u << 5, kResetPadsBank0 = 1u << 8, kResetPllSys = 1u << 12,
                   kResetSpi1 = 1u << 17, kResetTimer = 1u << 21, kResetUart0 = 1u << 22;

// XOSC: the 12 MHz crystal.
constexpr uint32_t kXosc = 0x40024000, kXoscCtrl = 0x0, kXoscStatus = 0x4, kXoscStartup = 0xC;
constexpr uint32_t kXoscRange1To15MHz = 0xAA0, kXoscEnable = 0xFABu << 12, kXoscStable = 1u << 31;

// PLL_SYS: f_out = f_ref / REFDIV * FBDIV / (POSTDIV1 * POSTDIV2).
constexpr uint32_t kPllSys = 0x40028000, kPllCs = 0x0, kPllPwr = 0x4, kPllFbdiv = 0x8, kPllPrim = 0xC;
constexpr uint32_t kPllLock = 1u << 31, kPllPwrPd = 1u << 0, kPllPwrPostdivPd = 1u << 3, kPllPwrVcoPd = 1u << 5;

// CLOCKS.
constexpr uint32_t kClocks = 0x40008000;
constexpr uint32_t kClkRefCtrl = 0x30, kClkRefDiv = 0x34, kClkRefSelected = 0x38;
constexpr uint32_t kClkSysCtrl = 0x3C, kClkSysDiv = 0x40, kClkSysSelected = 0x44;
constexpr uint32_t kClkPeriCtrl = 0x48;
constexpr uint32_t kClkRefSrcXosc = 2, kClkSysSrcAux = 1, kClkSysAuxPllSys = 0u << 5;
constexpr uint32_t kClkPeriEnable = 1u << 11, kClkPeriAuxClkSys = 0u << 5;

// WATCHDOG: its tick generator drives the 1 us TIMER (cycles of clk_ref per tick).
constexpr uint32_t kWatchdog = 0x40058000, kWatchdogTick = 0x2C, kWatchdogTickEnable = 1u << 9;
constexpr uint32_t kTimer = 0x40054000, kTimerRawL = 0x28;

// IO_BANK0 / PADS_BANK0 / SIO (single-cycle GPIO).
constexpr uint32_t kIoBank0 = 0x40014000;
inline constexpr uint32_t gpio_ctrl(int pin) { return kIoBank0 + 0x04 + 8u * static_cast<uint32_t>(pin); }
constexpr uint32_t kFuncSpi = 1, kFuncUart = 2, kFuncSio = 5;
constexpr uint32_t kSio = 0xD0000000, kSioOutSet = 0x14, kSioOutClr = 0x18, kSioOutXor = 0x1C, kSioOeSet = 0x24;
// SIO, per core (datasheet 2.3.1): CPUID reads 0 on core 0, 1 on core 1; the
// inter-core FIFOs (2.3.1.3), 8 x 32 bits each way: FIFO_WR pushes to the
// other core, FIFO_RD pops what it sent; FIFO_ST: VLD (RX has data), RDY (TX
// has room), WOF (TX written while full), ROE (RX read while empty); a write
// to FIFO_ST clears WOF and ROE.
constexpr uint32_t kSioCpuid = 0x000, kSioFifoSt = 0x050, kSioFifoWr = 0x054, kSioFifoRd = 0x058;
constexpr uint32_t kSioFifoVld = 1u << 0, kSioFifoRdy = 1u << 1, kSioFifoWof = 1u << 2, kSioFifoRoe = 1u << 3;

// SPI1 (an ARM PL022).
constexpr uint32_t kSpi1 = 0x40040000, kSspCr0 = 0x0, kSspCr1 = 0x4, kSspDr = 0x8, kSspSr = 0xC, kSspCpsr = 0x10,
                   kSspIcr = 0x20, kSspDmaCr = 0x24;
constexpr uint32_t kSspCr0Spo = 1u << 6, kSspCr0Sph = 1u << 7, kSspCr1Sse = 1u << 1;
constexpr uint32_t kSspSrTnf = 1u << 1, kSspSrRne = 1u << 2, kSspSrBsy = 1u << 4, kSspIcrRor = 1u << 0,
                   kSspDmaTx = 1u << 1;

// DMA, channel 0.
constexpr uint32_t kDma = 0x50000000, kDmaRead = 0x0, kDmaWrite = 0x4, kDmaCount = 0x8, kDmaCtrlTrig = 0xC;
constexpr uint32_t kDmaEn = 1u << 0, kDmaSize16 = 1u << 2, kDmaIncrRead = 1u << 4, kDmaBusy = 1u << 24;
constexpr uint32_t kDmaChainShift = 11, kDmaTreqShift = 15, kDreqSpi1Tx = 18;
// Channel 0's completion raises DMA_IRQ_0 (IRQ 11) when INTE0 bit 0 is set; writing 1 to INTS0 bit 0 clears it.
constexpr uint32_t kDmaInte0 = 0x404, kDmaInts0 = 0x40C, kIrqDma0 = 11;

// UART0 (an ARM PL011).
constexpr uint32_t kUart0 = 0x40034000, kUartDr = 0x0, kUartFr = 0x18, kUartIbrd = 0x24, kUartFbrd = 0x28,
                   kUartLcrH = 0x2C, kUartCr = 0x30;
constexpr uint32_t kUartFrTxff = 1u << 5, kUartFrBusy = 1u << 3;

// Cortex-M0+ system control block and SysTick (each core has its own).
constexpr uint32_t kScbVtor = 0xE000ED08;
constexpr uint32_t kSystCsr = 0xE000E010, kSystRvr = 0xE000E014, kSystCvr = 0xE000E018;
constexpr uint32_t kSystEnable = 1u << 0, kSystClkCpu = 1u << 2;  // CSR: count, from the processor clock
constexpr uint32_t kNvicIser = 0xE000E100;  // a 1 enables the IRQ of its bit

}  // namespace rp2040
