#define QR_PIXEL_FORMAT QR_FMT_GRAY4
#define SIMULATE_NAME simulate_gray4
#define SIMULATE_STORE                                                    \
    f.format = PixelFormat::gray4;                                        \
    f.gray4.assign(color.begin(), color.end());                           \
    for (size_t i = 0; i < n; ++i)                                        \
        f.rgb888[3 * i + 0] = f.rgb888[3 * i + 1] = f.rgb888[3 * i + 2] = \
            static_cast<uint8_t>(color[i] * 17);
#include "simulate_impl.h"
