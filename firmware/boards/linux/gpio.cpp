#include "gpio.h"

#include <gpiod.h>

#include <cerrno>
#include <cstring>

namespace qr::panel {

Gpiod1Chip::~Gpiod1Chip() {
    for (Line& l : lines_) gpiod_line_release(l.line);
    if (chip_) gpiod_chip_close(chip_);
}

bool Gpiod1Chip::open(const std::string& chip) {
    name_ = chip;
    errno = 0;
    // gpiod_chip_open_lookup takes a name, a /dev path, a label or a number.
    chip_ = gpiod_chip_open_lookup(chip.c_str());
    if (!chip_) {
        const int e = errno ? errno : ENOENT;
        error_ = chip + ": " + std::strerror(e) +
                 (e == EACCES || e == EPERM ? " — run as root or add the user to the gpio group"
                                            : " — check the chip name with gpiodetect (Raspberry Pi: gpiochip0)");
        return false;
    }
    return true;
}

int Gpiod1Chip::request_output(unsigned offset, const std::string& role, int initial) {
    if (!chip_) return error_ = name_ + ": not open", -1;
    gpiod_line* line = gpiod_chip_get_line(chip_, offset);
    if (!line) {
        error_ = name_ + ": no line " + std::to_string(offset) + " for " + role + " (the chip has " +
                 std::to_string(gpiod_chip_num_lines(chip_)) + " lines) — check the --" + role + " number";
        return -1;
    }
    const std::string consumer = "qraster-panel " + role;
    if (gpiod_line_request_output(line, consumer.c_str(), initial) < 0) {
        const int e = errno;
        error_ = name_ + " line " + std::to_string(offset) + " (" + role + "): " + std::strerror(e) +
                 (e == EBUSY ? " — another program or a kernel driver (an overlay, the SPI chip select) holds it; see gpioinfo " + name_
                             : std::string());
        return -1;
    }
    lines_.push_back({line, offset, role});
    return static_cast<int>(lines_.size() - 1);
}

bool Gpiod1Chip::set(int handle, int value) {
    if (handle < 0 || static_cast<size_t>(handle) >= lines_.size()) return error_ = name_ + ": bad line handle", false;
    if (gpiod_line_set_value(lines_[handle].line, value) < 0) {
        const int e = errno;
        error_ = name_ + " line " + std::to_string(lines_[handle].offset) + " (" + lines_[handle].role + "): " + std::strerror(e);
        return false;
    }
    return true;
}

}  // namespace qr::panel
