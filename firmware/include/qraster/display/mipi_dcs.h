// MIPI DCS (Display Command Set), written once for every DBI type C panel
// (ST7789, ILI9341, ...): hardware reset, the init-table runner, MADCTL
// (rotation, mirror, BGR), inversion, the CASET/RASET window (end inclusive),
// RAMWR and RGB565 pixels sent big-endian. A panel is data (PanelSpec,
// panels.h); this driver turns it into bytes on a Transport.
//
// Device code: integer-only, no heap, no exceptions. The driver keeps no
// pixel memory: the caller lends it a scratch buffer for the big-endian
// conversion (any size >= 2 bytes; the chunk each data write carries).
#pragma once
#include <stdint.h>

#include "qraster/display/transport.h"

namespace qr {
namespace display {

// DCS command codes (MIPI DCS 1.3 numbering, shared by ST7789 and ILI9341).
namespace dcs {
constexpr uint8_t kNop = 0x00;
constexpr uint8_t kSoftReset = 0x01;
constexpr uint8_t kSleepIn = 0x10;
constexpr uint8_t kSleepOut = 0x11;
constexpr uint8_t kNormalMode = 0x13;
constexpr uint8_t kInversionOff = 0x20;
constexpr uint8_t kInversionOn = 0x21;
constexpr uint8_t kGammaSet = 0x26;
constexpr uint8_t kDisplayOff = 0x28;
constexpr uint8_t kDisplayOn = 0x29;
constexpr uint8_t kColumnAddress = 0x2A;  // CASET: start, end (inclusive), 16-bit big-endian each
constexpr uint8_t kRowAddress = 0x2B;     // RASET
constexpr uint8_t kMemoryWrite = 0x2C;    // RAMWR
constexpr uint8_t kMemoryAccess = 0x36;   // MADCTL
constexpr uint8_t kPixelFormat = 0x3A;    // COLMOD
constexpr uint8_t kWriteContinue = 0x3C;  // WRMEMC

// MADCTL bits.
constexpr uint8_t kMadctlMY = 0x80;   // row address order (mirror rows)
constexpr uint8_t kMadctlMX = 0x40;   // column address order (mirror columns)
constexpr uint8_t kMadctlMV = 0x20;   // row/column exchange
constexpr uint8_t kMadctlML = 0x10;   // vertical refresh order
constexpr uint8_t kMadctlBGR = 0x08;  // colour order of the glass
constexpr uint8_t kMadctlMH = 0x04;   // horizontal refresh order

// COLMOD value for 16 bits per pixel (RGB565) on the DBI interface.
constexpr uint8_t kColmod16bpp = 0x55;
}  // namespace dcs

// How the image is turned on the glass, clockwise, as a viewer holding the
// panel the way its rotation-0 image is upright sees it.
enum class Rotation : uint8_t { r0 = 0, r90 = 1, r180 = 2, r270 = 3 };

// One rotation of a panel: the MADCTL address bits (MY/MX/MV only) and where
// the visible area starts in the CASET/RASET address space they give.
struct RotationMode {
    uint8_t madctl;
    uint16_t column_offset, row_offset;
};

// A panel as data. Sizes are in pixels; "RAM" is the controller's frame
// memory, ram_width columns x ram_height rows with MADCTL = 0.
struct PanelSpec {
    const char* name;
    uint16_t width, height;           // visible size at rotation 0
    uint16_t ram_width, ram_height;   // frame memory (MADCTL = 0 addressing)
    RotationMode rotation[4];         // indexed by Rotation
    bool bgr;                         // the glass is BGR: set MADCTL.BGR
    bool invert;                      // the glass needs INVON for true colours (IPS)
    const InitStep* init;             // run after the reset, before MADCTL/inversion/display on
    uint8_t init_count;
    uint32_t max_spi_hz;              // the controller's write-cycle limit (datasheet), as a bus clock
    uint16_t reset_pulse_ms, reset_wait_ms;
};

// Visible size at a rotation.
inline uint16_t logical_width(const PanelSpec& p, Rotation r) {
    return (static_cast<uint8_t>(r) & 1u) ? p.height : p.width;
}
inline uint16_t logical_height(const PanelSpec& p, Rotation r) {
    return (static_cast<uint8_t>(r) & 1u) ? p.width : p.height;
}

// The MADCTL value and offsets for a rotation, mirrored left-right if asked:
// the bit that orders logical columns (MX, or MY under MV) is flipped and the
// column offset moved to the other end of the address range.
RotationMode rotation_mode(const PanelSpec& p, Rotation r, bool mirror);

// Bytes counted by the driver, for the statistics (commands include their
// parameters; a "transfer" is one Transport::write call).
struct BusCounts {
    uint32_t command_bytes;
    uint32_t data_bytes;     // parameters excluded: pixel bytes after RAMWR
    uint32_t param_bytes;
    uint32_t transfers;
};

class DcsPanel {
public:
    DcsPanel(Transport& bus, const PanelSpec& spec, uint8_t* scratch, uint32_t scratch_bytes);

    // Backlight off, hardware reset, init table, COLMOD, MADCTL, inversion,
    // display on. The caller turns the backlight on once the first frame is
    // written. False if any transport call failed.
    bool init(Rotation r, bool mirror);
    // Display off, sleep in, backlight off (best effort: each step is tried).
    bool shutdown();

    bool hardware_reset();
    bool run_init(const InitStep* steps, uint32_t count);
    bool command(uint8_t cmd, const uint8_t* params, uint32_t count);
    bool set_madctl(uint8_t value);
    bool set_inversion(bool on);
    // The RAM window in logical coordinates of the current rotation, ends
    // inclusive. The offsets are added here. CASET/RASET are only sent when
    // they differ from the window in force (always after init()).
    bool set_window(uint16_t x0, uint16_t y0, uint16_t x1, uint16_t y1);
    // RAMWR: the write pointer goes to the window's start.
    bool begin_write();
    // Pixel data (after begin_write), big-endian on the wire.
    bool write_pixels(const uint16_t* pixels, uint32_t count);
    // A rectangle of a framebuffer at least the panel's size (stride in pixels):
    // window, RAMWR, rows. False if the rectangle leaves the panel.
    bool write_rect(const uint16_t* fb, uint32_t stride, uint16_t x, uint16_t y, uint16_t w, uint16_t h);
    // Pixel data of h rows of w pixels, stride apart from first (after
    // set_window + begin_write), packed back to back as write_rect does.
    bool write_rows(const uint16_t* first, uint32_t stride, uint16_t w, uint16_t h);

    uint16_t width() const { return width_; }
    uint16_t height() const { return height_; }
    const PanelSpec& spec() const { return spec_; }
    const RotationMode& mode() const { return mode_; }
    const BusCounts& counts() const { return counts_; }

    // Bytes a window costs when both CASET and RASET change: 2 x (1 + 4) + RAMWR.
    static constexpr uint32_t kWindowBytes = 11;

private:
    bool send(bool data, const uint8_t* bytes, uint32_t count);

    Transport& bus_;
    const PanelSpec& spec_;
    uint8_t* scratch_;
    uint32_t scratch_bytes_;
    RotationMode mode_{};
    uint16_t width_ = 0, height_ = 0;
    bool window_valid_ = false;
    uint16_t win_[4] = {0, 0, 0, 0};  // RAM addresses: xs, xe, ys, ye
    BusCounts counts_{};
};

}  // namespace display
}  // namespace qr
