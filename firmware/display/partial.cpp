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

// A span of band row y (panel row row0 + y), columns x0..x1.
bool send_span(UpdateSink& sink, const uint16_t* cur, uint16_t width, uint16_t row0, uint16_t y, uint16_t x0,
               uint16_t x1, uint16_t last_row, Stream& s, UpdateResult& r) {
    const uint16_t py = static_cast<uint16_t>(row0 + y);
    const bool continues = s.open && s.xs == x0 && s.xe == x1 && s.y == py && py <= s.ye;
    if (!continues) {
        if (!sink.window(x0, py, x1, last_row)) return false;
        ++r.windows;
        s.open = true, s.xs = x0, s.xe = x1, s.ye = last_row;
    }
    const uint32_t n = static_cast<uint32_t>(x1 - x0 + 1);
    if (!sink.pixels(cur + static_cast<uint32_t>(y) * width + x0, n)) return false;
    r.sent_pixels += n;
    s.y = static_cast<uint16_t>(py + 1);
    return true;
}

// The panel as a sink: send_frame's path.
class PanelSink final : public UpdateSink {
public:
    explicit PanelSink(DcsPanel& p) : p_(p) {}
    bool window(uint16_t x0, uint16_t y0, uint16_t x1, uint16_t y1) override {
        return p_.set_window(x0, y0, x1, y1) && p_.begin_write();
    }
    bool pixels(const uint16_t* px, uint32_t count) override { return p_.write_pixels(px, count); }
    bool rows(const uint16_t* first, uint32_t stride, uint16_t w, uint16_t h) override {
        return p_.write_rows(first, stride, w, h);
    }

private:
    DcsPanel& p_;
};

}  // namespace

bool send_band(UpdateSink& sink, uint16_t w, uint16_t row0, uint16_t h, const uint16_t* cur, const uint16_t* prev,
               UpdateMode mode, UpdateResult* result, uint32_t window_overhead_bytes) {
    UpdateResult r{0, 0, 0};
    bool ok = true;
    if (mode == UpdateMode::full || prev == nullptr) {
        r.changed_pixels = r.sent_pixels = static_cast<uint32_t>(w) * h;
        r.windows = 1;
        ok = sink.window(0, row0, static_cast<uint16_t>(w - 1), static_cast<uint16_t>(row0 + h - 1)) &&
             sink.rows(cur, w, w, h);
        if (result) *result = r;
        return ok;
    }

    // Pass 1: the changed rows and columns (band rows).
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
        ok = sink.window(static_cast<uint16_t>(x0), static_cast<uint16_t>(row0 + y0), static_cast<uint16_t>(x1),
                         static_cast<uint16_t>(row0 + y1)) &&
             sink.rows(cur + static_cast<uint32_t>(y0) * w + x0, w, rw, rh);
        if (result) *result = r;
        return ok;
    }

    // Pass 2: spans, row by row.
    const uint32_t merge_gap = (kSpanSplitBytes + window_overhead_bytes) / 2;  // pixels of gap worth sending
    const uint16_t last_row = static_cast<uint16_t>(row0 + y1);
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
            if (start >= 0 && !send_span(sink, cur, w, row0, static_cast<uint16_t>(y), static_cast<uint16_t>(start),
                                         static_cast<uint16_t>(end), last_row, s, r)) {
                ok = false;
                break;
            }
            start = end = x;
        }
        if (ok && start >= 0)
            ok = send_span(sink, cur, w, row0, static_cast<uint16_t>(y), static_cast<uint16_t>(start),
                           static_cast<uint16_t>(end), last_row, s, r);
    }
    if (result) *result = r;
    return ok;
}

bool send_frame(DcsPanel& panel, const uint16_t* cur, const uint16_t* prev, UpdateMode mode, UpdateResult* result,
                uint32_t window_overhead_bytes) {
    PanelSink sink(panel);
    return send_band(sink, panel.width(), 0, panel.height(), cur, prev, mode, result, window_overhead_bytes);
}

}  // namespace display
}  // namespace qr
