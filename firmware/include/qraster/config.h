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

// Colours of the per-vertex modes are interpolated without perspective
// correction on a triangle whose bound on the difference (its corner colours'
// spread times the spread of its 1/w, shaders_cpp/vertex_colour.h) is within
// this many thousandths of an 8-bit level; the others get the
// perspective-correct N / D form. 0: perspective everywhere.
#ifndef QR_AFFINE_COLOUR_MILLI
#define QR_AFFINE_COLOUR_MILLI 250
#endif

// phong's fragment programs (shaders_cpp/phong.h): 1 (the default) picks
// per triangle the fast program where its error bound holds, and the exact
// one (every vector normalised per fragment by normalize_q14) elsewhere; 0:
// the exact program everywhere, to measure what the fast one saves.
#ifndef QR_PHONG_FAST
#define QR_PHONG_FAST 1
#endif
// 1 (the default): triangles that provably hold no highlight, or face away
// from the light, get the programs without the specular term (or a flat
// ambient colour); 0: every triangle gets the full program.
#ifndef QR_PHONG_UNLIT
#define QR_PHONG_UNLIT 1
#endif
// Not the seed's model, for comparison only: 1 normalises L and V per vertex
// and interpolates the unit vectors without re-normalising them per
// fragment (what many real-time renderers do); 0 (the default) is the seed's
// per-fragment re-normalisation (seed 2.3).
#ifndef QR_PHONG_LV_PER_VERTEX
#define QR_PHONG_LV_PER_VERTEX 0
#endif

// Triangles per cluster (host/clusters.cpp, the runs a strip of rows skips
// whole when their bounding sphere misses it; the image does not depend on
// it). Measured on the 240x240 bunny, pose 0, diffuse / gouraud / phong, M3
// (mcu-profile of the mps2 builds at aab6382): the whole frame 3.120 /
// 3.276 / 5.507 M instructions with 8, 3.074 / 3.230 / 5.461 M with 16,
// 3.054 / 3.210 / 5.440 M with 32, 3.045 / 3.201 / 5.432 M with 64; 8-row
// strips with every record 5.244 / 5.412 / 7.931, 5.104 / 5.272 / 7.794,
// 5.160 / 5.328 / 7.854, 5.291 / 5.460 / 7.990 M (M0 diffuse: 8.98, 8.50,
// 8.42, 8.52 M). 32: within 0.3 % of the best whole frame and of the best
// strips on the M0. The boards' scenes may choose their own
// (scene_to_c --cluster-triangles): the micro:bit's 16-record cache takes
// 16 (firmware/boards/cmake/board_defaults.cmake).
#ifndef QR_CLUSTER_TRIANGLES
#define QR_CLUSTER_TRIANGLES 32
#endif

// Triangles kept between strips (firmware/src/kept.h) where the workspace
// has room (workspace_strip_bytes): a power of two up to 256, each entry 320
// B (diffuse, gouraud) or 400 B (phong). 30 strips of 8 rows set up 896
// triangles again without them; 823 of those are drawn from an entry with
// 64 entries, 895 with 128 (test_strips). Pose 0, diffuse / gouraud / phong
// (mcu-profile of qraster_mps2_strips, render_strips with its clears and
// copies): M3 4.046 / 4.150 / 6.019 M with 64, 4.008 / 4.113 / 5.961 M with
// 128; M0 5.926 / 6.063 / 9.299 M and 5.869 / 6.008 / 9.209 M. (With 32, at
// an earlier commit, M3 4.550 / 4.633 / 6.740 M against 64's 4.167 / 4.249 /
// 6.107 M.) 128: what takes the strips with every record within 1.3x the
// whole frame on both cores (bench_mcu.sh), for 25 KB more than 64.
#ifndef QR_KEPT_TRIANGLES
#define QR_KEPT_TRIANGLES 128
#endif

// The pixel stage on a second core (pipeline.h: PixelQueue): 1 compiles
// render_rows' hand-off of set-up triangles into it. firmware/CMakeLists.txt
// turns it on (QR_PIXEL_QUEUE option) for the RP2040, whose second core
// draws (the Pico, full updates: gouraud 7.43 M -> 5.20 M cycles a frame,
// bench_mcu.sh), and the host (tests/test_pixel_queue.cpp). Off elsewhere:
// unused but compiled in, its test in the triangle path changed GCC's
// inlining there, mps2 M0 gouraud +42 k instructions a frame (mcu-profile).
#ifndef QR_PIXEL_QUEUE
#define QR_PIXEL_QUEUE 0
#endif

// Specular power: 0 = table indexed by 1 - x with linear interpolation (the
// default), 1 = table without interpolation (nearest entry), 2 = repeated
// squaring (exact for integer s, no table), 3 = table indexed by x itself,
// uniform over [0, 1], with linear interpolation: about the same step as
// method 0 for the same error bound, but it spans all of [0, 1] instead of
// the highlight's u < ln(1020) / s, so it is roughly s / 7 times larger.
#ifndef QR_POW_METHOD
#define QR_POW_METHOD 0
#endif
// Error bound of the generated pow table, in thousandths of an 8-bit level of
// a full-scale specular term (host/pow_table_gen.h's make_pow_table default):
// the generator picks the largest power-of-two step whose exhaustive error
// over every Q20 input stays within it, and methods 0 and 1 end their table
// where x^s falls below half the bound (at most a quarter level). Smaller
// bounds give larger tables. 100 (170 entries for s = 100): the sweep finds
// the phong image as close to the reference as with exact x^s (repeated
// squaring) within rounding luck, where 450 (72 entries) adds 21% to the mean
// error.
#ifndef QR_POW_TABLE_ERROR_MILLI
#define QR_POW_TABLE_ERROR_MILLI 100
#endif

// The most objects (FixedScene::meshes: mesh nodes, a mesh beyond 65,535
// vertices counting once per batch) and frames (FixedScene::frames: the
// objects' nodes and their parents, the camera's and the light's) of a scene.
// They size SceneGraph::frame[] and FixedScene::frames[] and bound the
// per-object frame state; no arithmetic depends on them, so host and device
// frames stay bit-exact whatever they are. Boards: 8 objects and 16 frames
// (every board's scene fits, and a SceneGraph of 16 frames is 1 KB of a
// device's stack). Builds that define QR_LARGE_SCENES (the host build:
// firmware/CMakeLists.txt, for qraster render/compare/animate/view, the
// reference and the tests): 255 objects, the most FixedScene::mesh_count and
// FrameState::objects (uint8) hold, so no per-object field widens and no
// board's frame state grows (public sample models need up to 77); 1024
// frames, four per object at the object limit (2CylinderEngine needs 83 for
// its 67 mesh nodes), 72 KB per SceneGraph on the host's stack. The host
// sizes the workspace per scene, so a large limit costs a small scene
// nothing. tools/scene_to_c's output refuses to compile, in one line, where
// the scene exceeds the limits of the build that compiles it.
#ifdef QR_LARGE_SCENES
#ifndef QR_MAX_OBJECTS
#define QR_MAX_OBJECTS 255
#endif
#ifndef QR_MAX_FRAMES
#define QR_MAX_FRAMES 1024
#endif
#endif
#ifndef QR_MAX_OBJECTS
#define QR_MAX_OBJECTS 8
#endif
#ifndef QR_MAX_FRAMES
#define QR_MAX_FRAMES 16
#endif
