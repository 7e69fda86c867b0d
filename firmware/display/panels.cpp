// The panel table. Init sequences follow the controllers' datasheets (Sitronix
// ST7789V v1.6, Ilitek ILI9341 v1.11) and the values the Linux DRM tiny
// drivers use; MADCTL, inversion and the display-on are sent by DcsPanel::init
// after the table, from the flags below.
//
// Rotation convention (mipi_dcs.h): rotation r turns the image r degrees
// clockwise on the glass. With the glass showing RAM column c, row r at
// (c, r) for MADCTL = 0 (ST7789), rotation 90 is MV|MX, 180 is MX|MY and
// 270 is MV|MY; the 240x240 ST7789 glass shows RAM rows 0..239, so with MY
// set (rows addressed from 319 down) the visible rows start at 80.
#include "qraster/display/panels.h"

#include <string.h>

namespace qr {
namespace display {
namespace {

using namespace dcs;

constexpr uint8_t MX = kMadctlMX, MY = kMadctlMY, MV = kMadctlMV;

// ST7789V: software reset, sleep out, 16 bpp, porch / gate / VCOM / power
// settings at the datasheet's recommended values, 60 Hz frame rate, gamma.
const InitStep kSt7789Init[] = {
    {kSoftReset, 0, {}, 150},
    {kSleepOut, 0, {}, 120},
    {kPixelFormat, 1, {kColmod16bpp}, 10},
    {0xB2, 5, {0x0C, 0x0C, 0x00, 0x33, 0x33}, 0},  // PORCTRL: back/front porch 12, no separate idle porch
    {0xB7, 1, {0x35}, 0},                          // GCTRL: VGH 13.26 V, VGL -10.43 V
    {0xBB, 1, {0x19}, 0},                          // VCOMS: 0.725 V
    {0xC0, 1, {0x2C}, 0},                          // LCMCTRL: XMY/XBGR/XMX/XMH defaults
    {0xC2, 1, {0x01}, 0},                          // VDVVRHEN: VDV/VRH from the commands below
    {0xC3, 1, {0x12}, 0},                          // VRHS: 4.45 V
    {0xC4, 1, {0x20}, 0},                          // VDVS: 0 V
    {0xC6, 1, {0x0F}, 0},                          // FRCTRL2: 60 Hz
    {0xD0, 2, {0xA4, 0xA1}, 0},                    // PWCTRL1: AVDD 6.8 V, AVCL -4.8 V, VDS 2.3 V
    {0xE0, 14, {0xD0, 0x04, 0x0D, 0x11, 0x13, 0x2B, 0x3F, 0x54, 0x4C, 0x18, 0x0D, 0x0B, 0x1F, 0x23}, 0},  // PVGAMCTRL
    {0xE1, 14, {0xD0, 0x04, 0x0C, 0x11, 0x13, 0x2C, 0x3F, 0x44, 0x51, 0x2F, 0x1F, 0x1F, 0x20, 0x23}, 0},  // NVGAMCTRL
    {kNormalMode, 0, {}, 10},
};

// ILI9341: software reset, display off, the extended power/timing registers,
// power and VCOM control, 16 bpp, 70 Hz frame rate, display function control,
// gamma curve 1. The 15-byte gamma tables (E0/E1) do not fit an InitStep (14
// parameters) and stay at their power-on values.
const InitStep kIli9341Init[] = {
    {kSoftReset, 0, {}, 150},
    {kDisplayOff, 0, {}, 0},
    {0xCF, 3, {0x00, 0xC1, 0x30}, 0},        // power control B
    {0xED, 4, {0x64, 0x03, 0x12, 0x81}, 0},  // power-on sequence control
    {0xE8, 3, {0x85, 0x00, 0x78}, 0},        // driver timing control A
    {0xCB, 5, {0x39, 0x2C, 0x00, 0x34, 0x02}, 0},  // power control A
    {0xF7, 1, {0x20}, 0},                    // pump ratio control
    {0xEA, 2, {0x00, 0x00}, 0},              // driver timing control B
    {0xC0, 1, {0x23}, 0},                    // PWCTRL1: GVDD 4.6 V
    {0xC1, 1, {0x10}, 0},                    // PWCTRL2
    {0xC5, 2, {0x3E, 0x28}, 0},              // VMCTRL1: VCOMH 4.25 V, VCOML -1.5 V
    {0xC7, 1, {0x86}, 0},                    // VMCTRL2
    {kPixelFormat, 1, {kColmod16bpp}, 0},
    {0xB1, 2, {0x00, 0x1B}, 0},              // FRMCTR1: 70 Hz
    {0xB6, 3, {0x08, 0x82, 0x27}, 0},        // DFC: 320 lines
    {0xF2, 1, {0x00}, 0},                    // 3-gamma off
    {kGammaSet, 1, {0x01}, 0},               // gamma curve 1
    {kSleepOut, 0, {}, 120},
};

constexpr uint8_t count_of(const InitStep*, uint32_t n) { return static_cast<uint8_t>(n); }

}  // namespace

// The 240x240 glass shows RAM rows 0..239 of the 240x320 RAM.
const PanelSpec kSt7789_240x240 = {
    "st7789-240x240", 240, 240, 240, 320,
    {{0, 0, 0}, {MV | MX, 0, 0}, {MX | MY, 0, 80}, {MV | MY, 80, 0}},
    false, true, kSt7789Init, count_of(kSt7789Init, sizeof kSt7789Init / sizeof kSt7789Init[0]),
    62500000, 10, 120,
};

const PanelSpec kSt7789_240x320 = {
    "st7789-240x320", 240, 320, 240, 320,
    {{0, 0, 0}, {MV | MX, 0, 0}, {MX | MY, 0, 0}, {MV | MY, 0, 0}},
    false, true, kSt7789Init, count_of(kSt7789Init, sizeof kSt7789Init / sizeof kSt7789Init[0]),
    62500000, 10, 120,
};

// Landscape at rotation 0: the common modules' glass is mounted mirrored, so
// portrait upright is MX (Linux's ili9341 driver); turned 90 degrees that is MV.
const PanelSpec kIli9341_320x240 = {
    "ili9341-320x240", 320, 240, 240, 320,
    {{MV, 0, 0}, {MY, 0, 0}, {MV | MY | MX, 0, 0}, {MX, 0, 0}},
    true, false, kIli9341Init, count_of(kIli9341Init, sizeof kIli9341Init / sizeof kIli9341Init[0]),
    // 10 MHz is the datasheet's serial write cycle (100 ns); modules run far
    // faster in practice and Linux drivers default to 32 MHz or more.
    40000000, 10, 120,
};

namespace {
const PanelSpec* const kPanels[] = {&kSt7789_240x240, &kSt7789_240x320, &kIli9341_320x240};
}

uint32_t panel_count() { return sizeof kPanels / sizeof kPanels[0]; }
const PanelSpec& panel_at(uint32_t index) { return *kPanels[index < panel_count() ? index : 0]; }

const PanelSpec* find_panel(const char* name) {
    for (const PanelSpec* p : kPanels)
        if (strcmp(p->name, name) == 0) return p;
    return nullptr;
}

}  // namespace display
}  // namespace qr
