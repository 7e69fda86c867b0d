#define QR_PIXEL_FORMAT QR_FMT_RGB888
#define SIMULATE_NAME simulate_rgb888
#define SIMULATE_STORE                         \
    f.format = PixelFormat::rgb888;            \
    for (size_t i = 0; i < n; ++i) {           \
        f.rgb888[3 * i + 0] = color[i].r;      \
        f.rgb888[3 * i + 1] = color[i].g;      \
        f.rgb888[3 * i + 2] = color[i].b;      \
    }
#include "simulate_impl.h"
