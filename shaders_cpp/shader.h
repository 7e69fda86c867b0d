// What a vertex/fragment program pair looks like to the pipeline, in the
// shape of the seed's GLSL VP/FP. A shader is a struct with
//
//   struct VertexData;   // what its vertex program leaves per vertex
//   static void vertex(const Uniforms&, const VertexIn&, VertexData&);
//   static constexpr int kAttributes;   // int32 values per vertex, affine in P
//   static void attributes(const Uniforms&, uint16_t index, const VertexData&, int32_t out[]);
//   static constexpr bool kLazyAttributes;  // optional: TriangleIn::attr left null for mesh corners
//   struct Triangle { int setup(const Uniforms&, const TriangleIn&, Corners&); };
//       // per triangle: the varyings' values at the three corners (in the
//       // units the fragment program steps them in) and which fragment
//       // program (variant) draws the triangle
//   static constexpr int stats_slot(int v);  // the RenderStats::variant entry of variant v
//   template <int V> struct Frag;   // the fragment programs, V < kVariants:
//       static constexpr int kVaryings; struct Const;
//       static void shade(const Uniforms&, const Const&, const uint32_t v[], int32_t rgb[3]);
//
// The rasterizer interpolates the varyings (affine in screen space; a shader
// that needs perspective correction asks for it by weighting its corner
// values with TriangleIn::weight) and steps them by one add per pixel.
// Variants let a shader model only what a triangle needs (a colour without
// perspective correction where that is exact enough, a surface that cannot
// hold a highlight), each with its error bound stated where it is chosen.
#pragma once
#include <stdint.h>

#include "qraster/fixmath.h"
#include "qraster/q.h"
#include "qraster/scene.h"

namespace qr {

constexpr int kMaxVaryings = 11;

// The seed's material in 8-bit levels, per frame, so that each term is one
// 32x32->32 product: a colour in Q16 levels is
//   ambient + (diffuse * N.L_q14) >> diffuse_shift + (specular * x^s_q16) >> specular_shift
// with every factor below 2^15 (lighting.h, material_levels).
struct MaterialLevels {
    int32_t ambient[3];   // LC Ka Ca * 255 in Q16 levels, plus half a level (the store truncates)
    int32_t diffuse[3];   // LC Kd Cd * 255 in Q16 levels, times 2^(diffuse_shift - 14)
    int32_t specular[3];  // LC Ks Cs * 255 in Q16 levels, times 2^(specular_shift - 16)
    int diffuse_shift, specular_shift;
    const PowTable* pow;
    int32_t pow_end_d_q14;  // |d| = sqrt(2 u) where the pow table ends (x^s is 0 beyond), Q14
    int32_t spec_end_d_q14;  // min(pow_end_d_q14, 23171): a |component| of d this large gives spec 0 (phong_light)
    bool specular_behind;   // FixedMaterial::specular_behind
};

// The uniforms of the seed: posLum and the camera origin, both expressed in
// the object frame by the pipeline every frame (seed 2.1.2 and 2.2).
// How far a vector from the light (or the eye) to the mesh can turn across
// one triangle, per frame: L = posLum - P scaled by 2^-shift so every
// vertex's fits 15 bits, and eps = (the mesh's longest edge) / (the shortest
// distance from the light to the mesh's bounding sphere), a bound on the
// chord between the unit vectors at two corners of a triangle.
struct VectorField {
    int shift;
    uint32_t eps_q14;  // eps as Q14, saturated (2^14 and above: no bound)
};
VectorField vector_field(const FixedMesh& s, Vec3i from_lu);

struct Uniforms {
    Vec3i light_in_object;  // LU
    Vec3i eye_in_object;    // LU
    MaterialLevels material;
    const FixedMesh* mesh;  // the object being drawn
    VectorField light_field, eye_field;
};

struct VertexIn {
    Vec3i position;  // MU, object frame
    Vec3s normal;    // Q1.14
};

// The vertex position in LU, the unit of the light and eye uniforms.
inline Vec3i position_lu(Vec3i p) {
    return {rshift_round(p.x, kMeshFineBits), rshift_round(p.y, kMeshFineBits), rshift_round(p.z, kMeshFineBits)};
}

constexpr int kMaxAttributes = 9;

// A triangle as the shader's setup sees it, in the rasterizer's (positive)
// winding: each corner's attributes (what the shader's `attributes` gave for
// a mesh vertex, or the clipper's interpolation of them) and its depth.
struct TriangleIn {
    // Null for a mesh corner when the shader has kLazyAttributes (it calls
    // its own attributes from index[k] where a program needs them).
    const int32_t* attr[3];
    uint16_t index[3];  // the corners' mesh vertices (mesh corners only)
    int32_t w[3];     // camera-space depth, CU
    uint32_t rw[3];   // 1/w = rw 2^-rw_shift (mantissa in [2^31, 2^32))
    int rw_shift[3];
    bool clipped;     // made by the clipper (its corners are not mesh vertices)
    const int32_t* data[3];   // the corners' vertex data (mesh corners only), as int32 words
    const FacePlane* face;    // the mesh triangle's plane and normal spread, or nullptr
};

// The varyings' values at the three corners: v[k] points at buf[k], or at
// the corner's attributes when the fragment program steps those unchanged.
struct Corners {
    const int32_t* v[3];
    int32_t buf[3][kMaxVaryings];
};

// w_a / w_b as Q14 (saturated to [0, 2^30)); r_k = w_0 / w_k is the weight
// that makes an affine interpolation of r_k a_k have the direction of the
// perspective-correct one.
inline int32_t weight_q14(const TriangleIn& t, int b, int a) {
    if (a == b) return 1 << 14;
    const uint32_t w0 = static_cast<uint32_t>(t.w[a]);
    const int up = clz32(w0);
    const uint32_t p = umul_hi(w0 << up, t.rw[b]);  // r 2^(shift + up - 32)
    const int e = t.rw_shift[b] + up - 46;          // r_q14 = p 2^-e
    if (e >= 32) return 0;
    if (e >= 0) return static_cast<int32_t>((p >> e) < (1u << 30) ? p >> e : (1u << 30) - 1);
    if (e <= -30 || p >= (1u << (30 + e))) return (1 << 30) - 1;
    return static_cast<int32_t>(p << -e);
}
inline int32_t weight_q14(const TriangleIn& t, int k) { return weight_q14(t, k, 0); }

// The frame's scale and turn bound for vectors from `from` (LU) to the mesh.
inline VectorField vector_field(const FixedMesh& s, Vec3i from) {
    const int64_t c[3] = {s.bound_centre.x >> kMeshFineBits, s.bound_centre.y >> kMeshFineBits, s.bound_centre.z >> kMeshFineBits};
    const int64_t r = (s.bound_radius >> kMeshFineBits) + 2;
    const int64_t d[3] = {from.x - c[0], from.y - c[1], from.z - c[2]};
    uint64_t hi = 0, d2 = 0;
    for (int k = 0; k < 3; ++k) {
        const uint64_t a = static_cast<uint64_t>(d[k] < 0 ? -d[k] : d[k]);
        hi = a + static_cast<uint64_t>(r) > hi ? a + static_cast<uint64_t>(r) : hi;  // >= every |component| of from - P
        d2 += a * a;
    }
    VectorField f;
    const int len = hi ? 64 - clz64(hi) : 0;
    f.shift = len > 15 ? len - 15 : 0;
    // |from - centre| (once a frame), less the radius: the nearest the mesh gets.
    const int64_t nearest = static_cast<int64_t>(isqrt64(d2)) - r;
    const int64_t eps = nearest > 0 ? ((static_cast<int64_t>(s.max_edge) << 14) + nearest - 1) / nearest : (1 << 14);
    f.eps_q14 = static_cast<uint32_t>(eps > (1 << 14) ? (1 << 14) : eps);
    return f;
}

}  // namespace qr
