// The one narrow interface between a panel driver and the wires it talks
// through (Zephyr's display API idea, one level lower): the D/C level with a
// run of bytes, the reset line, the backlight, and a delay. Implementations:
// Linux spidev + libgpiod, a capture file (no hardware), and the bare-metal
// PL022 SSI of the Stellaris board. Integer-only, no heap, no exceptions:
// errors are reported by returning false.
#pragma once
#include <stdint.h>

namespace qr {
namespace display {

class Transport {
public:
    // Sends bytes with the D/C line low (command) or high (data).
    virtual bool write(bool data, const uint8_t* bytes, uint32_t count) = 0;
    // Drives the reset line: true = reset asserted (line low).
    virtual bool reset(bool asserted) = 0;
    virtual bool backlight(bool on) = 0;
    virtual void delay_ms(uint32_t ms) = 0;

protected:
    ~Transport() = default;
};

// One row of a panel's init sequence, as data (Linux DRM's mipi_dbi style).
struct InitStep {
    uint8_t command;
    uint8_t param_count;
    uint8_t params[14];
    uint16_t delay_ms;  // after the command
};

}  // namespace display
}  // namespace qr
