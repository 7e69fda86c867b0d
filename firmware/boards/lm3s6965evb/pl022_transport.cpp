#include "pl022_transport.h"

#include "lm3s6965.h"
#include "profile.h"

using namespace lm3s;

namespace {
constexpr uint32_t kPinClk = 1u << 2, kPinFss = 1u << 3, kPinTx = 1u << 5;  // port A
constexpr uint32_t kPinDc = 1u << 7;                                      // port C
constexpr uint32_t kPinSdCs = 1u << 0;                                    // port D

void drain_rx() {
    while (reg(kSsi0 + kSsiSr) & kSsiSrRne) (void)read(kSsi0 + kSsiDr);
}
void wait_idle() {
    while (reg(kSsi0 + kSsiSr) & kSsiSrBsy) drain_rx();
    drain_rx();
}
}  // namespace

void Pl022Transport::init() {
    reg(kRcgc1) |= kRcgc1Ssi0;
    reg(kRcgc2) |= kRcgc2GpioA | kRcgc2GpioC | kRcgc2GpioD;
    (void)read(kRcgc2);  // a few cycles before the peripherals may be touched

    // SSI pins to the SSI (alternate function), 8 mA, pull-up as the vendor driver does.
    const uint32_t ssi = kPinClk | kPinFss | kPinTx;
    reg(kGpioA + kGpioAfsel) |= ssi;
    reg(kGpioA + kGpioDr8r) |= ssi;
    reg(kGpioA + kGpioPur) |= ssi;
    reg(kGpioA + kGpioDen) |= ssi;
    // D/C: output, data level to start with.
    reg(kGpioC + kGpioDir) |= kPinDc;
    reg(kGpioC + kGpioDr8r) |= kPinDc;
    reg(kGpioC + kGpioDen) |= kPinDc;
    gpio_data(kGpioC, kPinDc) = kPinDc;
    // The SD card's chip select: output, high (deselected).
    reg(kGpioD + kGpioDir) |= kPinSdCs;
    reg(kGpioD + kGpioDen) |= kPinSdCs;
    gpio_data(kGpioD, kPinSdCs) = kPinSdCs;

    reg(kSsi0 + kSsiCr1) = 0;                     // disabled, master
    reg(kSsi0 + kSsiCpsr) = 2;                    // 8 MHz / 2 / (1 + SCR 0) = 4 MHz
    reg(kSsi0 + kSsiCr0) = (1u << 6) | (8u - 1);  // SPO = 1, SPH = 0, Motorola SPI, 8-bit frames
    reg(kSsi0 + kSsiCr1) = kSsiCr1Sse;
    drain_rx();
}

bool Pl022Transport::write(bool data, const uint8_t* bytes, uint32_t count) {
    wait_idle();  // D/C may change only once the previous bytes are out
    gpio_data(kGpioC, kPinDc) = data ? kPinDc : 0;
    for (uint32_t i = 0; i < count; ++i) {
        while (!(reg(kSsi0 + kSsiSr) & kSsiSrTnf)) drain_rx();
        reg(kSsi0 + kSsiDr) = bytes[i];
        drain_rx();  // the OLED sends nothing back; keep the receive FIFO from filling
    }
    wait_idle();
    return true;
}

bool Pl022Transport::reset(bool) { return true; }      // no reset line on this board
bool Pl022Transport::backlight(bool) { return true; }  // an OLED: no backlight

void Pl022Transport::delay_ms(uint32_t ms) {
    // A loop of (subs, bne): 3 cycles per iteration on the Cortex-M3 (as the
    // vendor library's SysCtlDelay). No device register is polled, which
    // under QEMU's -icount would be slow in real time.
    for (; ms; --ms) qr_count_loop(kSysClockHz / 1000 / 3);
}
