// The seed's scene graph of frames (its Frame class): each frame has a parent
// and a rigid transform to it. A point or a direction is expressed from one
// frame in another by going up to the scene root and down again, which is how
// the light (given in the scene frame) and the camera origin (given in the
// camera frame) reach the object frame every frame (seed 2.1.2 and 2.2).
//
// Rotations are Q2.30; translations are int64 MU (|t| < 2^46), fine enough
// that a camera placed by the scene graph lands on the sub-pixel grid where
// the double reference puts it, and wide enough for a light 1e4 units away.
// All of this runs once per frame, so it uses 64-bit products freely.
#pragma once
#include <stdint.h>

#include "qraster/fixmath.h"
#include "qraster/q.h"

namespace qr {

struct Vec3l {  // int64 components, MU
    int64_t x, y, z;
};

struct Rot {
    q30_t m[3][3];  // row-major; p' = m * p
};

// p_parent = rotation * p + translation
struct RigidTransform {
    Rot rotation;
    Vec3l translation;  // MU
};

RigidTransform identity_transform();
RigidTransform compose(const RigidTransform& outer, const RigidTransform& inner);  // outer after inner
RigidTransform inverse(const RigidTransform& t);
Vec3l apply_point(const RigidTransform& t, Vec3l p);      // MU -> MU, |p| < 2^46
Vec3l apply_direction(const RigidTransform& t, Vec3l d);  // rotation only

struct Frame {
    const Frame* parent;  // nullptr = the scene frame itself (the root)
    RigidTransform to_parent;

    RigidTransform to_scene() const;  // p_scene = to_scene() * p
};

// The transform that takes coordinates in `from` to coordinates in `to`.
RigidTransform frame_to_frame(const Frame& from, const Frame& to);
inline Vec3l express_point(const Frame& from, const Frame& to, Vec3l p) {
    return apply_point(frame_to_frame(from, to), p);
}

}  // namespace qr
