// Clipping in camera space, before the perspective divide: a triangle that
// crosses the near plane (w = znear) or the guard band is cut, not dropped or
// warped. The new vertices are interpolated linearly in camera space, which
// is exact for positions and for every varying (they are affine in P).
#pragma once
#include <stdint.h>

#include "qraster/fixmath.h"

namespace qr {

constexpr int kClipMaxVaryings = 9;
constexpr int kClipPlanes = 5;                     // near, left, right, top, bottom
constexpr int kClipMaxVertices = 3 + kClipPlanes;  // each plane adds at most one vertex

struct ClipVertex {
    int32_t x, y, w;  // camera space, LU; w = -z (distance in front of the camera)
    int32_t varying[kClipMaxVaryings];
};

// The planes as d(v) = a*x + b*y + c*w >= 0, in 64 bits.
struct ClipPlanes {
    int64_t a[kClipPlanes], b[kClipPlanes], c[kClipPlanes];
};

uint32_t outcode(const ClipPlanes& planes, const ClipVertex& v);

// Clips the triangle (in[0..2]) against every plane in `mask`; writes the
// convex polygon to out and returns its vertex count (0 if nothing is left).
// Intersections are computed from the edge's endpoints in a canonical order,
// so two triangles sharing an edge get the same new vertex (no crack).
int clip_triangle(const ClipPlanes& planes, uint32_t mask, const ClipVertex in[3], int varyings,
                  ClipVertex out[kClipMaxVertices]);

}  // namespace qr
