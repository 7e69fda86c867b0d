// GPIO output lines (D/C, reset, backlight) behind a small interface:
// Gpiod1Chip implements it with libgpiod 1.6 (Debian bookworm); a libgpiod
// 2.x implementation (gpiod_chip_open + gpiod_line_request) replaces only
// this class.
#pragma once
#include <string>
#include <vector>

struct gpiod_chip;
struct gpiod_line;

namespace qr::panel {

class GpioOutputs {
public:
    virtual ~GpioOutputs() = default;
    // Opens a chip by name ("gpiochip0"), path ("/dev/gpiochip0"), label or number.
    virtual bool open(const std::string& chip) = 0;
    // Requests line `offset` as an output at `initial`; returns a handle >= 0, or -1 with error() set.
    virtual int request_output(unsigned offset, const std::string& role, int initial) = 0;
    virtual bool set(int handle, int value) = 0;
    virtual const std::string& error() const = 0;
};

class Gpiod1Chip final : public GpioOutputs {
public:
    Gpiod1Chip() = default;
    ~Gpiod1Chip() override;
    Gpiod1Chip(const Gpiod1Chip&) = delete;
    Gpiod1Chip& operator=(const Gpiod1Chip&) = delete;

    bool open(const std::string& chip) override;
    int request_output(unsigned offset, const std::string& role, int initial) override;
    bool set(int handle, int value) override;
    const std::string& error() const override { return error_; }

private:
    struct Line {
        gpiod_line* line;
        unsigned offset;
        std::string role;
    };
    gpiod_chip* chip_ = nullptr;
    std::string name_, error_;
    std::vector<Line> lines_;
};

}  // namespace qr::panel
