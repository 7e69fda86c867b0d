// The render entry point: one frame of a FixedScene through a shader, into a
// Target. Stages: per-frame uniforms from the scene graph (frame.h); the
// vertex stage (with a cache of transformed vertices in caller-owned memory);
// near-plane and guard-band clipping (clip.h); triangle setup and
// rasterization with perspective-correct varyings (raster.h).
#pragma once
#include <stdint.h>

#include "qraster/fixmath.h"
#include "qraster/framebuffer.h"
#include "qraster/scene.h"

namespace qr {

enum class Shading : uint8_t { diffuse, gouraud, phong };

constexpr int kMaxTargetSize = 2048;  // width and height (raster.h's coordinate range)
constexpr int kGuardBand = 1024;      // pixels beyond each screen edge before clipping

struct RenderStats {
    uint32_t triangles;         // input triangles
    uint32_t clipped;           // triangles that needed clipping (near plane or guard band)
    uint32_t rasterized;        // (sub-)triangles set up, front-facing and non-degenerate
    uint32_t culled;            // back-facing or zero-area (sub-)triangles
    uint32_t fragments;         // pixel centres inside a triangle
    uint32_t shaded;            // fragments that passed the depth test
    uint32_t newton_steps[4];   // rasterized triangles by perspective steps: 0 (affine), 1, 2, >= 3
};

// Profiling hook: the firmware defines QR_PROFILE(stage) to read a counter.
enum Stage { kStageFrame = 0, kStageVertex = 1, kStageSetup = 2, kStagePixel = 3 };
#ifndef QR_PROFILE
#define QR_PROFILE(stage) ((void)0)
#endif

// Caller-owned memory for transformed vertices. With at least vertex_count
// entries every vertex is transformed once per frame; fewer entries make it a
// direct-mapped cache (small-RAM devices), with identical output.
struct VertexCacheEntry {
    uint16_t index;
    uint8_t valid;
    uint8_t outcode;    // clip planes the vertex is outside of
    int32_t x, y;       // screen, Q.kSubpixelBits (when outcode == 0)
    uint32_t depth;     // depth << (32 - QR_DEPTH_BITS) (when outcode == 0)
    int32_t cx, cy, w;  // camera space, CU
    Recip rw;           // 1 / w (when outcode == 0)
    int32_t varying[9];
};
struct Workspace {
    VertexCacheEntry* entries;
    uint16_t capacity;
};

inline namespace QR_FORMAT_NAMESPACE {
// Renders one frame. The target is not cleared (see clear_target). Returns
// false, drawing nothing, if the target size is outside [1, kMaxTargetSize].
bool render(const FixedScene& scene, const SceneGraph& graph, Shading shading, Target& target, Workspace& work,
            RenderStats* stats);
}  // namespace QR_FORMAT_NAMESPACE

}  // namespace qr
