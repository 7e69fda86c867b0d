// Partial updates: between frames only what changed is sent. The caller owns
// both framebuffers (the new frame and the one the panel shows); nothing is
// allocated here.
//
//   spans  per row, the runs of changed pixels; two runs of a row are merged
//          when sending the pixels between them costs no more than opening
//          a new window there (CASET + RAMWR: 6 bytes, RASET is unchanged on
//          the same row). Windows reach down to the last changed row, so a
//          span with the same columns on the next row continues the running
//          RAMWR without any command.
//   rect   one window: the bounding rectangle of every changed pixel.
//   full   the whole frame (also the first frame, prev == nullptr).
#pragma once
#include <stdint.h>

#include "qraster/display/mipi_dcs.h"

namespace qr {
namespace display {

enum class UpdateMode : uint8_t { full, spans, rect };

struct UpdateResult {
    uint32_t changed_pixels;  // pixels that differ from prev (all of them for a full frame)
    uint32_t sent_pixels;     // pixels sent (>= changed: merged gaps, the rectangle's unchanged pixels)
    uint32_t windows;         // RAMWR commands
};

// Cost in bytes of splitting a row's span in two instead of sending the gap.
constexpr uint32_t kSpanSplitBytes = 6;

// Where an update goes: the panel itself (send_frame), or a queue that a DMA
// interrupt sends from (the Pico's strips). window(): the RAM window (ends
// inclusive) and RAMWR; pixels(): the next count pixels of it, from px;
// rows(): the next h rows of w pixels, stride apart from first.
class UpdateSink {
public:
    virtual bool window(uint16_t x0, uint16_t y0, uint16_t x1, uint16_t y1) = 0;
    virtual bool pixels(const uint16_t* px, uint32_t count) = 0;
    virtual bool rows(const uint16_t* first, uint32_t stride, uint16_t w, uint16_t h) = 0;

protected:
    ~UpdateSink() = default;
};

// The update of a band of rows: rows [row0, row0 + rows) of a panel width
// pixels wide, cur and prev pointing at the band's first row (stride width).
// The rules above apply within the band (rect: the band's changed pixels'
// bounding rectangle; spans: windows reach down to the band's last changed
// row). send_frame is this with the whole frame as the band; a renderer
// that holds one strip at a time calls it per strip with the previous
// frame's rows of that strip. prev == nullptr or mode full: the whole band,
// one window. Nothing changed: nothing sent. False if the sink failed.
bool send_band(UpdateSink& sink, uint16_t width, uint16_t row0, uint16_t rows, const uint16_t* cur,
               const uint16_t* prev, UpdateMode mode, UpdateResult* result, uint32_t window_overhead_bytes = 0);

// Sends cur (panel.width() x panel.height(), row-major RGB565) to the panel:
// everything, or what differs from prev, which must hold what the panel
// shows. False if the transport failed (the panel content is then unknown:
// send the next frame with prev == nullptr). A frame without changes sends
// nothing.
// window_overhead_bytes: what opening a window costs beyond its command
// bytes (per-transfer time on the bus, as bytes), added to kSpanSplitBytes
// in the merge rule; 0 minimises the bytes sent.
bool send_frame(DcsPanel& panel, const uint16_t* cur, const uint16_t* prev, UpdateMode mode, UpdateResult* result,
                uint32_t window_overhead_bytes = 0);

}  // namespace display
}  // namespace qr
