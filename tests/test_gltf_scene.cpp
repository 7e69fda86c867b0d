// load_gltf_scene on small glTF files written by the tests, and node_to_scene.
#include "gltf_builder.h"
#include "gltf_scene.h"
#include "scene.h"
#include "qraster/scene.h"
#include "test_dir.h"

#include <gtest/gtest.h>
#include <glm/gtc/matrix_inverse.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include <unistd.h>

namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;
using qr::host::Scene;

using namespace qr::test;

class GltfScene : public TestDir {
protected:
    GltfScene() : TestDir("qr_gltf_") {}
};

void expect_near(glm::dvec3 a, glm::dvec3 b, double tol = 1e-12) {
    EXPECT_NEAR(a.x, b.x, tol);
    EXPECT_NEAR(a.y, b.y, tol);
    EXPECT_NEAR(a.z, b.z, tol);
}

void expect_near(const glm::dmat4& a, const glm::dmat4& b) {
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r) EXPECT_NEAR(a[c][r], b[c][r], 1e-12) << "column " << c << " row " << r;
}

glm::dmat4 rigid(glm::dvec3 x, glm::dvec3 y, glm::dvec3 z, glm::dvec3 t) {
    return glm::dmat4(glm::dvec4(x, 0), glm::dvec4(y, 0), glm::dvec4(z, 0), glm::dvec4(t, 1));
}

const std::vector<glm::dvec3> kQuad = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};

template <class T>
void check_quad_with_indices(const fs::path& path, int component) {
    Gltf g;
    const int pos = g.vec3({0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0});
    g.mesh(json::array({primitive(pos, g.indices<T>({0, 1, 2, 0, 2, 3}, component))}));
    g.node({{"name", "quad"}, {"mesh", 0}});
    const Scene s = qr::host::load_gltf_scene(g.write(path));
    EXPECT_EQ(s.mesh.indices, (std::vector<uint32_t>{0, 1, 2, 0, 2, 3}));
    EXPECT_EQ(s.mesh.positions, kQuad);
    for (const auto& n : s.mesh.normals) expect_near(n, {0, 0, 1});
}

// ------------------------------------------------------------ valid files

TEST_F(GltfScene, UnsignedByteIndices) { check_quad_with_indices<uint8_t>(file("a.gltf"), kUByte); }
TEST_F(GltfScene, UnsignedShortIndices) { check_quad_with_indices<uint16_t>(file("a.gltf"), kUShort); }
TEST_F(GltfScene, UnsignedIntIndices) { check_quad_with_indices<uint32_t>(file("a.gltf"), kUInt); }

TEST_F(GltfScene, NonIndexedPrimitiveGetsSequentialIndices) {
    Gltf g;
    g.mesh(json::array({primitive(g.vec3({0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 0, 0, 1, 1, 0, 0, 1, 0}))}));
    g.node({{"name", "quad"}, {"mesh", 0}});
    const Scene s = qr::host::load_gltf_scene(g.write_embedded(file("a.gltf")));
    EXPECT_EQ(s.mesh.indices, (std::vector<uint32_t>{0, 1, 2, 3, 4, 5}));
}

TEST_F(GltfScene, PrimitivesAreMergedWithOffsetIndices) {
    Gltf g;
    const int a = g.vec3({0, 0, 0, 1, 0, 0, 0, 1, 0});
    const int b = g.vec3({5, 0, 0, 6, 0, 0, 5, 1, 0});
    const int idx = g.indices<uint8_t>({2, 0, 1}, kUByte);
    g.mesh(json::array({primitive(a, idx), primitive(b, idx)}));
    g.node({{"name", "two"}, {"mesh", 0}});
    const Scene s = qr::host::load_gltf_scene(g.write(file("a.gltf")));
    EXPECT_EQ(s.mesh.indices, (std::vector<uint32_t>{2, 0, 1, 5, 3, 4}));
    ASSERT_EQ(s.mesh.positions.size(), 6u);
    EXPECT_EQ(s.mesh.positions[3], glm::dvec3(5, 0, 0));
}

TEST_F(GltfScene, TriangleStripBecomesCounterClockwiseTriangles) {
    Gltf g;
    const int pos = g.vec3({0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0, 0, 2, 0});
    g.mesh(json::array({primitive(pos, g.indices<uint16_t>({0, 1, 2, 3, 4}, kUShort), 5)}));
    g.node({{"name", "strip"}, {"mesh", 0}});
    const Scene s = qr::host::load_gltf_scene(g.write(file("a.gltf")));
    // glTF spec 3.7.2.1: odd triangles are (v_i, v_i+2, v_i+1).
    EXPECT_EQ(s.mesh.indices, (std::vector<uint32_t>{0, 1, 2, 1, 3, 2, 2, 3, 4}));
    for (const auto& n : s.mesh.normals) expect_near(n, {0, 0, 1});  // all front-facing +z
}

TEST_F(GltfScene, TriangleFanBecomesTriangles) {
    Gltf g;
    const int pos = g.vec3({0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, -1, 1, 0});
    g.mesh(json::array({primitive(pos, g.indices<uint32_t>({0, 1, 2, 3, 4}, kUInt), 6)}));
    g.node({{"name", "fan"}, {"mesh", 0}});
    const Scene s = qr::host::load_gltf_scene(g.write(file("a.gltf")));
    // glTF spec 3.7.2.1: (v_i+1, v_i+2, v_0).
    EXPECT_EQ(s.mesh.indices, (std::vector<uint32_t>{1, 2, 0, 2, 3, 0, 3, 4, 0}));
    for (const auto& n : s.mesh.normals) expect_near(n, {0, 0, 1});
}

// Two triangles sharing the edge v0-v1: area 2 facing +z, area 1 facing +y.
Gltf tent() {
    Gltf g;
    const int pos = g.vec3({0, 0, 0, 2, 0, 0, 0, 2, 0, 0, 0, 1});
    g.mesh(json::array({primitive(pos, g.indices<uint16_t>({0, 1, 2, 0, 3, 1}, kUShort))}));
    g.node({{"name", "tent"}, {"mesh", 0}});
    return g;
}

TEST_F(GltfScene, NormalsComputedAreaWeightedWhenAbsent) {
    Gltf g = tent();
    const Scene s = qr::host::load_gltf_scene(g.write(file("a.gltf")));
    ASSERT_EQ(s.mesh.normals.size(), 4u);
    const glm::dvec3 shared = glm::dvec3(0, 1, 2) / std::sqrt(5.0);
    expect_near(s.mesh.normals[0], shared);
    expect_near(s.mesh.normals[1], shared);
    expect_near(s.mesh.normals[2], {0, 0, 1});
    expect_near(s.mesh.normals[3], {0, 1, 0});
    EXPECT_TRUE(has_notice(s, "meshes[0]: 1 primitive without NORMAL: computed smooth area-weighted normals"))
        << all_notices(s);
}

TEST_F(GltfScene, ZeroLengthNormalReplacedBySmoothNormal) {
    Gltf g = tent();
    g.doc["meshes"][0]["primitives"][0]["attributes"]["NORMAL"] = g.vec3({0, 0, 0, 0, 0, 2, 0, 0, 1, 0, 1, 0});
    const Scene s = qr::host::load_gltf_scene(g.write(file("a.gltf")));
    expect_near(s.mesh.normals[0], glm::dvec3(0, 1, 2) / std::sqrt(5.0));
    expect_near(s.mesh.normals[1], {0, 0, 1});  // from the file, renormalised
    EXPECT_TRUE(has_notice(s, "meshes[0]: 1 zero-length normal replaced by computed smooth normals")) << all_notices(s);
}

TEST_F(GltfScene, DegenerateTrianglesDropped) {
    Gltf g;
    const int pos = g.vec3({0, 0, 0, 1, 0, 0, 0, 1, 0, 3, 0, 0});
    g.mesh(json::array({primitive(pos, g.indices<uint16_t>({0, 1, 3, 0, 1, 2, 2, 2, 1}, kUShort))}));
    g.node({{"name", "d"}, {"mesh", 0}});
    const Scene s = qr::host::load_gltf_scene(g.write(file("a.gltf")));
    EXPECT_EQ(s.mesh.indices, (std::vector<uint32_t>{0, 1, 2}));
    EXPECT_TRUE(has_notice(s, "meshes[0]: dropped 2 degenerate (zero-area) triangles")) << all_notices(s);
}

TEST_F(GltfScene, DefaultCameraFramesMeshAndDefaultLight) {
    Gltf g;
    const int pos = g.vec3({0, 0, 0, 2, 0, 0, 0, 2, 0});
    g.mesh(json::array({primitive(pos)}));
    g.node({{"name", "scene"}, {"translation", {10, 0, 0}}, {"children", {1}}});
    g.node({{"name", "tri"}, {"mesh", 0}});
    const Scene s = qr::host::load_gltf_scene(g.write(file("a.gltf")));
    ASSERT_EQ(s.nodes.size(), 4u);
    EXPECT_TRUE(has_notice(s, "no camera: using a default camera framing the mesh (from +Z, 6.28783 units from its centre, "
                              "fitting an image 1.00 times as wide as tall)"))
        << all_notices(s);
    EXPECT_TRUE(has_notice(s, "no light: using a white point light above the mesh and in front of it, at (11, 6.37401, "
                              "5.37401) in the scene frame"))
        << all_notices(s);

    // Bounding box centre (11, 1, 0) in the scene frame; every vertex is sqrt(2) from it.
    const qr::host::Node& cam = s.nodes[static_cast<size_t>(s.camera.node)];
    const double r = std::sqrt(2.0), d = 1.1 * r / std::sin(0.25);
    EXPECT_EQ(cam.parent, -1);
    EXPECT_EQ(s.camera.yfov, 0.5);
    EXPECT_NEAR(s.camera.znear, 0.5 * (d - r), 1e-12);
    expect_near(cam.translation, {11, 1, d});
    EXPECT_EQ(cam.rotation, glm::dquat(1, 0, 0, 0));

    const qr::host::Node& light = s.nodes[static_cast<size_t>(s.light.node)];
    EXPECT_EQ(light.name, "light");
    EXPECT_EQ(light.parent, -1);
    // 3.8 radii above the bounding-box centre and 3.8 towards the camera (+Z).
    expect_near(light.translation, {11, 1 + 3.8 * r, 3.8 * r});
    EXPECT_EQ(s.light.color, glm::dvec3(1, 1, 1));
}

// glTF nodes listed out of hierarchy order: [tri, cam, scene, arm].
Gltf hierarchy() {
    Gltf g;
    const int pos = g.vec3({0, 0, 0, 1, 0, 0, 0, 1, 0});
    g.mesh(json::array({primitive(pos)}));
    g.doc["scenes"][0]["nodes"] = {2};
    g.node({{"name", "tri"}, {"mesh", 0}, {"translation", {0, 1, 0}}});
    // 90 degrees about Y, then (0, 0, 5); column-major.
    g.node({{"name", "cam"}, {"camera", 0}, {"matrix", {0, 0, -1, 0, 0, 1, 0, 0, 1, 0, 0, 0, 0, 0, 5, 1}}});
    g.node({{"name", "scene"}, {"translation", {1, 2, 3}}, {"rotation", {0, 0, kS, kS}}, {"children", {3, 1}}});
    g.node({{"name", "arm"}, {"translation", {1, 0, 0}}, {"rotation", {kS, 0, 0, kS}}, {"children", {0}}});
    g.doc["cameras"] = json::array(
        {json{{"type", "perspective"}, {"perspective", {{"yfov", 0.6}, {"znear", 0.25}, {"aspectRatio", 2}}}}});
    return g;
}

TEST_F(GltfScene, NodeHierarchyInPreOrderWithParents) {
    Gltf g = hierarchy();
    const Scene s = qr::host::load_gltf_scene(g.write(file("a.gltf")));
    ASSERT_EQ(s.nodes.size(), 5u);  // + the default light
    const std::vector<std::pair<std::string, int>> expected = {
        {"scene", -1}, {"arm", 0}, {"tri", 1}, {"cam", 0}, {"light", -1}};
    for (size_t i = 0; i < expected.size(); ++i) {
        EXPECT_EQ(s.nodes[i].name, expected[i].first);
        EXPECT_EQ(s.nodes[i].parent, expected[i].second);
    }
    EXPECT_EQ(s.mesh_node, 2);
    EXPECT_EQ(s.camera.node, 3);
    EXPECT_EQ(s.camera.yfov, 0.6);
    EXPECT_EQ(s.camera.znear, 0.25);
}

TEST_F(GltfScene, NodeToSceneMatchesHandComputedTransforms) {
    Gltf g = hierarchy();
    const Scene s = qr::host::load_gltf_scene(g.write(file("a.gltf")));
    // Rz90 (x,y,z)->(-y,x,z), Rx90 (x,y,z)->(x,-z,y), Ry90 (x,y,z)->(z,y,-x).
    // tri: Rz*Rx, t = Rz*(Rx*(0,1,0) + (1,0,0)) + (1,2,3) = (1,3,4).
    expect_near(qr::host::node_to_scene(s, 2), rigid({0, 1, 0}, {0, 0, 1}, {1, 0, 0}, {1, 3, 4}));
    // cam: Rz*Ry, t = Rz*(0,0,5) + (1,2,3) = (1,2,8).
    expect_near(qr::host::node_to_scene(s, 3), rigid({0, 0, -1}, {-1, 0, 0}, {0, 1, 0}, {1, 2, 8}));
    expect_near(qr::host::node_to_scene(s, -1), glm::dmat4(1.0));
    // (1,2,3) in tri's frame is (4,4,6) in the scene frame, (2,-3,2) in cam's.
    expect_near(qr::host::express_point(s, 2, -1, {1, 2, 3}), {4, 4, 6});
    expect_near(qr::host::express_point(s, 2, 3, {1, 2, 3}), {2, -3, 2});
    expect_near(qr::host::express_point(s, 3, 2, {2, -3, 2}), {1, 2, 3});
    expect_near(qr::host::express_direction(s, 2, -1, {1, 0, 0}), {0, 1, 0});
    EXPECT_THROW(qr::host::node_to_scene(s, 5), std::out_of_range);
}

TEST_F(GltfScene, NodeToSceneDetectsCycle) {
    Scene s;
    s.nodes = {qr::host::Node{"a", 1}, qr::host::Node{"b", 0}};
    EXPECT_THROW(qr::host::node_to_scene(s, 0), std::invalid_argument);
}

TEST_F(GltfScene, ScaleOnMeshNodeBakedIntoPositionsAndNormals) {
    Gltf g = triangle_scene();
    g.doc["meshes"][0]["primitives"][0]["attributes"]["NORMAL"] = g.vec3({1, 1, 1, 1, 1, 1, 1, 1, 1});
    g.doc["nodes"][1]["scale"] = {2, 3, 4};
    g.doc["nodes"][1]["rotation"] = {0, 0, kS, kS};
    g.doc["nodes"][1]["translation"] = {1, 1, 1};
    const Scene s = qr::host::load_gltf_scene(g.write(file("a.gltf")));
    EXPECT_EQ(s.mesh.positions, (std::vector<glm::dvec3>{{0, 0, 0}, {2, 0, 0}, {0, 3, 0}}));
    const glm::dvec3 n = glm::normalize(glm::dvec3(1.0 / 2, 1.0 / 3, 1.0 / 4));  // inverse transpose of the scale
    for (const auto& v : s.mesh.normals) expect_near(v, n);
    expect_near(qr::host::node_to_scene(s, 1), rigid({0, 1, 0}, {-1, 0, 0}, {0, 0, 1}, {1, 1, 1}));
}

TEST_F(GltfScene, NonRigidMatrixOnMeshNodeBaked) {
    Gltf g = triangle_scene();
    g.doc["nodes"][1]["matrix"] = {2, 0, 0, 0, 0, 2, 0, 0, 0, 0, 2, 0, 1, 0, 0, 1};
    const Scene s = qr::host::load_gltf_scene(g.write(file("a.gltf")));
    EXPECT_EQ(s.mesh.positions, (std::vector<glm::dvec3>{{0, 0, 0}, {2, 0, 0}, {0, 2, 0}}));
    EXPECT_EQ(s.nodes[1].rotation, glm::dquat(1, 0, 0, 0));
    EXPECT_EQ(s.nodes[1].translation, glm::dvec3(1, 0, 0));
}

TEST_F(GltfScene, MirroringScaleKeepsTrianglesCounterClockwise) {
    Gltf g = triangle_scene();
    g.doc["nodes"][1]["scale"] = {-1, 1, 1};
    const Scene s = qr::host::load_gltf_scene(g.write(file("a.gltf")));
    EXPECT_EQ(s.mesh.positions, (std::vector<glm::dvec3>{{0, 0, 0}, {-1, 0, 0}, {0, 1, 0}}));
    EXPECT_EQ(s.mesh.indices, (std::vector<uint32_t>{0, 2, 1}));
    for (const auto& v : s.mesh.normals) expect_near(v, {0, 0, 1});
}

TEST_F(GltfScene, PointLightColourTimesIntensity) {
    Gltf g = triangle_scene();
    g.light({{"type", "point"}, {"color", {1, 0.5, 0.25}}, {"intensity", 2}});
    g.doc["nodes"][0]["children"] = {1, 2};
    g.node({{"name", "lamp"}, {"translation", {0, 5, 0}}, {"extensions", {{"KHR_lights_punctual", {{"light", 0}}}}}});
    const Scene s = qr::host::load_gltf_scene(g.write(file("a.gltf")));
    EXPECT_EQ(s.light.node, 2);
    // Intensity 2 on a log scale: 1 + log10(2) / 10 times the colour (README).
    const double k = 1.0 + std::log10(2.0) / 10.0;
    EXPECT_EQ(s.light.color, glm::dvec3(1, 0.5, 0.25) * k);
    EXPECT_TRUE(has_notice(s, "extensions.KHR_lights_punctual.lights[0]: intensity 2 drawn as 1.0301 x its colour "
                              "(1 + log10(intensity) / 10, within 0.5 .. 1.5: the renderer has no falloff)"))
        << all_notices(s);
    expect_near(qr::host::express_point(s, s.light.node, -1, {0, 0, 0}), {0, 5, 0});
    for (const auto& n : s.notices) EXPECT_EQ(n.rfind("no light", 0), std::string::npos) << n;
}

// Intensities over orders of magnitude stay within 0.5 .. 1.5 of the colour;
// intensity 1 is the colour itself (the bunny's light: its images unchanged).
TEST_F(GltfScene, LightIntensityOnALogScale) {
    const std::vector<std::pair<double, double>> cases = {{1, 1.0}, {10, 1.1}, {0.1, 0.9}, {1000, 1.3},
                                                          {4325, 1.36360}, {1e-9, 0.5}, {1e9, 1.5}};
    for (const auto& [intensity, factor] : cases) {
        Gltf g = triangle_scene();
        g.light({{"type", "point"}, {"intensity", intensity}});
        g.doc["nodes"][1]["extensions"] = {{"KHR_lights_punctual", {{"light", 0}}}};
        const Scene s = qr::host::load_gltf_scene(g.write(file("a.gltf")));
        EXPECT_NEAR(s.light.color.x, factor, 1e-5) << intensity;
        EXPECT_EQ(s.light.color.x, s.light.color.z);
        EXPECT_EQ(std::any_of(s.notices.begin(), s.notices.end(),
                              [](const std::string& n) { return n.find(": intensity ") != std::string::npos; }),
                  intensity != 1)
            << all_notices(s);
    }
}

TEST_F(GltfScene, SpotLightTreatedAsPointLight) {
    Gltf g = triangle_scene();
    g.light({{"type", "spot"}, {"spot", json::object()}});
    g.doc["nodes"][1]["extensions"] = {{"KHR_lights_punctual", {{"light", 0}}}};
    const Scene s = qr::host::load_gltf_scene(g.write(file("a.gltf")));
    EXPECT_EQ(s.light.node, 1);
    EXPECT_EQ(s.light.color, glm::dvec3(1, 1, 1));
    EXPECT_TRUE(has_notice(s,
                           "extensions.KHR_lights_punctual.lights[0]: spot light treated as a point light at the "
                           "origin of node \"tri\" (no cone)"))
        << all_notices(s);
}

TEST_F(GltfScene, PhongMaterialFromExtras) {
    Gltf g = triangle_scene();
    g.doc["meshes"][0]["primitives"][0]["material"] = 0;
    g.doc["materials"] = json::array({json{{"pbrMetallicRoughness", {{"baseColorFactor", {0.8, 0.6, 0.4, 1}}}},
                                           {"extras",
                                            {{"phong",
                                              {{"ka", 0.2},
                                               {"kd", 0.5},
                                               {"ks", 0.25},
                                               {"shininess", 32},
                                               {"ambient", {0.1, 0.2, 0.3}},
                                               {"specular", {0.9, 0.8, 0.7}}}}}}}});
    const Scene s = qr::host::load_gltf_scene(g.write(file("a.gltf")));
    EXPECT_EQ(s.material.Cd, glm::dvec3(0.8, 0.6, 0.4));
    EXPECT_EQ(s.material.Ca, glm::dvec3(0.1, 0.2, 0.3));
    EXPECT_EQ(s.material.Cs, glm::dvec3(0.9, 0.8, 0.7));
    EXPECT_EQ(s.material.ka, 0.2);
    EXPECT_EQ(s.material.kd, 0.5);
    EXPECT_EQ(s.material.ks, 0.25);
    EXPECT_EQ(s.material.shininess, 32);
}

TEST_F(GltfScene, PhongDefaultsAndAmbientFromBaseColour) {
    Gltf g = triangle_scene();
    g.doc["meshes"][0]["primitives"][0]["material"] = 0;
    g.doc["materials"] = json::array({json{{"pbrMetallicRoughness", {{"baseColorFactor", {0.5, 0.25, 1, 1}}}}}});
    const Scene s = qr::host::load_gltf_scene(g.write(file("a.gltf")));
    const qr::host::Material defaults;
    EXPECT_EQ(s.material.Cd, glm::dvec3(0.5, 0.25, 1));
    EXPECT_EQ(s.material.Ca, s.material.Cd);
    EXPECT_EQ(s.material.Cs, defaults.Cs);
    EXPECT_EQ(s.material.ka, defaults.ka);
    EXPECT_EQ(s.material.kd, defaults.kd);
    EXPECT_EQ(s.material.ks, defaults.ks);
    EXPECT_EQ(s.material.shininess, defaults.shininess);
    EXPECT_TRUE(
        has_notice(s, "materials[0]: no extras.phong: the default Phong coefficients (ka 0.1, kd 0.6, ks 0.3, shininess 100), "
                      "ambient colour = base colour"))
        << all_notices(s);
}

TEST_F(GltfScene, EveryMeshNodeIsDrawnInItsOwnFrameWithItsOwnMaterial) {
    Gltf g = triangle_scene();
    g.doc["materials"] = json::array({json{{"pbrMetallicRoughness", {{"baseColorFactor", {1, 0, 0, 1}}}}},
                                      json{{"pbrMetallicRoughness", {{"baseColorFactor", {0, 0, 1, 1}}}}}});
    g.doc["meshes"][0]["primitives"][0]["material"] = 0;
    json second = primitive(0);
    second["material"] = 1;
    g.mesh(json::array({second}), "second");
    g.doc["nodes"][0]["children"] = {1, 2};
    g.node({{"name", "other"}, {"mesh", 1}, {"translation", {3, 0, 0}}, {"scale", {3, 3, 3}}});
    const Scene s = qr::host::load_gltf_scene(g.write(file("a.gltf")));
    EXPECT_EQ(s.mesh_node, 1);
    EXPECT_EQ(s.material.Cd, glm::dvec3(1, 0, 0));
    ASSERT_EQ(s.more.size(), 1u);
    EXPECT_EQ(s.more[0].node, 2);
    EXPECT_EQ(s.more[0].material.Cd, glm::dvec3(0, 0, 1));
    // Its scale is baked into its own mesh; its frame stays rigid at (3, 0, 0).
    EXPECT_EQ(s.more[0].mesh.positions, (std::vector<glm::dvec3>{{0, 0, 0}, {3, 0, 0}, {0, 3, 0}}));
    EXPECT_EQ(s.mesh.positions, (std::vector<glm::dvec3>{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}));
    expect_near(qr::host::node_to_scene(s, 2), rigid({1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {3, 0, 0}));
    EXPECT_TRUE(has_notice(s, "drawing 2 mesh nodes, each in its own frame")) << all_notices(s);
}

TEST_F(GltfScene, MoreMeshNodesThanTheCoreDrawsAreRefused) {
    Gltf g = triangle_scene();
    json children = json::array({1});
    for (int k = 0; k < qr::kMaxMeshes; ++k) {
        children.push_back(2 + k);
        g.node({{"name", "copy" + std::to_string(k)}, {"mesh", 0}, {"translation", {k, 0, 0}}});
    }
    g.doc["nodes"][0]["children"] = children;
    const std::string path = g.write(file("x.gltf"));
    // The host build's limit (config.h: QR_MAX_OBJECTS under QR_LARGE_SCENES), one past it.
    static_assert(qr::kMaxMeshes == 255, "the host build draws up to 255 objects");
    EXPECT_EQ(load_error(path), path + ": scenes[0]: 256 mesh nodes: the core draws at most 255 objects");
    // At the limit, every one is loaded.
    g.doc["nodes"][0]["children"].erase(g.doc["nodes"][0]["children"].size() - 1);
    const qr::host::Scene s = qr::host::load_gltf_scene(g.write(file("y.gltf")));
    EXPECT_EQ(s.more.size(), 254u);
}

TEST_F(GltfScene, ImagesAndTexturesIgnoredAndNeverRead) {
    Gltf g = triangle_scene();
    write_text(file("tex.png"), "not really a png");
    g.doc["images"] = json::array({json{{"uri", "tex.png"}}});
    g.doc["textures"] = json::array({json{{"source", 0}}});
    const Scene s = qr::host::load_gltf_scene(g.write(file("a.gltf")));
    EXPECT_TRUE(has_notice(s, "ignored: 1 texture, 1 image")) << all_notices(s);
    // The image is never looked for (issue 12): no "File not found" from tinygltf, whether or not it exists.
    for (const auto& n : s.notices) EXPECT_EQ(n.rfind("tinygltf", 0), std::string::npos) << n;
    g.doc["images"] = json::array({json{{"uri", "missing.png"}}, json{{"uri", "sub/also%20missing.jpg"}}});
    g.doc["textures"] = json::array({json{{"source", 0}}, json{{"source", 1}}});
    g.doc["materials"] = json::array({json{{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 1}}}}}}});
    g.doc["meshes"][0]["primitives"][0]["material"] = 0;
    const Scene t = qr::host::load_gltf_scene(g.write(file("b.gltf")));
    EXPECT_TRUE(has_notice(t, "ignored: 2 textures, 2 images")) << all_notices(t);
    for (const auto& n : t.notices) EXPECT_EQ(n.find("not found"), std::string::npos) << n;
    for (const auto& n : t.notices) EXPECT_EQ(n.rfind("tinygltf", 0), std::string::npos) << n;
}

// A glTF 1.0 file (objects in dictionaries, as older sample models are) is
// refused for its version, not as "the file has no scene"; a 2.0 file with
// glTF 1.0 properties (a node's "meshes", a material's "technique" and
// "values") says they are ignored, and a failure they cause names them.
TEST_F(GltfScene, Gltf1FilesAreRefusedForTheirVersionAndItsPropertiesNamed) {
    const std::string hint = "; convert it to glTF 2.0 (gltf-pipeline, for one, upgrades glTF 1.0 files)";
    const std::string v1 = file("v1.gltf").string();
    write_text(v1, R"({"asset":{"version":"1.0"},"scene":"s","scenes":{"s":{"nodes":["n"]}},"nodes":{"n":{"meshes":["m"]}},)"
                   R"("meshes":{"m":{"primitives":[]}}})");
    EXPECT_EQ(load_error(v1), v1 + ": asset.version: \"1.0\": glTF 1.0 is not supported, only glTF 2.0" + hint);
    for (const auto& [version, problem] : std::vector<std::pair<std::string, std::string>>{
             {"1.1", "\"1.1\": glTF 1.1 is not supported, only glTF 2.0" + hint},
             {"3.0", "\"3.0\": glTF 3.0 is not supported, only glTF 2.0" + hint},
             {"two", "\"two\": not a glTF version" + hint}}) {
        Gltf g = triangle_scene();
        g.doc["asset"]["version"] = version;
        const std::string path = g.write(file("a.gltf"));
        EXPECT_EQ(load_error(path), path + ": asset.version: " + problem);
    }
    Gltf m = triangle_scene();
    m.doc["asset"]["minVersion"] = "2.1";
    EXPECT_EQ(load_error(m.write(file("m.gltf"))), file("m.gltf").string() +
                                                       ": asset.minVersion: \"2.1\": the file needs a loader of that glTF "
                                                       "version; this one reads glTF 2.0");
    Gltf ok = triangle_scene();
    ok.doc["asset"]["version"] = "2.1";  // a later 2.x: loaded
    ok.doc["asset"]["minVersion"] = "2.0";
    EXPECT_EQ(load_error(ok.write(file("ok.gltf"))), "(loaded without error)");
    // Version 2.0 with a glTF 1.0 node: no mesh for glTF 2.0, and the failure says why.
    Gltf h = triangle_scene();
    h.doc["nodes"][1].erase("mesh");
    h.doc["nodes"][1]["meshes"] = json::array({0});
    EXPECT_EQ(load_error(h.write(file("h.gltf"))),
              file("h.gltf").string() + ": scenes[0]: no node of the scene has a mesh (the file has glTF 1.0 properties: "
                                        "nodes[1].meshes)");
    // A glTF 1.0 material: loaded with glTF's default colour, and a notice naming its properties.
    Gltf t = triangle_scene();
    t.doc["meshes"][0]["primitives"][0]["material"] = 0;
    t.doc["materials"] = json::array({json{{"technique", 0}, {"values", {{"diffuse", {0.8, 0, 0, 1}}}}}});
    const Scene s = qr::host::load_gltf_scene(t.write(file("t.gltf")));
    EXPECT_EQ(s.notices.at(0), "materials[0].technique, materials[0].values are glTF 1.0 properties, ignored: glTF 2.0 has "
                               "node.mesh and material.pbrMetallicRoughness")
        << all_notices(s);
}

// glTF 2.0 3.12: a file requiring an extension the loader does not support
// must not be loaded; one line names it (issue 12).
TEST_F(GltfScene, RequiredExtensionsNotSupportedAreRefused) {
    const std::string tail = " not supported, and glTF forbids loading a file without an extension it requires";
    const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
        {{"KHR_draco_mesh_compression"}, "KHR_draco_mesh_compression (Draco-compressed meshes) is"},
        {{"EXT_meshopt_compression"}, "EXT_meshopt_compression (meshoptimizer-compressed buffers) is"},
        {{"KHR_mesh_quantization"}, "KHR_mesh_quantization (quantized vertex attributes) is"},
        {{"KHR_lights_punctual", "EXT_unknown_thing"}, "EXT_unknown_thing is"},
        {{"KHR_mesh_quantization", "KHR_texture_transform"},
         "KHR_mesh_quantization (quantized vertex attributes), KHR_texture_transform are"},
    };
    for (const auto& [required, names] : cases) {
        Gltf g = triangle_scene();
        g.doc["extensionsUsed"] = required;
        g.doc["extensionsRequired"] = required;
        const std::string path = g.write(file("a.gltf"));
        EXPECT_EQ(load_error(path), path + ": extensionsRequired: " + names + tail);
    }
    // A meshopt file's fallback buffer has no uri: refused for the extension, not for the buffer.
    Gltf g = triangle_scene();
    g.doc["extensionsUsed"] = g.doc["extensionsRequired"] = json::array({"EXT_meshopt_compression"});
    g.write(file("m.gltf"));
    g.doc["buffers"].push_back({{"byteLength", 64}, {"extensions", {{"EXT_meshopt_compression", {{"fallback", true}}}}}});
    write_text(file("m.gltf"), g.doc.dump());
    EXPECT_EQ(load_error(file("m.gltf").string()), file("m.gltf").string() +
                                                       ": extensionsRequired: EXT_meshopt_compression "
                                                       "(meshoptimizer-compressed buffers) is" + tail);
    // The same in a GLB.
    Gltf b = triangle_scene();
    b.doc["extensionsUsed"] = b.doc["extensionsRequired"] = json::array({"KHR_draco_mesh_compression"});
    write_bytes(file("d.glb"), b.glb());
    EXPECT_EQ(load_error(file("d.glb").string()),
              file("d.glb").string() + ": extensionsRequired: KHR_draco_mesh_compression (Draco-compressed meshes) is" + tail);
    // Used but not required: loaded, with a notice.
    Gltf u = triangle_scene();
    u.doc["extensionsUsed"] = json::array({"KHR_draco_mesh_compression"});
    const Scene s = qr::host::load_gltf_scene(u.write(file("u.gltf")));
    EXPECT_TRUE(has_notice(s, "ignored: extension KHR_draco_mesh_compression")) << all_notices(s);
    // KHR_lights_punctual may be required: it is supported.
    Gltf l = triangle_scene();
    l.light({{"type", "point"}});
    l.doc["extensionsRequired"] = json::array({"KHR_lights_punctual"});
    l.doc["nodes"][1]["extensions"] = {{"KHR_lights_punctual", {{"light", 0}}}};
    EXPECT_EQ(load_error(l.write(file("l.gltf"))), "(loaded without error)");
}

TEST_F(GltfScene, BinaryGlbLoads) {
    Gltf g = triangle_scene();
    write_bytes(file("a.glb"), g.glb());
    const Scene s = qr::host::load_gltf_scene(file("a.glb").string());
    EXPECT_EQ(s.mesh.positions, (std::vector<glm::dvec3>{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}));
    EXPECT_EQ(s.mesh.indices, (std::vector<uint32_t>{0, 1, 2}));
}

TEST_F(GltfScene, BunnyAsset) {
    const std::string path = std::string(QR_SOURCE_DIR) + "/assets/bunny.gltf";
    if (!fs::exists(path)) GTEST_SKIP() << path << " does not exist yet";
    const Scene s = qr::host::load_gltf_scene(path);
    EXPECT_GT(s.mesh.positions.size(), 1000u);
    EXPECT_GT(s.mesh.indices.size() / 3, 1000u);
    ASSERT_GE(s.light.node, 0);
    expect_near(qr::host::express_point(s, s.light.node, -1, {0, 0, 0}), {0, 30, 0});
    EXPECT_FALSE(has_notice(s, "no camera: using a default camera framing the mesh"));
}

// ------------------------------------------------------------ errors

TEST_F(GltfScene, ErrorEmptyFile) {
    write_text(file("empty.gltf"), "");
    EXPECT_EQ(load_error(file("empty.gltf").string()), file("empty.gltf").string() + ": file: empty file (0 bytes)");
}

TEST_F(GltfScene, ErrorMissingFile) {
    EXPECT_EQ(load_error(file("none.gltf").string()), file("none.gltf").string() + ": file: no such file");
}

TEST_F(GltfScene, ErrorInvalidJson) {
    write_text(file("bad.gltf"), "{\"asset\": {\"version\": \"2.0\"},\n \"nodes\": [");
    const std::string e = load_error(file("bad.gltf").string());
    EXPECT_EQ(e.rfind(file("bad.gltf").string() + ": JSON: [json.exception.parse_error.101] parse error at line 2", 0),
              0u)
        << e;
}

TEST_F(GltfScene, ErrorTruncatedGlb) {
    Gltf g = triangle_scene();
    std::vector<unsigned char> bytes = g.glb();
    const size_t full = bytes.size();
    bytes.resize(full - 10);
    write_bytes(file("t.glb"), bytes);
    EXPECT_EQ(load_error(file("t.glb").string()),
              file("t.glb").string() + ": GLB header: truncated: the header declares " + std::to_string(full) +
                  " bytes, the file has " + std::to_string(full - 10));
}

TEST_F(GltfScene, ErrorGlbShorterThanHeader) {
    write_bytes(file("t.glb"), {'g', 'l', 'T', 'F', 2, 0});
    EXPECT_EQ(load_error(file("t.glb").string()),
              file("t.glb").string() + ": GLB header: truncated: 6 bytes, the header needs 12");
}

TEST_F(GltfScene, ErrorGlbBadChunkLength) {
    Gltf g = triangle_scene();
    std::vector<unsigned char> bytes = g.glb();
    bytes[12] = bytes[13] = bytes[14] = 0xff;  // JSON chunk length 0x??ffffff
    bytes[15] = 0x00;
    write_bytes(file("c.glb"), bytes);
    EXPECT_EQ(load_error(file("c.glb").string()), file("c.glb").string() + ": GLB chunk 0: bad chunk length 16777215: " +
                                                    std::to_string(bytes.size() - 20) + " bytes follow its header");
}

TEST_F(GltfScene, ErrorIndexOutOfRange) {
    Gltf g;
    const int pos = g.vec3({0, 0, 0, 1, 0, 0, 0, 1, 0});
    g.mesh(json::array({primitive(pos, g.indices<uint32_t>({0, 1, 2}, kUInt)),
                        primitive(pos, g.indices<uint32_t>({0, 1, 7}, kUInt))}));
    g.node({{"name", "tri"}, {"mesh", 0}});
    const std::string path = g.write(file("x.gltf"));
    EXPECT_EQ(load_error(path), path + ": meshes[0].primitives[1].indices: index 7 out of range (3 vertices)");
}

TEST_F(GltfScene, ErrorAccessorOverrunsItsView) {
    Gltf g = triangle_scene();
    g.doc["accessors"][0]["count"] = 4;  // the view holds 3 VEC3
    const std::string path = g.write(file("x.gltf"));
    EXPECT_EQ(
        load_error(path),
        path +
            ": accessors[0]: 4 elements of 12 bytes, stride 12, from byteOffset 0 overrun bufferViews[0] (36 bytes)");
}

TEST_F(GltfScene, ErrorViewOverrunsBuffer) {
    Gltf g = triangle_scene();
    g.doc["bufferViews"][1]["byteLength"] = 100;
    const std::string path = g.write(file("x.gltf"));
    EXPECT_EQ(load_error(path), path + ": bufferViews[1]: byteOffset 36 + byteLength 100 overruns buffers[0] (42 bytes)");
}

TEST_F(GltfScene, ErrorStrideSmallerThanElement) {
    Gltf g = triangle_scene();
    g.doc["bufferViews"][0]["byteStride"] = 8;
    const std::string path = g.write(file("x.gltf"));
    EXPECT_EQ(load_error(path),
              path + ": bufferViews[0].byteStride: stride 8 is smaller than the 12-byte elements of accessors[0]");
}

TEST_F(GltfScene, ErrorFloatIndices) {
    Gltf g = triangle_scene();
    g.doc["accessors"][1]["componentType"] = kFloat;
    const std::string path = g.write(file("x.gltf"));
    EXPECT_EQ(load_error(path),
              path +
                  ": meshes[0].primitives[0].indices: accessors[1] has component type FLOAT; indices must "
                  "be UNSIGNED_BYTE, UNSIGNED_SHORT or UNSIGNED_INT");
}

TEST_F(GltfScene, ErrorPointsPrimitive) {
    Gltf g = triangle_scene();
    g.doc["meshes"][0]["primitives"][0]["mode"] = 0;
    const std::string path = g.write(file("x.gltf"));
    EXPECT_EQ(load_error(path), path +
                                  ": meshes[0].primitives[0]: mode POINTS (0) is not supported: only TRIANGLES, "
                                  "TRIANGLE_STRIP and TRIANGLE_FAN");
}

TEST_F(GltfScene, ErrorTriangleCountNotMultipleOfThree) {
    Gltf g;
    const int pos = g.vec3({0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0});
    g.mesh(json::array({primitive(pos)}));
    g.node({{"name", "tri"}, {"mesh", 0}});
    const std::string path = g.write(file("x.gltf"));
    EXPECT_EQ(load_error(path),
              path + ": meshes[0].primitives[0]: 4 indices do not form whole triangles (not a multiple of 3)");
}

TEST_F(GltfScene, ErrorNanPosition) {
    Gltf g;
    const int pos = g.vec3({0, 0, 0, 1, std::numeric_limits<float>::quiet_NaN(), 0, 0, 1, 0});
    g.mesh(json::array({primitive(pos)}));
    g.node({{"name", "tri"}, {"mesh", 0}});
    const std::string path = g.write(file("x.gltf"));
    EXPECT_EQ(load_error(path),
              path + ": meshes[0].primitives[0].attributes.POSITION: accessors[0] element 1 is not finite (1, nan, 0)");
}

TEST_F(GltfScene, ErrorInfiniteNormal) {
    Gltf g = triangle_scene();
    g.doc["meshes"][0]["primitives"][0]["attributes"]["NORMAL"] =
        g.vec3({0, 0, 1, 0, 0, 1, 0, 0, std::numeric_limits<float>::infinity()});
    const std::string path = g.write(file("x.gltf"));
    EXPECT_EQ(load_error(path),
              path + ": meshes[0].primitives[0].attributes.NORMAL: accessors[2] element 2 is not finite (0, 0, inf)");
}

TEST_F(GltfScene, ErrorOnlyDegenerateTriangles) {
    Gltf g;
    g.mesh(json::array({primitive(g.vec3({0, 0, 0, 1, 0, 0, 2, 0, 0}))}));
    g.node({{"name", "line"}, {"mesh", 0}});
    const std::string path = g.write(file("x.gltf"));
    EXPECT_EQ(load_error(path), path + ": meshes[0]: no triangles left after dropping 1 degenerate triangle");
}

TEST_F(GltfScene, ErrorUriWithDotDot) {
    Gltf g = triangle_scene();
    fs::create_directories(file("sub"));
    g.write(file("outside.gltf"));  // a real outside.bin, so only the check can stop the read
    g.doc["buffers"] = json::array({g.buffer("../outside.bin")});
    write_text(file("sub/x.gltf"), g.doc.dump());
    const std::string path = file("sub/x.gltf").string();
    EXPECT_EQ(load_error(path), path +
                                  ": buffers[0].uri: \"../outside.bin\" has a '..' component; only files inside the "
                                  "scene file's folder are read");
    g.doc["buffers"] = json::array({g.buffer("%2e%2E/outside.bin")});  // tinygltf decodes %XX
    write_text(file("sub/x.gltf"), g.doc.dump());
    EXPECT_EQ(load_error(path),
              path +
                  ": buffers[0].uri: \"%2e%2E/outside.bin\" has a '..' component; only files inside the "
                  "scene file's folder are read");
}

TEST_F(GltfScene, ErrorAbsoluteUri) {
    Gltf g = triangle_scene();
    const std::string bin = fs::absolute(file("x.bin")).string();
    g.write(file("x.gltf"));
    g.doc["buffers"] = json::array({g.buffer(bin)});
    write_text(file("x.gltf"), g.doc.dump());
    EXPECT_EQ(
        load_error(file("x.gltf").string()),
        file("x.gltf").string() + ": buffers[0].uri: \"" + bin +
            "\" is an absolute path or has a URI scheme; only relative paths inside the scene file's folder are read");
}

TEST_F(GltfScene, ErrorUriThroughSymlinkOutside) {
    Gltf g = triangle_scene();
    fs::create_directories(file("sub"));
    g.write(file("outside.gltf"));
    fs::create_symlink(fs::absolute(file("outside.bin")), file("sub/link.bin"));
    g.doc["buffers"] = json::array({g.buffer("link.bin")});
    write_text(file("sub/x.gltf"), g.doc.dump());
    const std::string path = file("sub/x.gltf").string();
    EXPECT_EQ(load_error(path),
              path + ": buffers[0].uri: \"link.bin\" resolves outside the scene file's folder (symbolic link?)");
}

TEST_F(GltfScene, ErrorHugeByteLength) {
    Gltf g = triangle_scene();
    const std::string path = g.write_embedded(file("x.gltf"));
    g.doc["buffers"][0]["byteLength"] = 300000000;
    write_text(path, g.doc.dump());
    EXPECT_EQ(load_error(path), path + ": buffers[0].byteLength: 300000000 bytes exceeds the limit of 256 MiB");
}

TEST_F(GltfScene, ErrorBuffersTogetherTooLarge) {
    Gltf g = triangle_scene();
    const std::string path = g.write_embedded(file("x.gltf"));
    g.doc["buffers"].push_back({{"byteLength", 200000000}});
    g.doc["buffers"].push_back({{"byteLength", 100000000}});
    write_text(path, g.doc.dump());
    EXPECT_EQ(load_error(path), path + ": buffers: 300000042 bytes in all exceeds the limit of 256 MiB");
}

// The glTF world transform of each file position, against where the loaded
// scene puts it: the mesh node's rigid frame applied to the baked positions;
// and the world normal (inverse transpose of the glTF transform) against the
// frame's rotation of the baked normal.
void expect_world_of_triangle(const Scene& s, const glm::dmat4& world) {
    const std::vector<glm::dvec3> file_positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    ASSERT_EQ(s.mesh.positions.size(), 3u);
    const glm::dmat4 frame = qr::host::node_to_scene(s, s.mesh_node);
    for (size_t i = 0; i < 3; ++i) {
        SCOPED_TRACE(i);
        expect_near(glm::dvec3(frame * glm::dvec4(s.mesh.positions[i], 1)),
                    glm::dvec3(world * glm::dvec4(file_positions[i], 1)), 1e-9);
        // The file's front normal is +Z (counter-clockwise); a mirror makes the
        // front clockwise in the world (glTF), the normal stays where the
        // inverse transpose takes it.
        const glm::dvec3 want = glm::normalize(glm::inverseTranspose(glm::dmat3(world)) * glm::dvec3(0, 0, 1));
        expect_near(glm::dmat3(frame) * s.mesh.normals[i], want, 1e-9);
    }
    // Front faces stay counter-clockwise in the object frame.
    const glm::dvec3 n = glm::cross(s.mesh.positions[s.mesh.indices[1]] - s.mesh.positions[s.mesh.indices[0]],
                                    s.mesh.positions[s.mesh.indices[2]] - s.mesh.positions[s.mesh.indices[0]]);
    EXPECT_GT(glm::dot(n, s.mesh.normals[0]), 0);
    // Every frame stays rigid.
    for (int k = 0; k < static_cast<int>(s.nodes.size()); ++k) {
        const glm::dmat3 r(qr::host::node_to_scene(s, k));
        const glm::dmat3 e = glm::transpose(r) * r - glm::dmat3(1.0);
        for (int c = 0; c < 3; ++c)
            for (int row = 0; row < 3; ++row) EXPECT_NEAR(e[c][row], 0, 1e-12) << "node " << k;
    }
}

glm::dmat4 trs(glm::dvec3 t, glm::dquat r, glm::dvec3 scale) {
    return glm::translate(glm::dmat4(1.0), t) * glm::mat4_cast(r) * glm::scale(glm::dmat4(1.0), scale);
}

TEST_F(GltfScene, UniformScaleOnTheRootScalesTheMeshBelow) {
    Gltf g = triangle_scene();  // as the Duck: scale 0.01 on the root
    g.doc["nodes"][0]["scale"] = {0.01, 0.01, 0.01};
    g.doc["nodes"][1]["translation"] = {100, 0, 0};
    const Scene s = qr::host::load_gltf_scene(g.write(file("a.gltf")));
    expect_world_of_triangle(s, trs({}, {1, 0, 0, 0}, glm::dvec3(0.01)) * trs({100, 0, 0}, {1, 0, 0, 0}, glm::dvec3(1)));
    expect_near(s.mesh.positions[1], {0.01, 0, 0});
    expect_near(qr::host::express_point(s, s.mesh_node, -1, {0, 0, 0}), {1, 0, 0});
}

TEST_F(GltfScene, NonUniformScaleAboveARotatedNodeIsBakedThroughItsRotation) {
    Gltf g = triangle_scene();
    const double c = std::cos(0.3), sn = std::sin(0.3);
    g.doc["nodes"][0]["scale"] = {2, 1, 0.5};
    g.doc["nodes"][0]["rotation"] = {0, sn, 0, c};
    g.doc["nodes"][1]["rotation"] = {sn, 0, 0, c};
    g.doc["nodes"][1]["translation"] = {1, 2, 3};
    const Scene s = qr::host::load_gltf_scene(g.write(file("a.gltf")));
    expect_world_of_triangle(s, trs({}, {c, 0, sn, 0}, {2, 1, 0.5}) * trs({1, 2, 3}, {c, sn, 0, 0}, glm::dvec3(1)));
}

TEST_F(GltfScene, MirrorOnTheRootKeepsFrontFacesCounterClockwise) {
    Gltf g = triangle_scene();  // as NegativeScaleTest
    g.doc["nodes"][0]["scale"] = {-1, 1, 1};
    g.doc["nodes"][1]["translation"] = {1, 0, 0};
    const Scene s = qr::host::load_gltf_scene(g.write(file("a.gltf")));
    expect_world_of_triangle(s, trs({}, {1, 0, 0, 0}, {-1, 1, 1}) * trs({1, 0, 0}, {1, 0, 0, 0}, glm::dvec3(1)));
    EXPECT_EQ(s.mesh.indices, (std::vector<uint32_t>{0, 2, 1}));
}

TEST_F(GltfScene, AScaleNearOneOnTheRootIsAccepted) {
    Gltf g = triangle_scene();  // as BrainStem: 1.00001, which a 1e-6 rigidity test refused
    g.doc["nodes"][0]["scale"] = {1.00001, 1.00001, 1.00001};
    const Scene s = qr::host::load_gltf_scene(g.write(file("a.gltf")));
    expect_world_of_triangle(s, trs({}, {1, 0, 0, 0}, glm::dvec3(1.00001)));
}

TEST_F(GltfScene, NonRigidMatrixOnAParentIsBaked) {
    Gltf g = triangle_scene();
    g.doc["nodes"][0]["matrix"] = {2, 0, 0, 0, 0.5, 1, 0, 0, 0, 0, 1, 0, 0, 0, 4, 1};  // a shear, then z + 4
    const Scene s = qr::host::load_gltf_scene(g.write(file("a.gltf")));
    glm::dmat4 world(1.0);
    world[0] = {2, 0, 0, 0}, world[1] = {0.5, 1, 0, 0}, world[3] = {0, 0, 4, 1};
    expect_world_of_triangle(s, world);
}

TEST_F(GltfScene, ScaleOnTheCameraNodeIsIgnoredWithANotice) {
    Gltf g = triangle_scene();
    g.doc["cameras"] = json::array({json{{"type", "perspective"}, {"perspective", {{"yfov", 0.7}, {"znear", 0.1}}}}});
    g.doc["nodes"][0]["children"] = {1, 2};
    g.node({{"name", "cam"}, {"camera", 0}, {"translation", {0, 0, 5}}, {"scale", {2, 2, 2}}});
    const Scene s = qr::host::load_gltf_scene(g.write(file("a.gltf")));
    EXPECT_TRUE(has_notice(
        s, "nodes[2] \"cam\": the camera node's scale is ignored (the camera looks down -Z of its rigid frame)"))
        << all_notices(s);
    expect_near(qr::host::node_to_scene(s, s.camera.node), rigid({1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0, 0, 5}));
}

TEST_F(GltfScene, ASingularScaleAboveTheMeshIsRefused) {
    Gltf g = triangle_scene();
    g.doc["nodes"][0]["scale"] = {2, 0, 2};
    const std::string path = g.write(file("x.gltf"));
    EXPECT_EQ(load_error(path), path + ": nodes[0].scale: has a zero component (2, 0, 2)");
}

TEST_F(GltfScene, ErrorMessageEscapesControlCharactersFromTheFile) {
    Gltf g = triangle_scene();
    g.doc["cameras"] = json::array(
        {json{{"type", "orthographic"}, {"orthographic", {{"xmag", 1}, {"ymag", 1}, {"zfar", 10}, {"znear", 0.1}}}}});
    g.doc["nodes"][0]["children"] = {1, 2};
    g.node({{"name", "evil\x1b[31m\nname"}, {"camera", 0}});
    const std::string path = g.write(file("x.gltf"));
    EXPECT_EQ(load_error(path), path + ": cameras[0]: orthographic camera (node \"evil\\x1b[31m; name\") is not "
                                       "supported: perspective only");
}

TEST_F(GltfScene, ErrorOrthographicCamera) {
    Gltf g = triangle_scene();
    g.doc["cameras"] = json::array(
        {json{{"type", "orthographic"}, {"orthographic", {{"xmag", 1}, {"ymag", 1}, {"zfar", 10}, {"znear", 0.1}}}}});
    g.doc["nodes"][0]["children"] = {1, 2};
    g.node({{"name", "cam"}, {"camera", 0}});
    const std::string path = g.write(file("x.gltf"));
    EXPECT_EQ(load_error(path),
              path + ": cameras[0]: orthographic camera (node \"cam\") is not supported: perspective only");
}

TEST_F(GltfScene, ErrorShininessOutOfRange) {
    Gltf g = triangle_scene();
    g.doc["meshes"][0]["primitives"][0]["material"] = 0;
    g.doc["materials"] = json::array({json{{"extras", {{"phong", {{"shininess", 0.5}}}}}}});
    const std::string path = g.write(file("x.gltf"));
    EXPECT_EQ(load_error(path), path + ": materials[0].extras.phong.shininess: 0.5 is not in [1, 10000]");
}

TEST_F(GltfScene, ErrorNegativeAmbient) {
    Gltf g = triangle_scene();
    g.doc["meshes"][0]["primitives"][0]["material"] = 0;
    g.doc["materials"] = json::array({json{{"extras", {{"phong", {{"ambient", {0.1, -0.2, 0.3}}}}}}}});
    const std::string path = g.write(file("x.gltf"));
    EXPECT_EQ(load_error(path),
              path + ": materials[0].extras.phong.ambient: colour (0.1, -0.2, 0.3) must be finite and >= 0");
}

TEST_F(GltfScene, ErrorNodeCycle) {
    Gltf g = triangle_scene();
    g.doc["nodes"][1]["children"] = {0};
    const std::string path = g.write(file("x.gltf"));
    EXPECT_EQ(load_error(path), path + ": nodes[0]: is reached twice in the hierarchy (cycle or shared child)");
}

TEST_F(GltfScene, ErrorNoMesh) {
    Gltf g = triangle_scene();
    g.doc["nodes"][0].erase("children");
    const std::string path = g.write(file("x.gltf"));
    EXPECT_EQ(load_error(path), path + ": scenes[0]: no node of the scene has a mesh");
}

}  // namespace

namespace {

TEST_F(GltfScene, PhongExtrasMayKeepTheSpecularBehindTheSurface) {
    Gltf g = triangle_scene();
    g.doc["materials"] = json::array({json{{"extras", {{"phong", {{"specular_behind", true}}}}}}});
    g.doc["meshes"][0]["primitives"][0]["material"] = 0;
    EXPECT_TRUE(qr::host::load_gltf_scene(g.write(file("a.gltf"))).material.specular_behind);
    g.doc["materials"][0]["extras"]["phong"]["specular_behind"] = false;
    EXPECT_FALSE(qr::host::load_gltf_scene(g.write(file("b.gltf"))).material.specular_behind);
    g.doc["materials"][0]["extras"]["phong"]["specular_behind"] = 1;
    const std::string path = g.write(file("c.gltf"));
    EXPECT_EQ(load_error(path), path + ": materials[0].extras.phong.specular_behind: is not true or false");
}

}  // namespace
