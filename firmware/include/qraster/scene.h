// The fixed-point scene the core renders: produced once on the host from the
// glTF scene (host/convert.cpp) and, on a device, stored as const data in
// flash (tools/scene_to_c). Nothing here is allocated at run time.
#pragma once
#include <stdint.h>

#include "qraster/config.h"
#include "qraster/fixmath.h"
#include "qraster/frame.h"
#include "qraster/pow_table.h"
#include "qraster/q.h"

namespace qr {

// The limits of this build (config.h: QR_MAX_OBJECTS, QR_MAX_FRAMES).
constexpr int kMaxFrames = QR_MAX_FRAMES;
static_assert(kMaxFrames >= 2 && kMaxFrames <= 32767, "QR_MAX_FRAMES: frame indices are int16");

// The seed's material with the light colour folded in: each term of
// I = LC*(Ka*Ca + Kd*Cd*max(N.L,0) + Ks*Cs*max(R.V,0)^s) is one constant per
// channel, so the shaders do one multiply per term and channel.
struct FixedMaterial {
    qc16_t ambient[3];   // LC * Ka * Ca
    qc16_t diffuse[3];   // LC * Kd * Cd
    qc16_t specular[3];  // LC * Ks * Cs
    PowTable pow;        // x^s, s = shininess
    // 0: a light behind the surface (N.L <= 0) lights no specular (the
    // default); 1: the seed's Ks Cs max(R.V, 0)^s whatever N.L.
    uint8_t specular_behind;
};

// A triangle's plane in the object frame, for the back-face test before any
// vertex is projected (pipeline.cpp): n . eye - d < 0 when the eye is behind
// it. Made by the host (convert.cpp) from the mesh, once.
struct FacePlane {
    int16_t n[3];           // unit normal of the counter-clockwise face, Q1.14 (0: degenerate)
    uint16_t normal_chord;  // the largest |N_i - N_j| of its vertex normals, Q1.14, rounded up
    int32_t d;              // n . position_lu(p0), LU * 2^14
};

// A run of nearby triangles (host/clusters.cpp): a strip of rows skips the
// whole run when its bounding sphere projects outside the strip.
// The run also skips every strip when the eye sees all of its faces from
// behind: every face normal lies within the cone about `axis` whose half
// angle has sine `cutoff` (plus a margin), so from any point of the sphere
// a.(p - eye) >= cutoff |p - eye| means every face looks away.
struct Cluster {
    uint32_t first;    // triangles [first, first + count)
    uint32_t count;
    Vec3i centre;      // MU, object frame
    int32_t radius;    // MU, rounded up
    int16_t axis[3];   // Q1.14 unit
    uint16_t cutoff;   // Q1.14, rounded up; >= 2^14: never facing away whole
};

struct FrameInit {
    int16_t parent;  // index into FixedScene::frames, -1 = the scene root
    RigidTransform to_parent;
};

constexpr int kMaxMeshes = QR_MAX_OBJECTS;
static_assert(kMaxMeshes >= 1 && kMaxMeshes <= 255, "QR_MAX_OBJECTS: FixedScene::mesh_count is uint8");

// One object of the scene: a mesh node's triangles, its material and its
// frame. Every object is drawn into the same frame and depth buffer.
struct FixedMesh {
    uint16_t vertex_count;
    uint32_t triangle_count;
    const Vec3i* positions;     // MU, this object's frame
    const Vec3s* normals;       // Q1.14 unit
    const uint16_t* indices;    // 3 per triangle, counter-clockwise = front
    const FacePlane* faces;     // one per triangle, or nullptr (then every back face is found on screen)
    const Cluster* clusters;    // the triangles in runs, or nullptr (then one run of all of them)
    uint16_t cluster_count;
    FixedMaterial material;
    // Bounding sphere in this object's frame: culling, outcodes, and with
    // the other objects' the frame's depth range.
    Vec3i bound_centre;    // MU
    int32_t bound_radius;  // MU
    int32_t max_edge;      // LU, the longest edge of any triangle, rounded up
    int16_t frame;         // its node in FixedScene::frames
    uint32_t first_record; // its vertices' records follow the earlier objects' (the sum of their vertex counts)
};

struct FixedScene {
    int8_t length_frac;  // 1 LU = 2^-length_frac scene units (informative: the core never needs it)
    const FixedMesh* meshes;  // mesh_count objects, drawn in this order
    uint8_t mesh_count;       // 1..kMaxMeshes
    uint32_t vertex_count;    // of all objects (their records are numbered together)
    uint32_t triangle_count;  // of all objects
    // Perspective camera: looks down -Z of its frame, +Y up.
    uint32_t inv_tan_half_fov_q16;  // 1 / tan(yfov / 2), Q16
    int32_t znear;                  // CU, > 0
    uint16_t frame_count;  // 1..kMaxFrames
    int16_t camera_frame, light_frame;
    FrameInit frames[kMaxFrames];
};

// The live scene graph: the frames of a FixedScene, whose transforms the
// application may change between frames (move the bunny, move the light).
struct SceneGraph {
    Frame frame[kMaxFrames];
    uint16_t count;
};

void init_scene_graph(const FixedScene& scene, SceneGraph* graph);

// The entries of the frame state's cluster rows (firmware/src/frame_state.h)
// of an object: its clusters, or one for an object without a cluster array;
// of a scene: every object's (the converter refuses more than 65535).
inline uint16_t row_entries(const FixedMesh& m) { return m.clusters ? m.cluster_count : 1; }
inline uint32_t row_entries(const FixedScene& s) {
    uint32_t n = 0;
    for (uint8_t k = 0; k < s.mesh_count; ++k) n += row_entries(s.meshes[k]);
    return n;
}

}  // namespace qr
