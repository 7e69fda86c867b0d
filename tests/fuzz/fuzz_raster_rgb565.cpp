#define QR_PIXEL_FORMAT QR_FMT_RGB565
#define FUZZ_RENDER_NAME render_rgb565
#include "fuzz_raster_render.inc"
