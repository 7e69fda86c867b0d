// Hostile and unusual scene files (issue 6): each case with its exact
// outcome, through load_gltf_scene, convert_scene and a render. The loader's
// basic checks are in test_gltf_scene.cpp; these are the cases it does not
// cover: external buffers, the GLB BIN chunk, accessor layouts and types,
// strips and fans end to end, empty meshes, the core's limits (uint16
// indices, the fixed-point ranges), defaults, a camera inside the mesh, and
// files with several meshes, cameras and lights.
#include <sys/stat.h>
#include <unistd.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "convert.h"
#include "gltf_builder.h"
#include "gltf_scene.h"
#include "nothing_drawn.h"
#include "reference.h"
#include "scene.h"
#include "simulate.h"
#include "test_dir.h"
#include "test_scenes.h"

namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;
using qr::host::Scene;

using namespace qr::test;

class BadInput : public TestDir {
protected:
    BadInput() : TestDir("qr_bad_") {}
};

// The ConvertError message (one line), or a marker when converting succeeds.
std::string convert_error(const Scene& s) {
    try {
        qr::host::convert_scene(s);
    } catch (const qr::host::ConvertError& e) {
        EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
        return e.what();
    }
    return "(converted without error)";
}

long covered(const qr::host::SimFrame& f) { return std::count(f.covered.begin(), f.covered.end(), 1); }

qr::host::SimFrame render(const Scene& s, int size = 64) {
    const auto c = qr::host::convert_scene(s);
    return qr::host::simulate(*c, qr::Shading::phong, qr::host::PixelFormat::rgb888, size, size);
}

// ------------------------------------------------------------ external buffers

TEST_F(BadInput, MissingExternalBin) {
    Gltf g = triangle_scene();
    const std::string path = g.write(file("x.gltf"));
    fs::remove(file("x.bin"));
    EXPECT_EQ(load_error(path), path + ": buffers[0].uri: \"x.bin\": no such file");
}

TEST_F(BadInput, ExternalBinIsAFolder) {
    Gltf g = triangle_scene();
    const std::string path = g.write(file("x.gltf"));
    fs::remove(file("x.bin"));
    fs::create_directory(file("x.bin"));
    EXPECT_EQ(load_error(path), path + ": buffers[0].uri: \"x.bin\": not a regular file");
}

TEST_F(BadInput, UnreadableExternalBin) {
    if (geteuid() == 0) GTEST_SKIP() << "root reads a file without read permission";
    Gltf g = triangle_scene();
    const std::string path = g.write(file("x.gltf"));
    fs::permissions(file("x.bin"), fs::perms::none);
    EXPECT_EQ(load_error(path), path + ": buffers[0].uri: \"x.bin\": cannot be opened for reading");
}

TEST_F(BadInput, ExternalBinShorterThanByteLength) {
    Gltf g = triangle_scene();
    const std::string path = g.write(file("x.gltf"));
    std::vector<unsigned char> half(g.bin.begin(), g.bin.begin() + 20);
    write_bytes(file("x.bin"), half);
    EXPECT_EQ(load_error(path), path + ": buffers[0].uri: \"x.bin\" has 20 bytes, byteLength says 42");
}

// ------------------------------------------------------------ GLB container

TEST_F(BadInput, GlbBinChunkLengthBeyondTheFile) {
    Gltf g = triangle_scene();
    std::vector<unsigned char> b = g.glb();
    const uint32_t json_len = b[12] | b[13] << 8 | b[14] << 16 | uint32_t{b[15]} << 24;
    const size_t bin_header = 20 + json_len;
    const uint32_t real = b[bin_header] | b[bin_header + 1] << 8;
    b[bin_header] = static_cast<unsigned char>(real + 4);  // 4 bytes more than follow
    write_bytes(file("b.glb"), b);
    EXPECT_EQ(load_error(file("b.glb").string()), file("b.glb").string() + ": GLB chunk 1: bad chunk length " +
                                                      std::to_string(real + 4) + ": only " + std::to_string(real) +
                                                      " bytes follow its header");
}

TEST_F(BadInput, GlbJsonChunkLengthZero) {
    Gltf g = triangle_scene();
    std::vector<unsigned char> b = g.glb();
    b[12] = b[13] = b[14] = b[15] = 0;
    write_bytes(file("z.glb"), b);
    EXPECT_EQ(load_error(file("z.glb").string()), file("z.glb").string() + ": GLB chunk 0: bad chunk length 0: " +
                                                      std::to_string(b.size() - 20) + " bytes follow its header");
}

TEST_F(BadInput, GlbJsonChunkLengthTooShortCutsTheJson) {
    Gltf g = triangle_scene();
    std::vector<unsigned char> b = g.glb();
    b[12] = 8, b[13] = b[14] = b[15] = 0;  // 8 bytes of JSON, then "garbage" where the BIN header should be
    write_bytes(file("s.glb"), b);
    EXPECT_EQ(load_error(file("s.glb").string()), file("s.glb").string() + ": GLB chunk 1: the second chunk is not BIN");
}

TEST_F(BadInput, GlbSecondChunkNotBin) {
    Gltf g = triangle_scene();
    std::vector<unsigned char> b = g.glb();
    const uint32_t json_len = b[12] | b[13] << 8 | b[14] << 16 | uint32_t{b[15]} << 24;
    b[20 + json_len + 4] = 'X';
    write_bytes(file("n.glb"), b);
    EXPECT_EQ(load_error(file("n.glb").string()), file("n.glb").string() + ": GLB chunk 1: the second chunk is not BIN");
}

TEST_F(BadInput, GlbWrongVersion) {
    Gltf g = triangle_scene();
    std::vector<unsigned char> b = g.glb();
    b[4] = 1;
    write_bytes(file("v.glb"), b);
    EXPECT_EQ(load_error(file("v.glb").string()),
              file("v.glb").string() + ": GLB header: version 1 is not supported (only 2)");
}

TEST_F(BadInput, GlbExtensionWithoutMagic) {
    Gltf g = triangle_scene();
    g.write_embedded(file("text.glb"));
    EXPECT_EQ(load_error(file("text.glb").string()),
              file("text.glb").string() + ": GLB header: bad magic: not a binary glTF file");
}

// ------------------------------------------------------------ accessors

TEST_F(BadInput, AccessorByteOffsetPastItsView) {
    Gltf g = triangle_scene();
    g.doc["accessors"][0]["byteOffset"] = 40;  // the view has 36 bytes
    const std::string path = g.write(file("x.gltf"));
    EXPECT_EQ(load_error(path),
              path + ": accessors[0]: 3 elements of 12 bytes, stride 12, from byteOffset 40 overrun bufferViews[0] (36 bytes)");
}

TEST_F(BadInput, StridedAccessorOverrunsByItsLastElement) {
    // Stride 16 over a 36-byte view: elements at 0, 16, 32; the last needs bytes 32..43.
    Gltf g = triangle_scene();
    g.doc["bufferViews"][0]["byteStride"] = 16;
    const std::string path = g.write(file("x.gltf"));
    EXPECT_EQ(load_error(path),
              path + ": accessors[0]: 3 elements of 12 bytes, stride 16, from byteOffset 0 overrun bufferViews[0] (36 bytes)");
}

TEST_F(BadInput, InterleavedAccessorsSharingAViewAreRead) {
    // POSITION and NORMAL interleaved with stride 24: the strides overlap each
    // other's elements, which glTF allows; each reads its own.
    Gltf g;
    const float data[] = {0, 0, 0, 0, 0, 1, 1, 0, 0, 0, 0, 1, 0, 1, 0, 0, 0, 1};
    const int v = g.view(data, sizeof data, 24);
    const int pos = g.accessor(v, kFloat, "VEC3", 3, 0);
    const int nrm = g.accessor(v, kFloat, "VEC3", 3, 12);
    g.mesh(json::array({json{{"attributes", {{"POSITION", pos}, {"NORMAL", nrm}}}}}));
    g.node({{"name", "tri"}, {"mesh", 0}});
    const Scene s = qr::host::load_gltf_scene(g.write(file("x.gltf")));
    EXPECT_EQ(s.mesh.positions, (std::vector<glm::dvec3>{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}));
    EXPECT_EQ(s.mesh.normals, (std::vector<glm::dvec3>{{0, 0, 1}, {0, 0, 1}, {0, 0, 1}}));
}

TEST_F(BadInput, StrideNotAMultipleOfFour) {
    Gltf g = triangle_scene();
    g.doc["bufferViews"][0]["byteStride"] = 13;
    const std::string path = g.write(file("x.gltf"));
    EXPECT_EQ(load_error(path), path +
                                    ": tinygltf: Invalid `byteStride' value. `byteStride' must be the multiple of "
                                    "4 : 13");
}

TEST_F(BadInput, PositionsAsShorts) {
    Gltf g = triangle_scene();
    g.doc["accessors"][0]["componentType"] = kShort;
    const std::string path = g.write(file("x.gltf"));
    EXPECT_EQ(load_error(path), path +
                                    ": meshes[0].primitives[0].attributes.POSITION: accessors[0] must be FLOAT VEC3, "
                                    "not SHORT VEC3");
}

TEST_F(BadInput, NormalsAsVec2) {
    Gltf g = triangle_scene();
    const float n[] = {0, 1, 0, 1, 0, 1};
    g.doc["meshes"][0]["primitives"][0]["attributes"]["NORMAL"] = g.accessor(g.view(n, sizeof n), kFloat, "VEC2", 3);
    const std::string path = g.write(file("x.gltf"));
    EXPECT_EQ(load_error(path), path +
                                    ": meshes[0].primitives[0].attributes.NORMAL: accessors[2] must be FLOAT VEC3, not "
                                    "FLOAT VEC2");
}

TEST_F(BadInput, SignedByteIndices) {
    Gltf g = triangle_scene();
    g.doc["accessors"][1]["componentType"] = kByte;
    const std::string path = g.write(file("x.gltf"));
    EXPECT_EQ(load_error(path), path +
                                    ": meshes[0].primitives[0].indices: accessors[1] has component type BYTE; indices "
                                    "must be UNSIGNED_BYTE, UNSIGNED_SHORT or UNSIGNED_INT");
}

TEST_F(BadInput, IndicesNotScalar) {
    Gltf g = triangle_scene();
    g.doc["accessors"][1]["type"] = "VEC3";
    g.doc["accessors"][1]["count"] = 1;
    const std::string path = g.write(file("x.gltf"));
    EXPECT_EQ(load_error(path), path + ": meshes[0].primitives[0].indices: accessors[1] must be SCALAR, not VEC3");
}

TEST_F(BadInput, UnknownComponentType) {
    Gltf g = triangle_scene();
    g.doc["accessors"][0]["componentType"] = 9999;
    const std::string path = g.write(file("x.gltf"));
    EXPECT_EQ(load_error(path).rfind(path + ": tinygltf: ", 0), 0u) << load_error(path);
}

TEST_F(BadInput, AccessorIndexOutOfRange) {
    Gltf g = triangle_scene();
    g.doc["meshes"][0]["primitives"][0]["attributes"]["POSITION"] = 7;
    const std::string path = g.write(file("x.gltf"));
    EXPECT_EQ(load_error(path),
              path + ": meshes[0].primitives[0].attributes.POSITION: accessor 7 does not exist (2 accessors)");
}

TEST_F(BadInput, SparseAccessorRefused) {
    Gltf g = triangle_scene();
    const uint16_t idx[] = {1};
    const float val[] = {5, 5, 5};
    g.doc["accessors"][0]["sparse"] = {{"count", 1},
                                       {"indices", {{"bufferView", g.view(idx, sizeof idx)}, {"componentType", kUShort}}},
                                       {"values", {{"bufferView", g.view(val, sizeof val)}}}};
    const std::string path = g.write(file("x.gltf"));
    EXPECT_EQ(load_error(path), path + ": accessors[0]: sparse accessors are not supported");
}

// ------------------------------------------------------------ normals

TEST_F(BadInput, AllZeroNormalsOfAFlatTriangleRenderLikeComputedOnes) {
    Gltf g = triangle_scene();
    g.doc["meshes"][0]["primitives"][0]["attributes"]["NORMAL"] = g.vec3({0, 0, 0, 0, 0, 0, 0, 0, 0});
    const Scene s = qr::host::load_gltf_scene(g.write(file("x.gltf")));
    EXPECT_EQ(s.mesh.normals, (std::vector<glm::dvec3>{{0, 0, 1}, {0, 0, 1}, {0, 0, 1}}));
    EXPECT_TRUE(has_notice(s, "meshes[0]: 3 zero-length normals replaced by computed smooth normals")) << all_notices(s);
    EXPECT_NO_THROW(qr::host::convert_scene(s));
}

TEST(BadConvert, ZeroLengthNormalInAHostSceneIsRefused) {
    // Scenes built in code bypass the loader: convert_scene must not turn a
    // zero normal into NaN and then into an arbitrary Q14 vector.
    Scene s = qr::test::plane_scene(64);
    qr::test::add_triangle(s.mesh, {0, 0, 0}, {10, 0, 0}, {0, 10, 0});
    s.mesh.normals[1] = glm::dvec3(0.0);
    EXPECT_EQ(convert_error(s), "mesh.normals[1]: (0, 0, 0) is not a direction (zero length or not finite)");
    s.mesh.normals[1] = glm::dvec3(0.0, NAN, 1.0);
    EXPECT_EQ(convert_error(s), "mesh.normals[1]: (0, nan, 1) is not a direction (zero length or not finite)");
}

// ------------------------------------------------------------ strips, fans, empty meshes

TEST_F(BadInput, StripAndFanRenderTheSamePixelsAsTriangles) {
    // The unit square as a 4-index strip, as a 4-index fan and as 2 triangles.
    auto square = [&](const std::vector<uint16_t>& idx, int mode, const std::string& name) {
        Gltf g;
        const int pos = g.vec3({-20, -20, 0, 20, -20, 0, -20, 20, 0, 20, 20, 0});
        g.mesh(json::array({primitive(pos, g.indices<uint16_t>(idx, kUShort), mode)}));
        g.node({{"name", "sq"}, {"mesh", 0}});
        g.node({{"name", "cam"}, {"camera", 0}, {"translation", {0, 0, 32}}});
        g.doc["scenes"][0]["nodes"] = {0, 1};
        g.doc["cameras"] = json::array({json{{"type", "perspective"}, {"perspective", {{"yfov", M_PI / 2}, {"znear", 1}}}}});
        Scene s = qr::host::load_gltf_scene(g.write(file(name)));
        return render(s);
    };
    const auto tris = square({0, 1, 3, 0, 3, 2}, 4, "t.gltf");
    const auto strip = square({0, 1, 2, 3}, 5, "s.gltf");  // (0,1,2), (1,3,2)
    const auto fan = square({0, 1, 3, 2}, 6, "f.gltf");    // (1,3,0), (3,2,0)
    EXPECT_EQ(covered(tris), 40 * 40);  // 40 x 40 units = 40 x 40 pixels
    EXPECT_EQ(strip.covered, tris.covered);
    EXPECT_EQ(fan.covered, tris.covered);
}

TEST_F(BadInput, StripWithTwoIndices) {
    Gltf g = triangle_scene();
    g.doc["meshes"][0]["primitives"][0]["mode"] = 5;
    g.doc["accessors"][1]["count"] = 2;
    const std::string path = g.write(file("x.gltf"));
    EXPECT_EQ(load_error(path),
              path + ": meshes[0].primitives[0]: a triangle strip or fan needs at least 3 indices, it has 2");
}

TEST_F(BadInput, StripWithRepeatedIndicesDropsTheDegenerateTriangles) {
    // A strip joined by repeated indices (a common restart trick): 0 1 2 2 3 3 4 5 6.
    Gltf g;
    const int pos = g.vec3({0, 0, 0, 1, 0, 0, 0, 1, 0, 5, 0, 0, 6, 0, 0, 5, 1, 0, 6, 1, 0});
    g.mesh(json::array({primitive(pos, g.indices<uint16_t>({0, 1, 2, 2, 3, 3, 4, 5, 6}, kUShort), 5)}));
    g.node({{"name", "strips"}, {"mesh", 0}});
    const Scene s = qr::host::load_gltf_scene(g.write(file("x.gltf")));
    // Per the glTF spec, triangle i of a strip is (i, i+1, i+2) for even i, (i, i+2, i+1) for odd i.
    EXPECT_EQ(s.mesh.indices, (std::vector<uint32_t>{0, 1, 2, 3, 5, 4, 4, 5, 6}));
    EXPECT_TRUE(has_notice(s, "meshes[0]: dropped 4 degenerate (zero-area) triangles")) << all_notices(s);
}

TEST_F(BadInput, MeshWithNoIndices) {
    Gltf g = triangle_scene();
    g.doc["accessors"][1]["count"] = 0;
    const std::string path = g.write(file("x.gltf"));
    EXPECT_EQ(load_error(path), path + ": meshes[0]: has no triangles");
}

TEST_F(BadInput, MeshWithNoPrimitives) {
    Gltf g = triangle_scene();
    g.doc["meshes"][0]["primitives"] = json::array();
    const std::string path = g.write(file("x.gltf"));
    EXPECT_EQ(load_error(path).rfind(path + ": ", 0), 0u);
    EXPECT_NE(load_error(path).find("primitives"), std::string::npos) << load_error(path);
}

TEST(BadConvert, HostSceneWithoutTriangles) {
    Scene s = qr::test::plane_scene(64);
    qr::test::add_triangle(s.mesh, {0, 0, 0}, {10, 0, 0}, {0, 10, 0});
    s.mesh.indices.clear();
    EXPECT_EQ(convert_error(s), "mesh: no triangles");
}

// ------------------------------------------------------------ the core's limits

Scene grid_scene(uint32_t vertices) {
    Scene s = qr::test::plane_scene(64);
    for (uint32_t i = 0; i < vertices; ++i) {
        s.mesh.positions.push_back({static_cast<double>(i % 256) / 8 - 16, static_cast<double>(i / 256) / 8 - 16, 0});
        s.mesh.normals.push_back({0, 0, 1});
    }
    s.mesh.indices = {0, 1, 256};
    return s;
}

TEST(BadConvert, MoreObjectsThanTheCoreDrawsRefusedWithTheLimit) {
    Scene s = grid_scene(257);
    for (int k = 0; k < qr::kMaxMeshes; ++k) s.more.push_back(qr::host::Object{s.mesh_node, s.mesh, s.material});
    static_assert(qr::kMaxMeshes == 255, "the host build draws up to 255 objects (config.h: QR_MAX_OBJECTS)");
    EXPECT_EQ(convert_error(s), "scene: 256 objects (256 mesh nodes, in batches of 65535 vertices): the core draws at most 255");
    s.more.pop_back();
    EXPECT_EQ(convert_error(s), "(converted without error)");
}

// The frame state numbers every object's clusters together in uint16: a
// 250 x 250 grid (125,000 triangles, 3,907 clusters) drawn by 17 nodes is
// refused, by 16 converted (the arrays are shared: converted once).
TEST(BadConvert, MoreClustersInAllObjectsThanTheFrameStateNumbersRefused) {
    Scene s = qr::test::plane_scene(64);
    s.mesh = qr::test::jittered_grid(250, 250, 30, 0.1, 3);
    const auto one = qr::host::convert_scene(s);
    ASSERT_EQ(one->fixed.meshes[0].cluster_count, 3907);
    for (int k = 1; k < 17; ++k) s.more.push_back(qr::host::Object{s.mesh_node, s.mesh, s.material});
    EXPECT_EQ(convert_error(s), "scene: 66419 clusters in 17 objects: the core holds 65535 in all");
    s.more.pop_back();
    EXPECT_EQ(convert_error(s), "(converted without error)");
}

TEST_F(BadInput, MoreThanFourBatchesOfVerticesFromAFile) {
    Gltf g;
    std::vector<float> xyz;
    for (int i = 0; i < 262141; ++i) xyz.insert(xyz.end(), {float(i % 300), float(i / 300), 0});
    const int pos = g.vec3(xyz);
    g.mesh(json::array({primitive(pos, g.indices<uint32_t>({0, 1, 300}, 5125))}));
    g.node({{"name", "big"}, {"mesh", 0}});
    // The loader refuses it from the accessors' counts, before reading them.
    const std::string path = g.write(file("big.gltf"));
    EXPECT_EQ(load_error(path),
              path + ": meshes[0]: 262141 vertices in 1 primitive: at most 262140 (four batches of 65535, the core's "
                     "16-bit indices)");
}

// The JSON nesting limit (json_precheck.h) at its edge: the node's extras
// start at level 4 (root, nodes, the node, extras).
TEST_F(BadInput, JsonNestedToTheLimitLoadsOneLevelMoreIsRefused) {
    for (const int levels : {128, 129}) {
        Gltf g = qr::test::triangle_scene();
        g.doc["nodes"][1]["extras"] = "deep";
        const std::string path = g.write(file("deep" + std::to_string(levels) + ".gltf"));
        std::ifstream in(path);
        std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
        const int arrays = levels - 3;
        text.replace(text.find("\"deep\""), 6, std::string(arrays, '[') + "0" + std::string(arrays, ']'));
        qr::test::write_text(path, text);
        if (levels == 128)
            EXPECT_EQ(load_error(path), "(loaded without error)");
        else
            EXPECT_EQ(load_error(path), path + ": nodes[1].extras: nested 129 levels deep, the limit is 128");
    }
}

// Strips count as the triangles they make, checked before any index is read.
TEST_F(BadInput, TrianglesOfStripsSharingIndicesCountedBeforeReading) {
    Gltf g;
    const int pos = g.vec3({0, 0, 0, 1, 0, 0, 0, 1, 0});
    const int strip = g.indices(std::vector<uint8_t>(150000, 0), qr::test::kUByte);
    g.mesh(json::array({primitive(pos, strip, 5), primitive(pos, strip, 5)}));
    g.node({{"name", "strips"}, {"mesh", 0}});
    const std::string path = g.write(file("strips.gltf"));
    EXPECT_EQ(load_error(path), path + ": meshes[0]: 299996 triangles in 2 primitives: the limit is 262144");
}

Scene scaled_triangle(double size) {
    Scene s = qr::test::plane_scene(64);
    qr::test::add_triangle(s.mesh, {0, 0, 0}, {size, 0, 0}, {0, size, 0});
    s.nodes[1].translation = {0, 0, 3 * size};  // the camera 3 sizes away
    s.camera.znear = size;
    s.nodes[2].translation = {0, 0, 2 * size};  // the light too
    return s;
}

TEST(BadConvert, MeshOf1e30UnitsOutsideEveryScale) {
    EXPECT_EQ(convert_error(scaled_triangle(1e30)),
              "mesh: extent 1e+30 outside what any fixed-point scale can hold");
}

TEST(BadConvert, MeshOf1e30UnitsFromAFile) {
    // The same through the loader: floats hold 1e30, the converter refuses it.
    fs::path dir = fs::path(::testing::TempDir()) / ("qr_bad_1e30_" + std::to_string(getpid()));
    fs::create_directories(dir);
    Gltf g;
    g.mesh(json::array({primitive(g.vec3({0, 0, 0, 1e30f, 0, 0, 0, 1e30f, 0}))}));
    g.node({{"name", "huge"}, {"mesh", 0}});
    const Scene s = qr::host::load_gltf_scene(g.write(dir / "huge.gltf"));
    fs::remove_all(dir);
    EXPECT_EQ(convert_error(s),
              "mesh: extent 1e+30 outside what any fixed-point scale can hold");
}

TEST(BadConvert, MeshOf1eMinus30UnitsOutsideEveryScale) {
    EXPECT_EQ(convert_error(scaled_triangle(1e-30)),
              "mesh: extent 1e-30 outside what any fixed-point scale can hold");
}

TEST(BadConvert, TinyAndHugeMeshesWithinTheScalesRender) {
    // The scale follows the mesh: the same pixels at 1e-12, 1 and 1e12 units.
    const auto unit = render(scaled_triangle(1));
    EXPECT_GT(covered(unit), 50);
    for (double size : {1e-12, 1e12}) EXPECT_EQ(render(scaled_triangle(size)).covered, unit.covered) << size;
}

TEST(BadConvert, NodeNameWithControlCharactersStaysOneLine) {
    Scene s = scaled_triangle(1);
    s.nodes[2].name = "lamp\nnext\x1b[31m";
    s.nodes[2].translation = {0, 1e12, 0};
    EXPECT_EQ(convert_error(s),
              "node \"lamp\\x0anext\\x1b[31m\": translation.y: length 1e+12 does not fit the frames' fixed-point range "
              "(|x| < 8.38861e+06 at this scale)");
}

TEST(BadConvert, NonFinitePositionInAHostScene) {
    Scene s = scaled_triangle(1);
    s.mesh.positions[2].y = NAN;
    EXPECT_EQ(convert_error(s), "mesh.positions[2]: is not finite");
}

TEST(BadConvert, LightFarAwayNamesTheLightNode) {
    Scene s = scaled_triangle(1);
    s.nodes[2].translation = {0, 1e12, 0};
    // The mesh is 1 unit: 1 LU = 2^-14 units, frames hold |t| < 2^45 MU = 2^23 units.
    EXPECT_EQ(convert_error(s),
              "node \"light\": translation.y: length 1e+12 does not fit the frames' fixed-point range (|x| < 8.38861e+06 at this scale)");
}

TEST(BadConvert, LightBeyondTheShadersRangeNamesTheLight) {
    // Within the frames' range but not the shaders' (|light| < 2^29 LU = 2^15 units in the object frame).
    Scene s = scaled_triangle(1);
    s.nodes[2].translation = {0, 3e6, 0};
    EXPECT_EQ(convert_error(s),
              "light (node \"light\"): position 3e+06 in the object frame exceeds the shaders' range (|x| < 32768 at this scale)");
}

TEST(BadConvert, CameraFarAwayNamesTheCamera) {
    Scene s = scaled_triangle(1);
    s.nodes[1].translation = {0, 0, 1e6};
    EXPECT_EQ(convert_error(s),
              "camera (node \"camera\"): distance 1e+06 from the mesh exceeds the camera-space range (255.293 at this scale)");
}

// ------------------------------------------------------------ defaults, camera inside, several of each

TEST_F(BadInput, NoCameraNoLightRendersTheWholeMeshInFrame) {
    Gltf g = triangle_scene();
    const Scene s = qr::host::load_gltf_scene(g.write(file("x.gltf")));
    EXPECT_TRUE(has_notice(s, "no camera: using a default camera framing the mesh (from +Z, 3.14392 units from its centre, "
                              "fitting an image 1.00 times as wide as tall)"))
        << all_notices(s);
    EXPECT_TRUE(has_notice(s, "no light: using a white point light above the mesh and in front of it, at (0.5, 3.18701, "
                              "2.68701) in the scene frame"))
        << all_notices(s);
    const auto f = render(s, 64);
    EXPECT_GT(covered(f), 500);
    // Framed with a margin: no covered pixel on the border.
    for (int i = 0; i < 64; ++i)
        for (int p : {i, 63 * 64 + i, 64 * i, 64 * i + 63}) EXPECT_EQ(f.covered[p], 0) << "pixel " << p;
}

// Without a camera, the default one frames the mesh for the image's aspect
// ratio (issue 12): a 2 x 2 square on a 135x240 panel is framed by the
// panel's width. Framed for a square image it would be cut at both sides.
TEST_F(BadInput, DefaultCameraFitsATallImage) {
    Gltf g;
    const int pos = g.vec3({-1, -1, 0, 1, -1, 0, 1, 1, 0, -1, 1, 0});
    g.mesh(json::array({primitive(pos, g.indices<uint16_t>({0, 1, 2, 0, 2, 3}, kUShort))}));
    g.node({{"name", "square"}, {"mesh", 0}});
    const std::string path = g.write(file("x.gltf"));
    const int w = 135, h = 240;
    const auto border = [&](const qr::host::SimFrame& f, int x) {  // covered pixels of column x
        long n = 0;
        for (int y = 0; y < h; ++y) n += f.covered[static_cast<size_t>(y * w + x)];
        return n;
    };
    const auto frame = [&](const Scene& s) {
        const auto c = qr::host::convert_scene(s);
        return qr::host::simulate(*c, qr::Shading::phong, qr::host::PixelFormat::rgb888, w, h);
    };
    const Scene square = qr::host::load_gltf_scene(path);  // framed for a square image
    const auto cut = frame(square);
    EXPECT_EQ(border(cut, 0), border(cut, w - 1));
    EXPECT_GT(border(cut, 0), 100);  // the square runs off both sides
    const Scene tall = qr::host::load_gltf_scene(path, double(w) / h);
    EXPECT_TRUE(has_notice(tall, "no camera: using a default camera framing the mesh (from +Z, 10.942 units from its centre, "
                                 "fitting an image 0.56 times as wide as tall)"))
        << all_notices(tall);
    const auto f = frame(tall);
    EXPECT_EQ(border(f, 0), 0);
    EXPECT_EQ(border(f, w - 1), 0);
    for (int x = 0; x < w; ++x) EXPECT_EQ(f.covered[static_cast<size_t>(x)] + f.covered[static_cast<size_t>((h - 1) * w + x)], 0);
    // The whole square is in view: its width in pixels is the framing's, 2 / (2 * 1.1 r / cos) of the width.
    long widest = 0;
    for (int y = 0; y < h; ++y) {
        long row = 0;
        for (int x = 0; x < w; ++x) row += f.covered[static_cast<size_t>(y * w + x)];
        widest = std::max(widest, row);
    }
    EXPECT_GE(widest, 80);  // 135 px * 1 / (1.1 * sqrt(2)) = 86.8 px at the square's distance, give or take perspective
    EXPECT_LE(widest, 95);
}

// The default light is placed from the mesh's bounds (above, in front), so
// a mesh a thousand times the bunny's size is lit as the bunny is.
TEST_F(BadInput, DefaultLightScalesWithTheMesh) {
    int first_brightest = -1;
    for (const double scale : {0.01, 1.0, 1000.0}) {
        Gltf g = triangle_scene();
        g.doc["nodes"][1]["scale"] = {scale, scale, scale};
        const Scene s = qr::host::load_gltf_scene(g.write(file("x.gltf")));
        const glm::dvec3 light = qr::host::express_point(s, s.light.node, -1, {0, 0, 0});
        // Bounding-box centre (0.5, 0.5, 0) * scale, radius sqrt(0.5) * scale.
        const double r = std::sqrt(0.5) * scale;
        EXPECT_NEAR(light.x, 0.5 * scale, 1e-9 * scale);
        EXPECT_NEAR(light.y, 0.5 * scale + 3.8 * r, 1e-9 * scale);
        EXPECT_NEAR(light.z, 3.8 * r, 1e-9 * scale);
        const auto f = render(s, 64);
        EXPECT_GT(covered(f), 500) << scale;
        // Lit from 45 degrees: the brightest pixel about 255 * (0.1 + 0.6 cos 45) = 134 plus the
        // highlight, far above the ambient term alone (0.1 of white, 26), the same at every scale.
        const int brightest = *std::max_element(f.rgb888.begin(), f.rgb888.end());
        EXPECT_GT(brightest, 120) << scale;
        if (first_brightest < 0) first_brightest = brightest;
        EXPECT_NEAR(brightest, first_brightest, 2) << scale;
    }
}

// The reason a frame draws nothing when the mesh is in view and facing the
// camera but smaller than the pixel grid (the CLI's cases: tests/test_cli.cpp).
TEST_F(BadInput, NothingDrawnBecauseTooSmall) {
    Gltf g = triangle_scene();
    Scene s = qr::host::load_gltf_scene(g.write(file("x.gltf")));
    s.nodes[static_cast<size_t>(s.camera.node)].translation = {0.3, 0.3, 200};  // 0.04 px across at 4x4
    const auto c = qr::host::convert_scene(s);
    const auto f = qr::host::simulate(*c, qr::Shading::phong, qr::host::PixelFormat::rgb888, 4, 4);
    EXPECT_EQ(f.stats.shaded, 0u);
    EXPECT_EQ(qr::host::why_nothing_drawn(s, 4, 4),
              "the mesh is too small to cover a pixel centre (1 triangle, between pixel centres)");
}

// Every object's triangles are counted (issue 12): a second object, the
// same triangle under another node, outside the view while the first is
// behind the camera.
TEST_F(BadInput, NothingDrawnCountsEveryObject) {
    Gltf g = triangle_scene();
    g.doc["nodes"][0]["children"].push_back(2);
    g.node({{"name", "tri2"}, {"mesh", 0}});
    Scene s = qr::host::load_gltf_scene(g.write(file("x.gltf")));
    ASSERT_EQ(s.more.size(), 1u);
    const glm::dvec3 cam = s.nodes[static_cast<size_t>(s.camera.node)].translation;
    s.nodes[static_cast<size_t>(s.mesh_node)].translation = cam + glm::dvec3(0, 0, 1);         // behind the camera
    s.nodes[static_cast<size_t>(s.more[0].node)].translation = cam + glm::dvec3(100, 0, -10);  // far to its right
    const auto f = qr::host::simulate(*qr::host::convert_scene(s), qr::Shading::phong, qr::host::PixelFormat::rgb888, 16, 16);
    EXPECT_EQ(f.stats.shaded, 0u);
    EXPECT_EQ(qr::host::why_nothing_drawn(s, 16, 16), "of 2 triangles, 1 behind the camera, 1 outside the view");
    s.nodes[static_cast<size_t>(s.mesh_node)].translation = cam + glm::dvec3(-100, 0, -10);  // far to its left
    EXPECT_EQ(qr::host::why_nothing_drawn(s, 16, 16), "every mesh is outside the view (all 2 triangles beyond its edges)");
}

// A closed cube of half-size 1 around the origin, faces counter-clockwise seen from outside.
qr::host::Mesh cube() {
    qr::host::Mesh m;
    const glm::dvec3 c[8] = {{-1, -1, -1}, {1, -1, -1}, {1, 1, -1}, {-1, 1, -1},
                             {-1, -1, 1},  {1, -1, 1},  {1, 1, 1},  {-1, 1, 1}};
    const int quads[6][4] = {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4}, {2, 3, 7, 6}, {1, 2, 6, 5}, {0, 4, 7, 3}};
    for (const auto& q : quads) {
        const glm::dvec3 n = glm::normalize(glm::cross(c[q[1]] - c[q[0]], c[q[2]] - c[q[0]]));
        qr::test::add_triangle(m, c[q[0]], c[q[1]], c[q[2]], n);
        qr::test::add_triangle(m, c[q[0]], c[q[2]], c[q[3]], n);
    }
    return m;
}

TEST(BadConvert, CameraInsideTheMeshSeesOnlyBackFaces) {
    Scene s = qr::test::plane_scene(64);
    s.mesh = cube();
    s.nodes[1].translation = {0.1, 0.2, 0.3};  // inside the cube
    s.camera.znear = 0.05;
    const auto c = qr::host::convert_scene(s);
    for (qr::Shading sh : {qr::Shading::diffuse, qr::Shading::gouraud, qr::Shading::phong}) {
        const auto f = qr::host::simulate(*c, sh, qr::host::PixelFormat::rgb565, 64, 64);
        // Every face is seen from behind and culled: the frame stays background.
        EXPECT_EQ(covered(f), 0);
        EXPECT_EQ(std::count(f.rgb565.begin(), f.rgb565.end(), 0), 64 * 64);
        EXPECT_EQ(f.stats.triangles, 12u);
        // Culled in the object frame before the near plane could cut them
        // (pipeline.cpp, FaceTest), none set up.
        EXPECT_EQ(f.stats.culled, 12u);
        EXPECT_EQ(f.stats.clipped, 0u);
        EXPECT_EQ(f.stats.rasterized, 0u);
    }
    const auto ref = qr::host::render_reference(s, qr::host::Mode::phong, 64, 64);
    EXPECT_EQ(std::count(ref.covered.begin(), ref.covered.end(), 1), 0);
}

TEST(BadConvert, CameraInsideAnInsideOutMeshSeesEveryWall) {
    Scene s = qr::test::plane_scene(64);
    s.mesh = cube();
    for (size_t t = 0; t < s.mesh.indices.size(); t += 3) std::swap(s.mesh.indices[t + 1], s.mesh.indices[t + 2]);
    for (auto& n : s.mesh.normals) n = -n;
    s.nodes[1].translation = {0.1, 0.2, 0.3};
    s.camera.znear = 0.05;
    const auto f = render(s, 64);
    EXPECT_EQ(covered(f), 64 * 64);  // a room: walls everywhere
}

TEST_F(BadInput, SeveralMeshesCamerasAndLightsNoticeWhatIsUsed) {
    Gltf g = triangle_scene();
    g.mesh(json::array({primitive(0)}), "second");
    g.doc["cameras"] = json::array({json{{"type", "perspective"}, {"perspective", {{"yfov", 0.8}, {"znear", 0.1}}}},
                                    json{{"type", "perspective"}, {"perspective", {{"yfov", 0.4}, {"znear", 0.2}}}}});
    g.light({{"type", "point"}, {"intensity", 1}});
    g.light({{"type", "point"}, {"intensity", 2}});
    g.doc["nodes"][0]["children"] = {1, 2, 3, 4, 5, 6};
    g.node({{"name", "other"}, {"mesh", 1}, {"translation", {3, 0, 0}}});
    g.node({{"name", "cam_b"}, {"camera", 1}, {"translation", {0, 0, 9}}});
    g.node({{"name", "cam_a"}, {"camera", 0}, {"translation", {0, 0, 5}}});
    g.node({{"name", "lamp_b"}, {"translation", {0, 9, 0}}, {"extensions", {{"KHR_lights_punctual", {{"light", 1}}}}}});
    g.node({{"name", "lamp_a"}, {"translation", {0, 5, 0}}, {"extensions", {{"KHR_lights_punctual", {{"light", 0}}}}}});
    const Scene s = qr::host::load_gltf_scene(g.write(file("x.gltf")));
    // Every mesh node is drawn; of cameras and lights the first in hierarchy
    // order is used, whatever its index in the arrays.
    EXPECT_TRUE(has_notice(s, "drawing 2 mesh nodes, each in its own frame")) << all_notices(s);
    ASSERT_EQ(s.more.size(), 1u);
    EXPECT_EQ(s.nodes[s.more[0].node].name, "other");
    EXPECT_TRUE(has_notice(s, "using cameras[1] of node \"cam_b\"; 1 other camera node ignored (the file has 2 cameras)"))
        << all_notices(s);
    EXPECT_TRUE(has_notice(s,
                           "using extensions.KHR_lights_punctual.lights[1] of node \"lamp_b\"; 1 other light node "
                           "ignored (the file has 2 lights)"))
        << all_notices(s);
    EXPECT_EQ(s.camera.yfov, 0.4);
    EXPECT_EQ(s.light.color, glm::dvec3(1.0 + std::log10(2.0) / 10.0));  // intensity 2 (README: light intensity)
    EXPECT_EQ(s.nodes[static_cast<size_t>(s.light.node)].name, "lamp_b");
    EXPECT_GT(covered(render(s)), 0);
}

}  // namespace

// ------------------------------------------------------------ core bugs found by fuzzing

namespace {

// CORE BUG (reported to the lead): the guard-band planes' f*x (and f*y) in
// vertex_outcode() (firmware/src/pipeline.cpp) and distance()
// (firmware/src/clip.cpp) overflow int64 when the focal length f (Q16 pixels,
// height/2 * 1/tan(yfov/2)) times a camera-space coordinate passes 2^63. A
// glTF camera with yfov = 0.001 (convert_scene accepts yfov > 1e-4) and the
// mesh 120 units to its side (within the camera-space range at this scale)
// gives f = 1.57e10 and x = -1.0e9 MU. Nothing is in view; the release build
// happens to classify the vertices right, but the overflow is undefined
// behaviour: under the sanitize preset UBSan stops this test there.
TEST(CoreBug, NarrowFieldOfViewWithTheMeshBesideTheCamera) {
    Scene s = qr::test::plane_scene(64);
    qr::test::add_triangle(s.mesh, {-0.5, -0.5, 0}, {0.5, -0.5, 0}, {0, 0.5, 0});
    s.nodes[1].translation = {120, 0, 10};
    s.camera.yfov = 0.001;
    s.camera.znear = 1;
    const auto c = qr::host::convert_scene(s);
    const auto f = qr::host::simulate(*c, qr::Shading::phong, qr::host::PixelFormat::rgb888, 240, 240);
    EXPECT_EQ(covered(f), 0);
    EXPECT_EQ(f.stats.rasterized, 0u);
    const auto ref = qr::host::render_reference(s, qr::host::Mode::phong, 240, 240);
    EXPECT_EQ(std::count(ref.covered.begin(), ref.covered.end(), 1), 0);
}

}  // namespace
