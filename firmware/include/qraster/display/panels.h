// The panels qraster drives, as data: one PanelSpec per module. Adding a
// panel is one table row in firmware/display/panels.cpp (its init table, its
// RAM geometry and the MADCTL/offset of each rotation).
#pragma once
#include <stdint.h>

#include "qraster/display/mipi_dcs.h"

namespace qr {
namespace display {

extern const PanelSpec kSt7789_240x240;  // 1.3"/1.54" IPS modules: 240x240 glass in 240x320 RAM
extern const PanelSpec kSt7789_240x320;  // 2.0" IPS modules
extern const PanelSpec kIli9341_320x240;  // 2.4"/2.8" TN modules, landscape at rotation 0

uint32_t panel_count();
const PanelSpec& panel_at(uint32_t index);
// nullptr if no panel has this name.
const PanelSpec* find_panel(const char* name);

}  // namespace display
}  // namespace qr
