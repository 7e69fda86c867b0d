// qr::display::Transport over the LM3S6965's SSI0 (a PL022), wired as on the
// EK-LM3S6965 board to the OSRAM 128x64 OLED (SSD0323 controller):
//   PA2 SSI0Clk, PA3 SSI0Fss (the OLED's active-low chip select, driven by
//   the SSI around every frame), PA5 SSI0Tx; PC7 the OLED's D/C (high = data).
//   PD0 is the microSD card's active-low chip select on the same bus: it is
//   driven high (card deselected). QEMU 7.2 models this differently
//   (hw/arm/stellaris.c): PD0 also drives the OLED's chip select, as an
//   active-high line, so the same PD0 = 1 is what selects the OLED there.
// The panel has no reset line or backlight under software control.
//
// Two ways to send. write() (the Transport: commands, the panel's init) is
// polled. send_gray4() hands a strip of GRAY4 pixels to the SSI0 interrupt
// and returns at once: the interrupt (SSIIM.TXIM: the TX FIFO half empty or
// less) packs two pixels a byte into the FIFO while the core renders the
// next strip. The D/C line changes only with the SSI idle (BSY clear, both
// FIFOs drained): write() first waits for a strip still being sent.
#pragma once
#include <stdint.h>

#include "qraster/display/transport.h"

class Pl022Transport final : public qr::display::Transport {
public:
    void init();  // clocks, pins, SSI0 as SPI master, mode 2 (CPOL 1, CPHA 0), 8 bits, 4 MHz; its IRQ enabled
    bool write(bool data, const uint8_t* bytes, uint32_t count) override;
    bool reset(bool asserted) override;
    bool backlight(bool on) override;
    void delay_ms(uint32_t ms) override;

    // Starts sending `count` GRAY4 pixels (levels 0..15 one a byte, levels
    // above 15 clamped; count even) as data bytes, two pixels a byte with the
    // left one in the high nibble, from the SSI0 interrupt. The pixels must
    // stay unchanged until strip_busy() is false. False, sending nothing, if
    // a strip is still being sent or count is zero or odd.
    bool send_gray4(const uint8_t* pixels, uint32_t count);
    bool strip_busy() const;
    // Sleeps (WFI) until the interrupt has put the strip's last byte into the FIFO.
    void wait_strip();

    // What has gone out so far: data bytes the interrupt wrote, the strips it
    // finished and its entries; data bytes write() sent (polled).
    uint32_t interrupt_bytes() const;
    uint32_t interrupt_strips() const;
    uint32_t interrupt_entries() const;
    uint32_t polled_data_bytes() const { return polled_data_; }

private:
    uint32_t polled_data_ = 0;
};
