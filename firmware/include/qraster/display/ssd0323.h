// Driver for the SSD0323 OLED controller on the OSRAM Pictiva 128x64 panel
// (16 grey levels; the EK-LM3S6965 board's display), over any Transport.
// Draws the core's GRAY4 framebuffer (one level 0..15 per byte) by packing
// two pixels per byte, the left pixel in the high nibble. No heap, no
// exceptions: every call returns false if the transport fails.
#pragma once
#include <stdint.h>

#include "qraster/display/transport.h"

namespace qr {
namespace display {

// The panel's init sequence (OSRAM application note AN018, as in the
// EK-LM3S6965 vendor driver): addressing, remap (horizontal increment, nibble
// remap), offset and multiplex for the 64 visible rows, timing, the grey-scale
// table and the DC-DC converter. The display is switched on separately.
extern const InitStep kSsd0323Init[];
extern const uint32_t kSsd0323InitSteps;

// Sends each step's command and parameters (D/C low), then waits its delay.
bool run_init_sequence(Transport& t, const InitStep* steps, uint32_t count);

class Ssd0323 {
public:
    static constexpr int kWidth = 128, kHeight = 64;

    explicit Ssd0323(Transport& t) : t_(t) {}

    // Reset pulse, init sequence, display RAM cleared, display on.
    bool init();
    // Zeroes the whole display RAM (80 rows, including the 16 not shown).
    bool clear();
    bool display_on(bool on);
    // Draws width x height pixels of a GRAY4 image (row-major, `stride` bytes
    // per row, levels above 15 are clamped) at (x, y) of the panel. x and width
    // must be even (two pixels per byte); the rectangle must lie on the panel.
    bool draw_gray4(const uint8_t* pixels, int stride, int x, int y, int width, int height);
    // Only the window of draw_gray4 (same rules): the next width x height / 2
    // data bytes, sent by the caller (e.g. from an interrupt), fill it row by row.
    bool set_window(int x, int y, int width, int height);

private:
    bool command(uint8_t c, uint8_t p0, uint8_t p1);
    Transport& t_;
};

}  // namespace display
}  // namespace qr
