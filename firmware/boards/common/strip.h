// One strip of a frame as the strip boards draw it (mps2's strip ELFs, the
// micro:bit, the OLED, the Pico): cleared, rendered by render_rows, its
// figures added to the frame's and, unless ticks is null, the SysTick ticks
// its rendering took to *ticks. The clear is not counted, as mps2's whole
// frame does not count clearing its buffers: the same pixels either way
// (240x240: 116,220 instructions on the M3 in 30 strips, mcu-profile's
// clear_target), so the strips' figures compare with the whole frame's.
#pragma once
#include <stdint.h>

#include "profile.h"
#include "qraster/pipeline.h"

// With `pixels`, the pixel stage runs on the core that draws that queue (pipeline.h).
inline bool render_strip(const qr::FixedScene& scene, qr::Target& strip, qr::Workspace& work, qr::RenderStats& total,
                         uint32_t* ticks, qr::PixelQueue* pixels = nullptr) {
    qr::RenderStats st{};
    if (pixels) qr::clear_target(strip, qr::pixel_t{}, *pixels);  // (by the pixel core)
    else qr::clear_target(strip, qr::pixel_t{});
    const uint32_t t0 = ticks ? qr_ticks_now() : 0;
    const bool drawn = qr::render_rows(scene, strip, work, &st, pixels);
    if (ticks) *ticks += qr_ticks_since(t0);
    total.shaded += st.shaded, total.fragments += st.fragments, total.triangles = st.triangles;
    total.rasterized += st.rasterized, total.culled += st.culled, total.clipped += st.clipped;
    total.skipped += st.skipped, total.kept += st.kept;
    for (int v = 0; v < 4; ++v) total.variant[v] += st.variant[v];
    return drawn;
}
