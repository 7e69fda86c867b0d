#include "pico_spi.h"

#include "rp2040.h"

using namespace rp2040;

namespace pico {
namespace {
void pin_out(int pin, bool level) {
    reg(kSio + (level ? kSioOutSet : kSioOutClr)) = 1u << pin;
    reg(kSio + kSioOeSet) = 1u << pin;
    reg(gpio_ctrl(pin)) = kFuncSio;
}
void pin_level(int pin, bool level) { reg(kSio + (level ? kSioOutSet : kSioOutClr)) = 1u << pin; }

void drain_rx() {
    while (reg(kSpi1 + kSspSr) & kSspSrRne) {
        const uint32_t discard = reg(kSpi1 + kSspDr);
        (void)discard;
    }
}
}  // namespace

void Spi1Transport::init() {
    reg(kResets + kClr + kResetReset) = kResetSpi1 | kResetDma;
    while ((reg(kResets + kResetDone) & (kResetSpi1 | kResetDma)) != (kResetSpi1 | kResetDma)) {
    }
    pin_out(kPinCs, true);   // deselected until init() is done
    pin_out(kPinDc, true);
    pin_out(kPinRst, false);  // reset not asserted
    pin_out(kPinBl, false);   // backlight off
    reg(gpio_ctrl(kPinSck)) = kFuncSpi;
    reg(gpio_ctrl(kPinMosi)) = kFuncSpi;

    // clk_peri = clk_sys = 125 MHz; SCK = clk_peri / (CPSDVSR 2 * (1 + SCR 0)) = 62.5 MHz.
    reg(kSpi1 + kSspCr1) = 0;  // disabled, master
    reg(kSpi1 + kSspCpsr) = 2;
    frame_bits_ = 8;
    reg(kSpi1 + kSspCr0) = kSspCr0Spo | kSspCr0Sph | (frame_bits_ - 1);
    reg(kSpi1 + kSspDmaCr) = kSspDmaTx;
    reg(kSpi1 + kSspCr1) = kSspCr1Sse;
    drain_rx();
    pin_level(kPinCs, false);  // the panel is the only device on SPI1: selected from here on
}

void Spi1Transport::wait_idle() {
    while (reg(kDma + kDmaCtrlTrig) & kDmaBusy) {
    }
    while (reg(kSpi1 + kSspSr) & kSspSrBsy) drain_rx();
    drain_rx();
    reg(kSpi1 + kSspIcr) = kSspIcrRor;  // DMA sends without reading: the receive FIFO overran
}

void Spi1Transport::set_frame_bits(uint32_t bits) {
    if (bits == frame_bits_) return;
    reg(kSpi1 + kSspCr1) = 0;
    reg(kSpi1 + kSspCr0) = kSspCr0Spo | kSspCr0Sph | (bits - 1);
    reg(kSpi1 + kSspCr1) = kSspCr1Sse;
    frame_bits_ = bits;
}

bool Spi1Transport::write(bool data, const uint8_t* bytes, uint32_t count) {
    wait_idle();  // D/C and the frame size change only with nothing on the wire
    set_frame_bits(8);
    pin_level(kPinDc, data);
    dc_data_ = data;
    for (uint32_t i = 0; i < count; ++i) {
        while (!(reg(kSpi1 + kSspSr) & kSspSrTnf)) drain_rx();
        reg(kSpi1 + kSspDr) = bytes[i];
    }
    return true;  // the last bytes may still be in the FIFO: the next call waits for them
}

void Spi1Transport::start_pixels(const uint16_t* px, uint32_t count) {
    if (frame_bits_ == 16 && dc_data_) {
        while (reg(kDma + kDmaCtrlTrig) & kDmaBusy) {
        }
    } else {
        wait_idle();
        set_frame_bits(16);
        pin_level(kPinDc, true);
        dc_data_ = true;
    }
    reg(kDma + kDmaRead) = reinterpret_cast<uint32_t>(px);
    reg(kDma + kDmaWrite) = kSpi1 + kSspDr;
    reg(kDma + kDmaCount) = count;
    reg(kDma + kDmaCtrlTrig) = kDmaEn | kDmaSize16 | kDmaIncrRead | (0u << kDmaChainShift) | (kDreqSpi1Tx << kDmaTreqShift);
}

bool Spi1Transport::reset(bool asserted) {
    wait_idle();
    pin_level(kPinRst, !asserted);
    return true;
}

bool Spi1Transport::backlight(bool on) {
    pin_level(kPinBl, on);
    return true;
}

void Spi1Transport::delay_ms(uint32_t ms) {
    wait_idle();  // a panel's delay counts from the end of the command
    const uint32_t t0 = reg(kTimer + kTimerRawL);
    while (reg(kTimer + kTimerRawL) - t0 < ms * 1000u) {
    }
}

}  // namespace pico
