// The host scene (double) to the integer core's FixedScene, once per scene.
// The length scale is chosen from the scene's bounds so the mesh uses the
// whole int16 range; geometry the formats cannot hold is refused.
#pragma once
#include "qraster/config.h"
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "pow_table_gen.h"
#include "qraster/scene.h"
#include "scene.h"

namespace qr::host {

struct ConvertError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

// One object's arrays (a FixedMesh points into them).
struct ConvertedMesh {
    std::vector<Vec3i> positions;  // MU
    std::vector<Vec3s> normals;    // Q1.14
    std::vector<uint16_t> indices;
    std::vector<FacePlane> faces;
    std::vector<Cluster> clusters;
    PowTableData pow;
};

// Owns the arrays a FixedScene points into. Not copyable (the view points here).
struct ConvertedScene {
    // The arrays of the objects: objects of the same mesh and material (one
    // mesh instanced by several nodes) share theirs.
    std::vector<ConvertedMesh> meshes;
    std::vector<FixedMesh> fixed_meshes;  // one per object, in objects(scene) order
    std::vector<int> arrays_of;           // fixed_meshes[k] points into meshes[arrays_of[k]]
    FixedScene fixed{};
    std::vector<int> frame_of_node;  // host node index -> FixedScene frame index (-1 if not kept)
    int posed_frame = -1;            // the frame of posed_node(scene)

    ConvertedScene() = default;
    ConvertedScene(const ConvertedScene&) = delete;
    ConvertedScene& operator=(const ConvertedScene&) = delete;
};

// Throws ConvertError with one line naming the element and the limit.
// cluster_triangles: the most triangles a cluster holds (config.h's
// QR_CLUSTER_TRIANGLES; a strip build with a small vertex cache may want
// smaller ones: docs/firmware.md). The image does not depend on it.
std::unique_ptr<ConvertedScene> convert_scene(const Scene& scene, int cluster_triangles = QR_CLUSTER_TRIANGLES);

// A rigid transform (quaternion + translation in scene units) in the core's
// format, for updating a frame between renders.
RigidTransform to_fixed_transform(const glm::dquat& rotation, const glm::dvec3& translation, int length_frac);

// Colour sums must stay below this (Q16), the rasterizer's varying range.
constexpr double kColourLimit = 31.99;

}  // namespace qr::host
