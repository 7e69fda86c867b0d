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
