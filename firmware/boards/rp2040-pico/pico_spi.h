// qr::display::Transport over the RP2040's SPI1, wired as on the Waveshare
// Pico-LCD-1.3 (ST7789, 240x240): GP10 SCK, GP11 MOSI (SPI1 functions), GP9
// CS (active low), GP8 D/C (high = data), GP12 RST (active low), GP13 BL
// (high = on), the last four driven as SIO outputs.
//
// Commands and their parameters go byte by byte through the FIFO (8-bit
// frames). Pixels go by DMA channel 0, paced by SPI1's TX DREQ, straight from
// an RGB565 buffer as 16-bit frames (the PL022 shifts the high byte first:
// big-endian on the wire, as the ST7789 wants), while the CPU goes on with the
// next strip. D/C, CS, the frame size and the reset line change only once the
// DMA channel is done and the SPI is idle (wait_idle()); pixels that follow
// pixels (D/C already high, 16-bit frames) start as soon as the DMA channel
// is free, while the SPI still shifts the previous ones.
#pragma once
#include <stdint.h>

#include "qraster/display/transport.h"

namespace pico {

constexpr int kPinDc = 8, kPinCs = 9, kPinSck = 10, kPinMosi = 11, kPinRst = 12, kPinBl = 13;

class Spi1Transport final : public qr::display::Transport {
public:
    // SPI1 as master, mode 3 (CPOL 1, CPHA 1: frames back to back), clk_peri / 2.
    void init();
    bool write(bool data, const uint8_t* bytes, uint32_t count) override;
    bool reset(bool asserted) override;
    bool backlight(bool on) override;
    void delay_ms(uint32_t ms) override;

    // Starts sending count RGB565 pixels from px with D/C high, by DMA; returns
    // at once. px must stay untouched until the DMA channel is done (its
    // completion interrupt, or wait_idle()).
    void start_pixels(const uint16_t* px, uint32_t count);
    // Until the DMA channel has fed its last pixel and the SPI has shifted it out.
    void wait_idle();

private:
    void set_frame_bits(uint32_t bits);
    uint32_t frame_bits_ = 8;
    bool dc_data_ = true;
};

}  // namespace pico
