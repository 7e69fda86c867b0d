// What a frame's strips share (pipeline.h: begin_frame, render_rows), kept
// at the start of the caller's workspace: the vertex stage's view, the
// shaders' uniforms, the object-space back-face test and, per cluster of
// triangles (scene.h), the rows its bounding sphere can cover. The vertex
// records follow it (workspace.h).
#pragma once
#include <stdint.h>

#include "qraster/pipeline.h"
#include "shaders_cpp/shader.h"
#include "vertex.h"

namespace qr {

// The back-face test in the object frame (FixedScene::faces), before any
// vertex of the triangle is projected: n . (eye - p0) with the eye scaled to
// 15 bits. The screen-space test (setup.h) stays the rule for what is drawn;
// this one only skips triangles that face away by more than the rounding of
// n, the eye and the offset (2^15 + R) plus 1/256 of the distance R (about
// 0.2 degrees), which no projection and snapping can turn to the front.
struct FaceTest {
    int32_t e[3];
    int shift;
    int32_t margin;

    FaceTest() = default;
    FaceTest(const FixedMesh& s, Vec3i eye_lu) {
        uint32_t m = 0;
        const int32_t c[3] = {eye_lu.x, eye_lu.y, eye_lu.z};
        for (int k = 0; k < 3; ++k) m |= static_cast<uint32_t>(c[k] < 0 ? -static_cast<int64_t>(c[k]) : c[k]);
        const int len = m ? 32 - clz32(m) : 0;
        shift = len > 15 ? len - 15 : 0;
        for (int k = 0; k < 3; ++k) e[k] = c[k] >> shift;
        // R: the largest |eye - p| over the mesh (its bounding sphere), scaled.
        const int64_t dx = eye_lu.x - (s.bound_centre.x >> kMeshFineBits), dy = eye_lu.y - (s.bound_centre.y >> kMeshFineBits),
                      dz = eye_lu.z - (s.bound_centre.z >> kMeshFineBits);
        const int64_t ad = (dx < 0 ? -dx : dx) + (dy < 0 ? -dy : dy) + (dz < 0 ? -dz : dz);  // >= |eye - centre|
        const int64_t r = ((ad + (s.bound_radius >> kMeshFineBits) + 2) >> shift) + 2;
        margin = static_cast<int32_t>((int64_t{1} << 15) + r * 65);
    }
    bool back(const FacePlane& f) const {
        return f.n[0] * e[0] + f.n[1] * e[1] + f.n[2] * e[2] - (f.d >> shift) < -margin;
    }
};

// One object's part of the frame state: its view (object to camera), its
// uniforms (the light and the eye in its frame, its material) and its
// back-face test.
struct ObjectState {
    vertex::View view;
    Uniforms u;
    FaceTest faces;
    uint16_t first_row_entry;  // its clusters' entries in rows()
    uint16_t clusters;         // its clusters, or 1 for an object without
};

struct FrameState {
    uint32_t magic;  // kFrameReady once begin_frame has filled it
    Shading shading;
    uint8_t objects;        // the scene's mesh_count
    bool triangle_rows;     // the workspace holds the triangles' rows (RecordArea), begun unknown
    uint8_t kept_next;      // the next entry of the kept triangles' ring (kept.h: at most 256)
    uint16_t row_entries;   // entries of rows(): every object's clusters (1 for an object without)
    int16_t width, height;  // of the frame
    // Followed by ObjectState object(k) for each object, then int16_t
    // rows[2 * row_entries]: the first and last pixel row each cluster's
    // bounding sphere can reach (first > last: none), in [0, height];
    // kFacingAway set in the first when every face of the cluster looks
    // away from the eye; kRowsKept below.
    ObjectState& object(int k) {
        return reinterpret_cast<ObjectState*>(reinterpret_cast<uint8_t*>(this) + header_bytes())[k];
    }
    int16_t* rows() {
        return reinterpret_cast<int16_t*>(reinterpret_cast<uint8_t*>(this) + header_bytes() + objects_bytes(objects));
    }
    static constexpr uint32_t header_bytes() { return (sizeof(FrameState) + 7u) & ~7u; }
    static constexpr uint32_t objects_bytes(uint32_t n) { return (n * static_cast<uint32_t>(sizeof(ObjectState)) + 7u) & ~7u; }
};
// kRowsKept, set in the first once a strip has looked at every triangle of
// the cluster and kept their rows (RecordArea::triangle_rows).
constexpr int16_t kFacingAway = 0x4000, kRowsKept = 0x2000, kRowMask = 0x1FFF;
static_assert(kMaxTargetSize <= kRowMask, "a row fits below the flags");
// A triangle's rows (RecordArea::triangle_rows) before a strip has looked at
// it, and once one found that no strip draws it: a strip of rows [lo, hi)
// skips a triangle with last < lo or first >= hi.
constexpr int16_t kRowsUnknown[2] = {INT16_MIN, INT16_MAX}, kRowsNone[2] = {INT16_MAX, INT16_MIN};
constexpr uint32_t kFrameReady = 0x51524652u;  // "QRFR"

// Bytes of the frame state for `objects` objects and `entries` cluster row
// entries, rounded up so the vertex records after it stay 8-byte aligned.
constexpr uint32_t frame_state_bytes(uint32_t objects, uint32_t entries) {
    return FrameState::header_bytes() + FrameState::objects_bytes(objects) + ((4u * entries + 7u) & ~7u);
}
inline uint32_t frame_state_bytes(const FixedScene& s) { return frame_state_bytes(s.mesh_count, row_entries(s)); }

// The pixel rows [first, last] the sphere (centre c in camera space, radius r,
// both CU) can cover on screen; first > last when it is wholly behind the
// near plane or above or below the screen. Per-frame code: 64-bit is fine.
void sphere_rows(const vertex::View& v, Vec3i c, int32_t r, int16_t out[2]);
// True when every face of the cluster looks away from the eye (MU, object frame).
bool facing_away(const Cluster& k, Vec3l eye);
// begin_frame; without cluster_rows every cluster gets every row (render's
// whole frame, where the sphere projections, two 64-bit divisions per
// cluster, would skip nothing).
bool start_frame(const FixedScene& scene, const SceneGraph& graph, Shading shading, int width, int height,
                 Workspace& work, bool cluster_rows);

}  // namespace qr
