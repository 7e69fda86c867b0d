#define QR_PIXEL_FORMAT QR_FMT_RGB565
#define SIMULATE_NAME simulate_rgb565
#define SIMULATE_STORE                                                   \
    f.format = PixelFormat::rgb565;                                      \
    f.rgb565.assign(color.begin(), color.end());                         \
    for (size_t i = 0; i < n; ++i) {                                     \
        const uint16_t p = color[i];                                     \
        f.rgb888[3 * i + 0] = static_cast<uint8_t>(((p >> 11) * 255 + 15) / 31); \
        f.rgb888[3 * i + 1] = static_cast<uint8_t>((((p >> 5) & 63) * 255 + 31) / 63); \
        f.rgb888[3 * i + 2] = static_cast<uint8_t>(((p & 31) * 255 + 15) / 31); \
    }
#include "simulate_impl.h"
