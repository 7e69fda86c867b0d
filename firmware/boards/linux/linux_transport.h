// The Transport of a panel on a Linux board: spidev for the bytes, three GPIO
// outputs for D/C, reset and the backlight (reset and backlight optional).
#pragma once
#include <string>

#include "gpio.h"
#include "qraster/display/transport.h"
#include "spidev.h"

namespace qr::panel {

class LinuxTransport final : public display::Transport {
public:
    LinuxTransport(SpiDev& spi, GpioOutputs& gpio) : spi_(spi), gpio_(gpio) {}

    // Requests the lines (offset < 0: not connected). The D/C line is required.
    bool attach(int dc, int reset, int backlight);

    bool write(bool data, const uint8_t* bytes, uint32_t count) override;
    bool reset(bool asserted) override;
    bool backlight(bool on) override;
    void delay_ms(uint32_t ms) override;

    const std::string& error() const { return error_; }

private:
    SpiDev& spi_;
    GpioOutputs& gpio_;
    int dc_ = -1, reset_ = -1, backlight_ = -1;
    int dc_level_ = -1;
    std::string error_;
};

}  // namespace qr::panel
