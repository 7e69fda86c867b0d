// Compile-time switches of the integer core. Every point of the
// speed-against-error sweep (tools/report) is this same code built with other
// values; the defaults are the configuration the project ships and measures.
#pragma once

// Framebuffer format: QR_FMT_RGB565 (what the SPI panels take), QR_FMT_RGB888
// (for analysis) or QR_FMT_GRAY4 (16 grey levels, the SSD0323 OLED).
#define QR_FMT_RGB565 1
#define QR_FMT_RGB888 2
#define QR_FMT_GRAY4 3
#ifndef QR_PIXEL_FORMAT
#define QR_PIXEL_FORMAT QR_FMT_RGB565
#endif

// Sub-pixel bits of snapped screen coordinates. 8 (as GPUs do) keeps the
// position error below 1/512 pixel, so a steep s = 100 highlight moves by less
// than a tenth of a level; the edge functions widen to 64 bits only for
// triangles too large for 32 bits (see raster.h).
#ifndef QR_SUBPIXEL_BITS
#define QR_SUBPIXEL_BITS 8
#endif

// Depth buffer bits: 16 or 24. Depth is 1/w mapped per frame onto the mesh's
// bounding-sphere depth range, so 16 bits are spent only where the mesh is.
#ifndef QR_DEPTH_BITS
#define QR_DEPTH_BITS 16
#endif

// Fraction bits of unit vectors in the fragment program (N, L, V, R). 30 uses
// 32x32->64 products; 14 keeps every product inside 32 bits.
#ifndef QR_UNIT_FRAC
#define QR_UNIT_FRAC 30
#endif

// Reciprocal square root: index bits of the seed table and Newton steps.
#ifndef QR_RSQRT_TABLE_BITS
#define QR_RSQRT_TABLE_BITS 8
#endif
#ifndef QR_RSQRT_NEWTON
#define QR_RSQRT_NEWTON 2
#endif

// Specular power: 0 = table indexed by 1 - x with linear interpolation (the
// default), 1 = table without interpolation (nearest entry), 2 = repeated
// squaring (exact for integer s, no table).
#ifndef QR_POW_METHOD
#define QR_POW_METHOD 0
#endif
