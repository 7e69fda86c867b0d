#include "qraster/display/partial.h"

#include <string.h>

namespace qr {
namespace display {
namespace {

// The running RAMWR: its window's columns, last row, and where the next
// pixel lands.
struct Stream {
    bool open;
    uint16_t xs, xe, ye;
    uint16_t y;  // the next pixel is at (xs, y): spans always fill whole window rows
};

bool send_span(DcsPanel& p, const uint16_t* cur, uint16_t y, uint16_t x0, uint16_t x1, uint16_t last_row, Stream& s,
               UpdateResult& r) {
    const bool continues = s.open && s.xs == x0 && s.xe == x1 && s.y == y && y <= s.ye;
    if (!continues) {
        if (!p.set_window(x0, y, x1, last_row) || !p.begin_write()) return false;
        ++r.windows;
        s.open = true, s.xs = x0, s.xe = x1, s.ye = last_row;
    }
    const uint32_t n = static_cast<uint32_t>(x1 - x0 + 1);
    if (!p.write_pixels(cur + static_cast<uint32_t>(y) * p.width() + x0, n)) return false;
    r.sent_pixels += n;
    s.y = static_cast<uint16_t>(y + 1);
    return true;
}

}  // namespace

bool send_frame(DcsPanel& panel, const uint16_t* cur, const uint16_t* prev, UpdateMode mode, UpdateResult* result,
                uint32_t window_overhead_bytes) {
    UpdateResult r{0, 0, 0};
    const uint16_t w = panel.width(), h = panel.height();
    const uint32_t total = static_cast<uint32_t>(w) * h;
    bool ok = true;
    if (mode == UpdateMode::full || prev == nullptr) {
        r.changed_pixels = r.sent_pixels = total;
        r.windows = 1;
        ok = panel.write_rect(cur, w, 0, 0, w, h);
        if (result) *result = r;
        return ok;
    }

    // Pass 1: the changed rows and columns.
    int32_t y0 = -1, y1 = -1, x0 = w, x1 = -1;
    for (uint16_t y = 0; y < h; ++y) {
        const uint16_t* a = cur + static_cast<uint32_t>(y) * w;
        const uint16_t* b = prev + static_cast<uint32_t>(y) * w;
        if (memcmp(a, b, sizeof(uint16_t) * w) == 0) continue;
        if (y0 < 0) y0 = y;
        y1 = y;
        for (uint16_t x = 0; x < w; ++x)
            if (a[x] != b[x]) {
                ++r.changed_pixels;
                if (x < x0) x0 = x;
                if (x > x1) x1 = x;
            }
    }
    if (y0 < 0) {  // nothing changed
        if (result) *result = r;
        return true;
    }

    if (mode == UpdateMode::rect) {
        const uint16_t rw = static_cast<uint16_t>(x1 - x0 + 1), rh = static_cast<uint16_t>(y1 - y0 + 1);
        r.sent_pixels = static_cast<uint32_t>(rw) * rh;
        r.windows = 1;
        ok = panel.write_rect(cur, w, static_cast<uint16_t>(x0), static_cast<uint16_t>(y0), rw, rh);
        if (result) *result = r;
        return ok;
    }

    // Pass 2: spans, row by row.
    const uint32_t merge_gap = (kSpanSplitBytes + window_overhead_bytes) / 2;  // pixels of gap worth sending
    Stream s{false, 0, 0, 0, 0};
    for (int32_t y = y0; ok && y <= y1; ++y) {
        const uint16_t* a = cur + static_cast<uint32_t>(y) * w;
        const uint16_t* b = prev + static_cast<uint32_t>(y) * w;
        int32_t start = -1, end = -1;  // the span being grown
        for (int32_t x = 0; x < w; ++x) {
            if (a[x] == b[x]) continue;
            if (start >= 0 && static_cast<uint32_t>(x - end - 1) <= merge_gap) {
                end = x;
                continue;
            }
            if (start >= 0 && !send_span(panel, cur, static_cast<uint16_t>(y), static_cast<uint16_t>(start),
                                         static_cast<uint16_t>(end), static_cast<uint16_t>(y1), s, r)) {
                ok = false;
                break;
            }
            start = end = x;
        }
        if (ok && start >= 0)
            ok = send_span(panel, cur, static_cast<uint16_t>(y), static_cast<uint16_t>(start), static_cast<uint16_t>(end),
                           static_cast<uint16_t>(y1), s, r);
    }
    if (result) *result = r;
    return ok;
}

}  // namespace display
}  // namespace qr
