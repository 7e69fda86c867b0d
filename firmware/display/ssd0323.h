// The SSD0323 command set (Solomon Systech SSD0323 data sheet), as used by
// qr::display::Ssd0323 (qraster/display/ssd0323.h). Parameters follow their
// command with D/C low as well; only pixel data is sent with D/C high.
#pragma once
#include <stdint.h>

namespace qr {
namespace display {
namespace ssd0323 {

constexpr uint8_t kSetColumnAddress = 0x15;  // start, end: RAM column (two pixels each), 0..63
constexpr uint8_t kSetRowAddress = 0x75;     // start, end: RAM row, 0..79
constexpr uint8_t kSetContrast = 0x81;
constexpr uint8_t kHalfCurrent = 0x85;
constexpr uint8_t kSetRemap = 0xA0;
constexpr uint8_t kSetStartLine = 0xA1;
constexpr uint8_t kSetOffset = 0xA2;
constexpr uint8_t kNormalDisplay = 0xA4;
constexpr uint8_t kSetMultiplex = 0xA8;
constexpr uint8_t kSetDcDc = 0xAD;
constexpr uint8_t kDisplayOff = 0xAE;
constexpr uint8_t kDisplayOn = 0xAF;
constexpr uint8_t kSetPhaseLength = 0xB1;
constexpr uint8_t kSetRowPeriod = 0xB2;
constexpr uint8_t kSetClock = 0xB3;
constexpr uint8_t kSetGreyTable = 0xB8;  // 8 parameters
constexpr uint8_t kSetPrecharge = 0xBC;
constexpr uint8_t kSetVcomh = 0xBE;
constexpr uint8_t kSetVsl = 0xBF;
constexpr uint8_t kNop = 0xE3;

// kSetRemap bits.
constexpr uint8_t kRemapColumns = 0x01;
constexpr uint8_t kRemapNibbles = 0x02;   // swaps the nibbles: the high one is then the left pixel
constexpr uint8_t kRemapVertical = 0x04;  // address increment down the column instead of along the row
constexpr uint8_t kRemapCom = 0x10;
constexpr uint8_t kRemapComSplit = 0x40;

// Display RAM: 64 columns of two 4-bit pixels by 80 rows; the OSRAM panel
// shows 128x64 of it (rows 0..63 after the offset of the init sequence).
constexpr int kRamColumns = 64;
constexpr int kRamRows = 80;

}  // namespace ssd0323
}  // namespace display
}  // namespace qr
