// What a vertex/fragment program pair looks like to the pipeline, in the
// shape of the seed's GLSL VP/FP. A shader is a struct with
//
//   static constexpr int kVaryings;        // int32 outputs of the vertex program
//   static constexpr int kDirectionGroups; // leading vec3 groups the fragment re-normalises
//   static void vertex(const Uniforms&, const VertexIn&, int32_t varying[]);
//   static void fragment(const Uniforms&, const int32_t varying[], qc16_t rgb[3]);
//
// Varyings are interpolated perspective-correctly by the rasterizer. A
// direction group may be scaled per triangle by a power of two (the pipeline
// keeps it near 2^20 for precision), which is harmless because the fragment
// program normalises it; other varyings keep their value (colours, Q16).
#pragma once
#include <stdint.h>

#include "qraster/fixmath.h"
#include "qraster/q.h"
#include "qraster/scene.h"

namespace qr {

constexpr int kMaxVaryings = 9;

// The uniforms of the seed: posLum and the camera origin, both expressed in
// the object frame by the pipeline every frame (seed 2.1.2 and 2.2).
struct Uniforms {
    Vec3i light_in_object;  // LU
    Vec3i eye_in_object;    // LU
    const FixedMaterial* material;
};

struct VertexIn {
    Vec3i position;  // MU, object frame
    Vec3s normal;    // Q1.14
};

// The vertex position in LU, the unit of the light and eye uniforms.
inline Vec3i position_lu(const VertexIn& in) {
    return {rshift_round(in.position.x, kMeshFineBits), rshift_round(in.position.y, kMeshFineBits),
            rshift_round(in.position.z, kMeshFineBits)};
}

}  // namespace qr
