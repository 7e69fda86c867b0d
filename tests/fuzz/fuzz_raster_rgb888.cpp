#define QR_PIXEL_FORMAT QR_FMT_RGB888
#define FUZZ_RENDER_NAME render_rgb888
#include "fuzz_raster_render.inc"
