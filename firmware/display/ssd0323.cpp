#include "qraster/display/ssd0323.h"

#include "ssd0323.h"  // firmware/display/ssd0323.h: the command set

namespace qr {
namespace display {

using namespace ssd0323;

const InitStep kSsd0323Init[] = {
    {kSetColumnAddress, 2, {0, kRamColumns - 1}, 0},
    {kSetRowAddress, 2, {0, 63}, 0},
    {kSetContrast, 1, {50}, 0},
    {kHalfCurrent, 0, {}, 0},
    {kSetRemap, 1, {kRemapComSplit | kRemapCom | kRemapNibbles}, 0},  // 0x52: horizontal increment
    {kSetStartLine, 1, {0}, 0},
    {kSetOffset, 1, {0x4C}, 0},
    {kNormalDisplay, 0, {}, 0},
    {kSetMultiplex, 1, {63}, 0},  // 64 rows
    {kSetPhaseLength, 1, {0x22}, 0},
    {kSetRowPeriod, 1, {70}, 0},
    {kSetClock, 1, {0xF1}, 0},
    {kSetVsl, 1, {0x0D}, 0},
    {kSetVcomh, 1, {0x02}, 0},
    {kSetPrecharge, 1, {0x10}, 0},
    {kSetGreyTable, 8, {0x01, 0x11, 0x22, 0x32, 0x43, 0x54, 0x65, 0x76}, 0},
    {kSetDcDc, 1, {0x03}, 100},  // DC-DC converter on; let it settle
};
const uint32_t kSsd0323InitSteps = sizeof kSsd0323Init / sizeof kSsd0323Init[0];

bool run_init_sequence(Transport& t, const InitStep* steps, uint32_t count) {
    for (uint32_t i = 0; i < count; ++i) {
        const InitStep& s = steps[i];
        if (s.param_count > sizeof s.params) return false;
        uint8_t bytes[1 + sizeof s.params];
        bytes[0] = s.command;
        for (uint32_t k = 0; k < s.param_count; ++k) bytes[1 + k] = s.params[k];
        if (!t.write(false, bytes, 1u + s.param_count)) return false;
        if (s.delay_ms) t.delay_ms(s.delay_ms);
    }
    return true;
}

bool Ssd0323::command(uint8_t c, uint8_t p0, uint8_t p1) {
    const uint8_t bytes[3] = {c, p0, p1};
    return t_.write(false, bytes, 3);
}

bool Ssd0323::init() {
    if (!t_.reset(true)) return false;
    t_.delay_ms(1);
    if (!t_.reset(false)) return false;
    t_.delay_ms(1);
    return run_init_sequence(t_, kSsd0323Init, kSsd0323InitSteps) && clear() && display_on(true);
}

bool Ssd0323::display_on(bool on) {
    const uint8_t c = on ? kDisplayOn : kDisplayOff;
    return t_.write(false, &c, 1);
}

bool Ssd0323::clear() {
    if (!command(kSetColumnAddress, 0, kRamColumns - 1) || !command(kSetRowAddress, 0, kRamRows - 1)) return false;
    const uint8_t zeros[kRamColumns] = {};
    for (int row = 0; row < kRamRows; ++row)
        if (!t_.write(true, zeros, sizeof zeros)) return false;
    return true;
}

bool Ssd0323::set_window(int x, int y, int width, int height) {
    if (x < 0 || y < 0 || width < 2 || height < 1 || (x | width) & 1 || x + width > kWidth || y + height > kHeight)
        return false;
    // A window of RAM columns x/2 .. (x+width)/2-1 and rows y .. y+height-1,
    // filled row by row (horizontal increment, set by the init sequence).
    return command(kSetColumnAddress, static_cast<uint8_t>(x / 2), static_cast<uint8_t>((x + width) / 2 - 1)) &&
           command(kSetRowAddress, static_cast<uint8_t>(y), static_cast<uint8_t>(y + height - 1));
}

bool Ssd0323::draw_gray4(const uint8_t* pixels, int stride, int x, int y, int width, int height) {
    if (stride < width || !set_window(x, y, width, height)) return false;
    uint8_t line[kWidth / 2];
    for (int r = 0; r < height; ++r) {
        const uint8_t* p = pixels + r * stride;
        for (int c = 0; c < width / 2; ++c) {
            const uint8_t left = p[2 * c] > 15 ? 15 : p[2 * c], right = p[2 * c + 1] > 15 ? 15 : p[2 * c + 1];
            line[c] = static_cast<uint8_t>(left << 4 | right);
        }
        if (!t_.write(true, line, static_cast<uint32_t>(width / 2))) return false;
    }
    return true;
}

}  // namespace display
}  // namespace qr
