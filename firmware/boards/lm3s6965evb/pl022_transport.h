// qr::display::Transport over the LM3S6965's SSI0 (a PL022), wired as on the
// EK-LM3S6965 board to the OSRAM 128x64 OLED (SSD0323 controller):
//   PA2 SSI0Clk, PA3 SSI0Fss (the OLED's active-low chip select, driven by
//   the SSI around every frame), PA5 SSI0Tx; PC7 the OLED's D/C (high = data).
//   PD0 is the microSD card's active-low chip select on the same bus: it is
//   driven high (card deselected). QEMU 7.2 models this differently
//   (hw/arm/stellaris.c): PD0 also drives the OLED's chip select, as an
//   active-high line, so the same PD0 = 1 is what selects the OLED there.
// The panel has no reset line or backlight under software control.
#pragma once
#include <stdint.h>

#include "qraster/display/transport.h"

class Pl022Transport final : public qr::display::Transport {
public:
    void init();  // clocks, pins, SSI0 as SPI master, mode 2 (CPOL 1, CPHA 0), 8 bits, 4 MHz
    bool write(bool data, const uint8_t* bytes, uint32_t count) override;
    bool reset(bool asserted) override;
    bool backlight(bool on) override;
    void delay_ms(uint32_t ms) override;
};
