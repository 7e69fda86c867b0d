#include "qraster/display/mipi_dcs.h"

namespace qr {
namespace display {

RotationMode rotation_mode(const PanelSpec& p, Rotation r, bool mirror) {
    RotationMode m = p.rotation[static_cast<uint8_t>(r) & 3u];
    if (!mirror) return m;
    // Logical columns run along RAM columns (MX orders them) or, under MV,
    // along RAM rows (MY orders them).
    const bool exchanged = (m.madctl & dcs::kMadctlMV) != 0;
    const uint16_t extent = exchanged ? p.ram_height : p.ram_width;
    const uint16_t w = logical_width(p, r);
    m.madctl ^= exchanged ? dcs::kMadctlMY : dcs::kMadctlMX;
    m.column_offset = static_cast<uint16_t>(extent - m.column_offset - w);
    return m;
}

DcsPanel::DcsPanel(Transport& bus, const PanelSpec& spec, uint8_t* scratch, uint32_t scratch_bytes)
    : bus_(bus), spec_(spec), scratch_(scratch), scratch_bytes_(scratch_bytes & ~1u) {}

bool DcsPanel::send(bool data, const uint8_t* bytes, uint32_t count) {
    if (count == 0) return true;
    ++counts_.transfers;
    return bus_.write(data, bytes, count);
}

bool DcsPanel::command(uint8_t cmd, const uint8_t* params, uint32_t count) {
    counts_.command_bytes += 1;
    counts_.param_bytes += count;
    if (!send(false, &cmd, 1)) return false;
    return send(true, params, count);
}

bool DcsPanel::hardware_reset() {
    // Reset low for at least 10 us (ST7789, ILI9341), then up to 120 ms
    // before the controller accepts commands.
    if (!bus_.reset(false)) return false;
    bus_.delay_ms(1);
    if (!bus_.reset(true)) return false;
    bus_.delay_ms(spec_.reset_pulse_ms);
    if (!bus_.reset(false)) return false;
    bus_.delay_ms(spec_.reset_wait_ms);
    return true;
}

bool DcsPanel::run_init(const InitStep* steps, uint32_t count) {
    for (uint32_t i = 0; i < count; ++i) {
        const InitStep& s = steps[i];
        const uint32_t n = s.param_count <= sizeof s.params ? s.param_count : sizeof s.params;
        if (!command(s.command, s.params, n)) return false;
        if (s.delay_ms) bus_.delay_ms(s.delay_ms);
    }
    return true;
}

bool DcsPanel::set_madctl(uint8_t value) { return command(dcs::kMemoryAccess, &value, 1); }

bool DcsPanel::set_inversion(bool on) {
    return command(on ? dcs::kInversionOn : dcs::kInversionOff, nullptr, 0);
}

bool DcsPanel::init(Rotation r, bool mirror) {
    mode_ = rotation_mode(spec_, r, mirror);
    width_ = logical_width(spec_, r);
    height_ = logical_height(spec_, r);
    window_valid_ = false;
    if (!bus_.backlight(false)) return false;
    if (!hardware_reset()) return false;
    if (!run_init(spec_.init, spec_.init_count)) return false;
    const uint8_t madctl = static_cast<uint8_t>(mode_.madctl | (spec_.bgr ? dcs::kMadctlBGR : 0));
    if (!set_madctl(madctl)) return false;
    if (!set_inversion(spec_.invert)) return false;
    if (!command(dcs::kDisplayOn, nullptr, 0)) return false;
    bus_.delay_ms(20);
    return true;  // the backlight stays off: the RAM still holds power-on noise until a frame is written
}

bool DcsPanel::shutdown() {
    bool ok = bus_.backlight(false);
    ok = command(dcs::kDisplayOff, nullptr, 0) && ok;
    ok = command(dcs::kSleepIn, nullptr, 0) && ok;
    bus_.delay_ms(5);  // SLPIN: 5 ms before the next command or power-off
    return ok;
}

bool DcsPanel::set_window(uint16_t x0, uint16_t y0, uint16_t x1, uint16_t y1) {
    const uint16_t xs = static_cast<uint16_t>(x0 + mode_.column_offset), xe = static_cast<uint16_t>(x1 + mode_.column_offset);
    const uint16_t ys = static_cast<uint16_t>(y0 + mode_.row_offset), ye = static_cast<uint16_t>(y1 + mode_.row_offset);
    const bool columns = !window_valid_ || win_[0] != xs || win_[1] != xe;
    const bool rows = !window_valid_ || win_[2] != ys || win_[3] != ye;
    window_valid_ = false;  // until both commands went out
    if (columns) {
        const uint8_t p[4] = {static_cast<uint8_t>(xs >> 8), static_cast<uint8_t>(xs), static_cast<uint8_t>(xe >> 8),
                              static_cast<uint8_t>(xe)};
        if (!command(dcs::kColumnAddress, p, 4)) return false;
    }
    if (rows) {
        const uint8_t p[4] = {static_cast<uint8_t>(ys >> 8), static_cast<uint8_t>(ys), static_cast<uint8_t>(ye >> 8),
                              static_cast<uint8_t>(ye)};
        if (!command(dcs::kRowAddress, p, 4)) return false;
    }
    win_[0] = xs, win_[1] = xe, win_[2] = ys, win_[3] = ye;
    window_valid_ = true;
    return true;
}

bool DcsPanel::begin_write() { return command(dcs::kMemoryWrite, nullptr, 0); }

bool DcsPanel::write_pixels(const uint16_t* pixels, uint32_t count) {
    const uint32_t per_chunk = scratch_bytes_ / 2;
    if (per_chunk == 0) return false;
    while (count) {
        const uint32_t n = count < per_chunk ? count : per_chunk;
        for (uint32_t i = 0; i < n; ++i) {
            scratch_[2 * i] = static_cast<uint8_t>(pixels[i] >> 8);
            scratch_[2 * i + 1] = static_cast<uint8_t>(pixels[i]);
        }
        counts_.data_bytes += 2 * n;
        if (!send(true, scratch_, 2 * n)) return false;
        pixels += n;
        count -= n;
    }
    return true;
}

bool DcsPanel::write_rect(const uint16_t* fb, uint32_t stride, uint16_t x, uint16_t y, uint16_t w, uint16_t h) {
    if (w == 0 || h == 0) return true;
    if (static_cast<uint32_t>(x) + w > width_ || static_cast<uint32_t>(y) + h > height_ || stride < width_) return false;
    if (!set_window(x, y, static_cast<uint16_t>(x + w - 1), static_cast<uint16_t>(y + h - 1))) return false;
    return begin_write() && write_rows(fb + static_cast<uint32_t>(y) * stride + x, stride, w, h);
}

bool DcsPanel::write_rows(const uint16_t* first, uint32_t stride, uint16_t w, uint16_t h) {
    // Rows go out back to back through the scratch buffer, so a narrow
    // rectangle still fills whole chunks.
    const uint32_t per_chunk = scratch_bytes_ / 2;
    if (per_chunk == 0) return false;
    uint32_t fill = 0;
    for (uint16_t row = 0; row < h; ++row) {
        const uint16_t* src = first + static_cast<uint32_t>(row) * stride;
        for (uint16_t i = 0; i < w; ++i) {
            scratch_[2 * fill] = static_cast<uint8_t>(src[i] >> 8);
            scratch_[2 * fill + 1] = static_cast<uint8_t>(src[i]);
            if (++fill == per_chunk) {
                counts_.data_bytes += 2 * fill;
                if (!send(true, scratch_, 2 * fill)) return false;
                fill = 0;
            }
        }
    }
    counts_.data_bytes += 2 * fill;
    return send(true, scratch_, 2 * fill);
}

}  // namespace display
}  // namespace qr
