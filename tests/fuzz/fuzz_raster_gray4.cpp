#define QR_PIXEL_FORMAT QR_FMT_GRAY4
#define FUZZ_RENDER_NAME render_gray4
#include "fuzz_raster_render.inc"
