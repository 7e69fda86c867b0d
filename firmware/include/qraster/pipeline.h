// The render entry point: one frame of a FixedScene through a shader, into a
// Target. The stages, one file each in firmware/src: the vertex stage
// (vertex.h: transform, outcode, projection), clipping (clip.h, rare),
// triangle setup (setup.h), traversal (traverse.h: spans, the pixel loop and
// the store), driven by pipeline.cpp; the per-frame uniforms come from the
// scene graph (frame.h).
#pragma once
#include <stdint.h>

#include "qraster/fixmath.h"
#include "qraster/framebuffer.h"
#include "qraster/scene.h"

namespace qr {

enum class Shading : uint8_t { diffuse, gouraud, phong };

constexpr int kMaxTargetSize = 2048;  // width and height (setup.h's coordinate range)
constexpr int kGuardBand = 1024;      // pixels beyond each screen edge before clipping

struct RenderStats {
    uint32_t triangles;   // input triangles
    uint32_t clipped;     // triangles that needed clipping (near plane or guard band)
    uint32_t rasterized;  // (sub-)triangles set up, front-facing and non-degenerate
    uint32_t culled;      // back-facing or zero-area (sub-)triangles, or an empty box
    uint32_t skipped;     // triangles of clusters whose sphere misses the target's rows (scene.h), or
                          // that an earlier strip found outside them (workspace_strip_bytes)
    uint32_t kept;        // of the rasterized, those drawn from an earlier strip's setup (workspace_strip_bytes)
    uint32_t fragments;   // pixel centres inside a triangle
    uint32_t shaded;      // fragments that passed the depth test
    uint32_t variant[4];  // rasterized triangles by the fragment program the shader chose (shaders_cpp)
};

// Profiling hook: the firmware defines QR_PROFILE(stage) to read a counter.
enum Stage { kStageFrame = 0, kStageVertex = 1, kStageSetup = 2, kStagePixel = 3 };
#ifndef QR_PROFILE
#define QR_PROFILE(stage) ((void)0)
#endif

// Caller-owned memory for a frame: the state its strips share (the view,
// the uniforms, the rows each cluster of triangles can reach), then the
// vertex stage's records (RAM the device keeps per vertex; the record's size
// depends on the mode). With room for every vertex each is transformed once
// per frame; less makes it a direct-mapped cache (small-RAM devices), with
// identical output.
struct Workspace {
    void* memory;    // 8-byte aligned
    uint32_t bytes;
};
// Bytes for the frame state and a record per vertex: every vertex transformed once per frame.
uint32_t workspace_bytes(const FixedScene& scene, Shading shading);
uint32_t workspace_bytes_all_modes(const FixedScene& scene);
// Bytes for the frame state and a direct-mapped cache of `slots` records (fewer than the vertices).
uint32_t workspace_cache_bytes(const FixedScene& scene, uint16_t slots, Shading shading);
// Bytes for a frame drawn in strips where RAM allows: workspace_bytes and,
// after the records, the pixel rows of each triangle (4 B a triangle) and
// room for QR_KEPT_TRIANGLES set-up triangles. The first strip that looks at
// a triangle keeps its rows (or that it faces away or lies outside the
// view); later strips skip it, unlooked at, unless it reaches their rows.
// A triangle set up across a strip border is kept for the next strip, which
// draws it without setting it up again. A workspace of at least this much
// turns both on.
uint32_t workspace_strip_bytes(const FixedScene& scene, Shading shading);
uint32_t workspace_strip_bytes_all_modes(const FixedScene& scene);

// Starts a frame of width x height: the per-frame state into the workspace,
// every vertex record emptied. False, changing nothing a strip could use, if
// the scene has no object or more than kMaxMeshes (config.h: QR_MAX_OBJECTS)
// or more than 65,535 clusters in all, if
// the size is outside [1, kMaxTargetSize] or the workspace holds less than
// the state and one record.
bool begin_frame(const FixedScene& scene, const SceneGraph& graph, Shading shading, int width, int height,
                 Workspace& work);

// The pixel stage (traverse.h: spans, the depth test, the fragment programs,
// the store) on a second core, e.g. the RP2040's other Cortex-M0+: render_rows
// puts each triangle it has set up into this ring, in caller memory shared by
// both cores, and the other core draws them in order (draw_queued); render_rows
// returns once all are drawn. The same pixels, bit for bit, as one core
// drawing them (tests/test_pixel_queue.cpp). The two cores share only the
// ring's entries and the target's pixels, which the pixel core alone writes.
struct PixelQueue {
    // A power of two. The Pico's gouraud frame of pose 0 took 5,347,191
    // cycles with 8, 5,309,059 with 16 and 5,287,498 with 32 when the pixel
    // core only drew (tools/pico/run.mjs, at 8dcbdfe).
    static constexpr uint32_t kSlots = 16;
    static constexpr uint32_t kSlotBytes = 672;  // the largest triangle with its setup's input (pipeline.cpp checks)
    uint32_t head;               // triangles put, by render_rows's core
    uint32_t tail;               // triangles drawn, by the pixel core
    uint32_t fragments, shaded;  // the pixel core's counts, taken by render_rows
    uint32_t variant[4];         // (RenderStats::variant: it does the shader's triangle setup too)
    // How a core waits for the other (a full ring, an empty one, the last
    // triangles of a strip): null, a WFE on Arm (every put and every drawn
    // triangle is a SEV) or nothing elsewhere; a host test gives a thread yield.
    void (*wait)();
    alignas(8) uint8_t slot[kSlots][kSlotBytes];
};
// Empties q for a start (both cores idle).
void reset_pixel_queue(PixelQueue& q);
// The pixel core's side: draws every triangle put and not yet drawn and
// returns how many; its loop is `for (;;) if (!draw_queued(q)) wait`.
uint32_t draw_queued(PixelQueue& q);

inline namespace QR_FORMAT_NAMESPACE {
// clear_target, by the core that runs draw_queued on q, before the triangles
// put after it (a strip's clear off the setting-up core's path; the target
// must stay until the render_rows after it returns). Without QR_PIXEL_QUEUE
// it clears here.
void clear_target(Target& t, pixel_t background, PixelQueue& q);
// render_rows with the pixel stage on the core that runs draw_queued on q
// (in builds with QR_PIXEL_QUEUE, firmware/CMakeLists.txt; without it, or
// with a null q, render_rows draws every pixel itself).
bool render_rows(const FixedScene& scene, Target& target, Workspace& work, RenderStats* stats, PixelQueue* q);
// Draws the rows the target holds (its strip, or the whole frame) of the
// frame begin_frame started in `work`; strips may come in any order, and
// together give the whole frame's pixels bit for bit. The target is not
// cleared (see clear_target). False, drawing nothing, without a started
// frame of the target's size. The stats count this call's work.
bool render_rows(const FixedScene& scene, Target& target, Workspace& work, RenderStats* stats);
// One whole frame: begin_frame, then render_rows of the target.
bool render(const FixedScene& scene, const SceneGraph& graph, Shading shading, Target& target, Workspace& work,
            RenderStats* stats);
}  // namespace QR_FORMAT_NAMESPACE

}  // namespace qr
