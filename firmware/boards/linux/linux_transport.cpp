#include "linux_transport.h"

#include <time.h>

#include <cerrno>

namespace qr::panel {

bool LinuxTransport::attach(int dc, int reset, int backlight) {
    // Initial levels: D/C command, reset released (high), backlight off.
    if ((dc_ = gpio_.request_output(static_cast<unsigned>(dc), "dc", 0)) < 0) return error_ = gpio_.error(), false;
    dc_level_ = 0;
    if (reset >= 0 && (reset_ = gpio_.request_output(static_cast<unsigned>(reset), "reset", 1)) < 0)
        return error_ = gpio_.error(), false;
    if (backlight >= 0 && (backlight_ = gpio_.request_output(static_cast<unsigned>(backlight), "backlight", 0)) < 0)
        return error_ = gpio_.error(), false;
    return true;
}

bool LinuxTransport::write(bool data, const uint8_t* bytes, uint32_t count) {
    const int level = data ? 1 : 0;
    if (level != dc_level_) {
        if (!gpio_.set(dc_, level)) return error_ = gpio_.error(), false;
        dc_level_ = level;
    }
    if (!spi_.write(bytes, count)) return error_ = spi_.error(), false;
    return true;
}

bool LinuxTransport::reset(bool asserted) {
    if (reset_ < 0) return true;  // not wired: the init table's software reset does the job
    if (!gpio_.set(reset_, asserted ? 0 : 1)) return error_ = gpio_.error(), false;
    return true;
}

bool LinuxTransport::backlight(bool on) {
    if (backlight_ < 0) return true;
    if (!gpio_.set(backlight_, on ? 1 : 0)) return error_ = gpio_.error(), false;
    return true;
}

void LinuxTransport::delay_ms(uint32_t ms) {
    timespec t{static_cast<time_t>(ms / 1000), static_cast<long>(ms % 1000) * 1000000L};
    while (nanosleep(&t, &t) != 0 && errno == EINTR) {
    }
}

}  // namespace qr::panel
