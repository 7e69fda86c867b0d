// The Cortex-M0's assembly pixel loop (firmware/src/span_armv6m.h) against
// the loop it replaces, run on the device (QEMU mps2-an385, M0 build): random
// spans whose depth passes and fails and whose levels run below 0 and above
// 255 on every channel, the clamps the bunny's frames never reach (its
// levels stay within 18..182). Each span is drawn by both into copies of the
// same buffers; the depth and colour buffers and the hidden fragments must be
// equal, and every clamp must have been taken. Prints one line; the exit
// status is 0 when all is equal.
#include <stdint.h>

#include "semihost.h"
#include "shaders_cpp/shader.h"  // what traverse.h's fragment programs see
#include "span_armv6m.h"
#include "text.h"
#include "traverse.h"

#if !defined(QR_SPAN_ARMV6M)
#error "span_test checks the ARMv6-M loop: build it for the Cortex-M0 (RGB565, 16-bit depth)"
#endif

namespace {

using qr::raster::kDepthStep;

uint32_t g_state = 0x9E3779B9u;
uint32_t next() {  // xorshift32
    g_state ^= g_state << 13;
    g_state ^= g_state >> 17;
    g_state ^= g_state << 5;
    return g_state;
}

constexpr int kMaxSpan = 64;
constexpr int32_t kColourOffset = 2 * 2 * kMaxSpan;  // the colour row after the depth row, in bytes
uint16_t g_a[4 * kMaxSpan], g_b[4 * kMaxSpan];        // depth row, colour row (twice, for alignment)

// run_spans' loop for one span (traverse.h), with its store; counts the
// shaded pixels' levels below 0 and above 255 per channel.
uint32_t reference(uint16_t* depth, int n, uint32_t z, uint32_t dz, const uint32_t c0[3], const uint32_t dc[3],
                   uint32_t low[3], uint32_t high[3]) {
    uint32_t hidden = 0, c[3] = {c0[0], c0[1], c0[2]};
    for (int i = 0; i < n; ++i) {
        const uint32_t zz = z >> kDepthStep;
        if (zz < depth[i]) {
            depth[i] = static_cast<uint16_t>(zz);
            const int32_t rgb[3] = {static_cast<int32_t>(c[0]) >> 16, static_cast<int32_t>(c[1]) >> 16,
                                    static_cast<int32_t>(c[2]) >> 16};
            for (int k = 0; k < 3; ++k) low[k] += rgb[k] < 0, high[k] += rgb[k] > 255;
            depth[i + kColourOffset / 2] = qr::raster::store(rgb, 0, 0);
        } else {
            ++hidden;
        }
        z += dz;
        for (int k = 0; k < 3; ++k) c[k] += dc[k];
    }
    return hidden;
}

// A level's Q16 value: mostly in range, often past either end.
uint32_t level() {
    const uint32_t r = next();
    const int32_t v = static_cast<int32_t>(r % (400u << 16)) - (72 << 16);  // [-72, 328) levels
    return static_cast<uint32_t>((r >> 28) == 0 ? static_cast<int32_t>(next()) : v);  // 1 in 16: any int32
}
uint32_t step() {
    const uint32_t r = next();
    return (r & 3) == 0 ? 0 : static_cast<uint32_t>(static_cast<int32_t>(next() % (24u << 16)) - (12 << 16));
}

}  // namespace

int main() {
    constexpr int kSpans = 4000;
    uint32_t pixels = 0, hidden = 0, low[3] = {0, 0, 0}, high[3] = {0, 0, 0}, mismatches = 0;
    for (int s = 0; s < kSpans; ++s) {
        const int n = 1 + static_cast<int>(next() % kMaxSpan);
        for (int i = 0; i < 4 * kMaxSpan; ++i) g_a[i] = g_b[i] = static_cast<uint16_t>(next());
        const uint32_t z = next(), dz = (next() & 1) ? next() >> 12 : 0u - (next() >> 12);
        const uint32_t c[3] = {level(), level(), level()}, dc[3] = {step(), step(), step()};
        const uint32_t want = reference(g_a, n, z, dz, c, dc, low, high);
        qr::raster::LevelSteps k{dz, {dc[0], dc[1], dc[2]}, kColourOffset, 0, qr::kRgb565Tables.to6};
        qr::raster::level_span(&k, g_b, g_b + n - 1, z, c[0], c[1], c[2]);
        bool same = k.hidden == want;
        for (int i = 0; i < 4 * kMaxSpan; ++i) same = same && g_a[i] == g_b[i];
        mismatches += same ? 0 : 1;
        pixels += static_cast<uint32_t>(n), hidden += want;
    }
    bool clamps = true;
    for (int ch = 0; ch < 3; ++ch) clamps = clamps && low[ch] > 0 && high[ch] > 0;
    Text t;
    t << "level_span: " << kSpans << " spans, " << pixels << " pixels, " << hidden << " hidden; shaded below 0 "
      << low[0] << "/" << low[1] << "/" << low[2] << ", above 255 " << high[0] << "/" << high[1] << "/" << high[2]
      << (mismatches == 0 && clamps ? ": all equal\n" : ": ");
    if (mismatches) t << mismatches << " spans differ\n";
    else if (!clamps) t << "a clamp was not reached\n";
    semihost::write0(t.c_str());
    semihost::exit(mismatches == 0 && clamps ? 0 : 1);
}
