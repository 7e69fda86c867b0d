// Scenes of several objects (issue 12): assets/bunny_floor.gltf, the bunny
// and a floor, two mesh nodes with their own frames and materials
// (tools/scenes/bunny_floor.py). Every mode within one level of the double
// reference; strips equal to the whole frame; the posed node turns alone;
// --node chooses it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "cli_run.h"
#include "gltf_builder.h"
#include "convert.h"
#include "metrics.h"
#include "qraster/pipeline.h"
#include "reference.h"
#include "simulate.h"
#include "test_dir.h"
#include "test_scenes.h"

namespace {

using namespace qr::host;
namespace fs = std::filesystem;

// A 240x240 frame of `scene` drawn whole with a record per vertex, and in
// strips of 16 rows with a cache of 64 records: colour and depth of each.
void whole_and_strips(const qr::FixedScene& scene, qr::Shading sh, std::vector<qr::pixel_t>& whole,
                      std::vector<qr::depth_t>& zw, std::vector<qr::pixel_t>& strips, std::vector<qr::depth_t>& zs) {
    whole.assign(240 * 240, {}), strips.assign(240 * 240, {}), zw.assign(240 * 240, 0), zs.assign(240 * 240, 0);
    for (int pass = 0; pass < 2; ++pass) {
        const uint32_t bytes = pass ? qr::workspace_cache_bytes(scene, 64, sh) : qr::workspace_bytes(scene, sh);
        std::vector<uint64_t> memory((bytes + 7) / 8);
        qr::Workspace work{memory.data(), bytes};
        qr::SceneGraph graph;
        qr::init_scene_graph(scene, &graph);
        ASSERT_TRUE(qr::begin_frame(scene, graph, sh, 240, 240, work));
        const int strip = pass ? 16 : 240;
        for (int row0 = 0; row0 < 240; row0 += strip) {
            qr::Target t{240, 240, (pass ? strips : whole).data() + row0 * 240, (pass ? zs : zw).data() + row0 * 240, row0, strip};
            qr::clear_target(t, qr::pixel_t{});
            ASSERT_TRUE(qr::render_rows(scene, t, work, nullptr));
        }
    }
}

std::string floor_scene_path() { return std::string(QR_SOURCE_DIR) + "/assets/bunny_floor.gltf"; }

Scene posed(const std::string& path, glm::dvec3 rotate) {
    Scene s = load_gltf_scene(path);
    Pose p;
    p.rotate_deg = rotate;
    apply_pose(s, p);
    return s;
}

// The integer core's frame of s (into *frame) against the double reference.
ErrorStats against_reference(const Scene& s, Mode mode, int size, SimFrame* frame) {
    *frame = simulate(*convert_scene(s), shading_of(mode), PixelFormat::rgb888, size, size);
    const RefImage ref = render_reference(s, mode, size, size);
    std::vector<uint8_t> rgb;
    to_rgb888(ref, rgb);
    return compare_images(size, size, frame->rgb888, frame->covered, rgb, ref.covered);
}

class Objects : public ::testing::TestWithParam<Mode> {};

TEST_P(Objects, EveryObjectWithinOneLevelOfTheReference) {
    const Mode mode = GetParam();
    for (glm::dvec3 r : {glm::dvec3(0), glm::dvec3(0, 30, 0), glm::dvec3(0, -45, 10)}) {
        const Scene s = posed(floor_scene_path(), r);
        ASSERT_EQ(s.more.size(), 1u);
        ASSERT_EQ(convert_scene(s)->fixed.mesh_count, 2);
        SimFrame f;
        const ErrorStats e = against_reference(s, mode, 240, &f);
        SCOPED_TRACE(std::string(mode_name(mode)) + " rotate " + std::to_string(r.y) + " " + format_stats(e));
        EXPECT_LE(e.max_abs, 1);
        EXPECT_LE(e.mean_abs, 0.02);
        EXPECT_LE(e.only_test + e.only_ref, 8);
        // The floor is drawn: far more pixels than the bunny alone covers.
        const Scene alone = posed(qr::test::default_scene_path(), r);
        const SimFrame b = simulate(*convert_scene(alone), shading_of(mode), PixelFormat::rgb888, 240, 240);
        const long with_floor = std::count(f.covered.begin(), f.covered.end(), 1);
        const long bunny = std::count(b.covered.begin(), b.covered.end(), 1);
        EXPECT_GT(with_floor, bunny + 5000);
    }
}

TEST_P(Objects, StripsEqualTheWholeFrameBitForBit) {
    const qr::Shading sh = shading_of(GetParam());
    auto c = convert_scene(posed(floor_scene_path(), {0, 30, 0}));
    const int size = 240;
    auto frame = [&](int strip, uint32_t bytes, std::vector<qr::pixel_t>& color, std::vector<qr::depth_t>& depth) {
        color.assign(size_t(size) * size, 0);
        depth.assign(size_t(size) * size, 0);
        std::vector<uint64_t> memory((bytes + 7) / 8);
        qr::Workspace work{memory.data(), bytes};
        qr::SceneGraph graph;
        qr::init_scene_graph(c->fixed, &graph);
        ASSERT_TRUE(qr::begin_frame(c->fixed, graph, sh, size, size, work));
        for (int row0 = 0; row0 < size; row0 += strip) {
            const int rows = std::min(strip, size - row0);
            qr::Target t{size, size, color.data() + size_t(row0) * size, depth.data() + size_t(row0) * size, row0, rows};
            qr::clear_target(t, qr::pixel_t{});
            ASSERT_TRUE(qr::render_rows(c->fixed, t, work, nullptr));
        }
    };
    std::vector<qr::pixel_t> whole_c, strip_c;
    std::vector<qr::depth_t> whole_d, strip_d;
    frame(size, qr::workspace_bytes(c->fixed, sh), whole_c, whole_d);
    // And with the triangles' rows and kept triangles (the floor's precise planes among them).
    for (int strip : {1, 8, 30})
        for (uint32_t bytes : {qr::workspace_bytes(c->fixed, sh), qr::workspace_cache_bytes(c->fixed, 64, sh),
                               qr::workspace_strip_bytes(c->fixed, sh)}) {
            SCOPED_TRACE("strip " + std::to_string(strip) + " bytes " + std::to_string(bytes));
            frame(strip, bytes, strip_c, strip_d);
            EXPECT_TRUE(strip_c == whole_c);
            EXPECT_TRUE(strip_d == whole_d);
        }
}

INSTANTIATE_TEST_SUITE_P(Modes, Objects, ::testing::Values(Mode::diffuse, Mode::gouraud, Mode::phong),
                         [](const auto& info) { return std::string(mode_name(info.param)); });

TEST(ObjectsPose, TheBunnyTurnsAloneTheFloorStaysPut) {
    // Where neither pose's bunny covers a pixel, the floor's pixels are the
    // same whether the bunny is turned or not (the floor has its own frame).
    const glm::dvec3 turn(0, 90, 0);
    const SimFrame a = simulate(*convert_scene(posed(floor_scene_path(), {0, 0, 0})), qr::Shading::phong, PixelFormat::rgb888, 240, 240);
    const SimFrame b = simulate(*convert_scene(posed(floor_scene_path(), turn)), qr::Shading::phong, PixelFormat::rgb888, 240, 240);
    const SimFrame ba = simulate(*convert_scene(posed(qr::test::default_scene_path(), {0, 0, 0})), qr::Shading::phong, PixelFormat::rgb888, 240, 240);
    const SimFrame bb = simulate(*convert_scene(posed(qr::test::default_scene_path(), turn)), qr::Shading::phong, PixelFormat::rgb888, 240, 240);
    long floor = 0, differ = 0;
    for (size_t i = 0; i < a.covered.size(); ++i) {
        if (ba.covered[i] || bb.covered[i] || !a.covered[i]) continue;
        ++floor;
        differ += !std::equal(&a.rgb888[3 * i], &a.rgb888[3 * i + 3], &b.rgb888[3 * i]);
    }
    EXPECT_GT(floor, 5000);
    EXPECT_EQ(differ, 0);
    EXPECT_NE(a.rgb888, b.rgb888);  // the bunny did turn
}

class ObjectsCli : public qr::test::TestDir {
protected:
    ObjectsCli() : TestDir("qr_objects_") {}
    std::string raw(const std::vector<std::string>& extra, int* status = nullptr) {
        std::vector<std::string> args = {"render", floor_scene_path(), "--mode", "gouraud", "--raw", file("r.raw").string(),
                                         "--out", file("r.png").string()};
        args.insert(args.end(), extra.begin(), extra.end());
        const qr::test::CliRun r = qr::test::run_cli(dir, args);
        if (status) *status = r.exit_code;
        else EXPECT_EQ(r.exit_code, 0) << r.err;
        last_err = r.err;
        return qr::test::read_all(file("r.raw"));
    }
    std::string last_err;
};

TEST_F(ObjectsCli, NodeChoosesWhatRotateTurns) {
    const std::string unposed = raw({});
    const std::string bunny = raw({"--rotate", "0,30,0"});
    EXPECT_EQ(raw({"--node", "bunny", "--rotate", "0,30,0"}), bunny);
    EXPECT_EQ(raw({"--node", "1", "--rotate", "0,30,0"}), bunny);  // glTF node 1 is the bunny's
    const std::string floor = raw({"--node", "floor", "--rotate", "0,30,0"});
    EXPECT_NE(floor, bunny);
    EXPECT_NE(floor, unposed);
    EXPECT_NE(bunny, unposed);
    int status = 0;
    fs::remove(file("r.raw"));
    raw({"--node", "nosuch", "--rotate", "0,30,0"}, &status);
    EXPECT_NE(status, 0);
    EXPECT_EQ(last_err, "qraster: " + floor_scene_path() + ": --node: no node named 'nosuch' in the scene\n");
    EXPECT_FALSE(fs::exists(file("r.raw")));
}

}  // namespace

namespace {

TEST_F(ObjectsCli, SpecularBehindIsAFlagForEveryMaterial) {
    const std::string light_behind = raw({"--light", "0,5,-40", "--mode", "phong"});
    const std::string seed = raw({"--light", "0,5,-40", "--mode", "phong", "--specular-behind"});
    EXPECT_EQ(light_behind.size(), seed.size());
    EXPECT_NE(light_behind, seed);
}

}  // namespace

namespace {

// The square (-1..1)^2 at z = 0 facing +Z, two triangles, material 0.
nlohmann::json square_primitive(qr::test::Gltf& g) {
    const int pos = g.vec3({-1, -1, 0, 1, -1, 0, 1, 1, 0, -1, 1, 0});
    nlohmann::json prim = qr::test::primitive(pos, g.indices<uint16_t>({0, 1, 2, 0, 2, 3}, qr::test::kUShort));
    prim["material"] = 0;
    return prim;
}

// A square facing +Z seen from behind (the camera at -Z looking +Z, the light
// beside it), as Khronos' TwoSidedPlane is seen by a camera on its back.
qr::test::Gltf square_seen_from_behind(bool double_sided) {
    using qr::test::Gltf;
    using json = nlohmann::json;
    Gltf g;
    const json prim = square_primitive(g);
    g.mesh(json::array({prim}), "square");
    g.doc["materials"] = json::array({json{{"doubleSided", double_sided}}});
    g.doc["cameras"] = json::array({json{{"type", "perspective"}, {"perspective", {{"yfov", 0.8}, {"znear", 0.1}}}}});
    g.light({{"type", "point"}, {"intensity", 1}});
    g.node({{"name", "scene"}, {"children", {1, 2, 3}}});
    g.node({{"name", "square"}, {"mesh", 0}});
    g.node({{"name", "camera"}, {"camera", 0}, {"translation", {0, 0, -5}}, {"rotation", {0, 1, 0, 0}}});
    g.node({{"name", "lamp"}, {"translation", {1, 2, -6}}, {"extensions", {{"KHR_lights_punctual", {{"light", 0}}}}}});
    return g;
}

class DoubleSided : public qr::test::TestDir {
protected:
    DoubleSided() : TestDir("qr_double_") {}
};

TEST_F(DoubleSided, ADoubleSidedSquareIsDrawnFromBehindLitWithItsNormalFlipped) {
    const Scene two = load_gltf_scene(square_seen_from_behind(true).write(file("two.gltf")));
    ASSERT_EQ(two.mesh.positions.size(), 8u);
    ASSERT_EQ(two.mesh.indices.size(), 12u);
    for (size_t i = 4; i < 8; ++i) EXPECT_EQ(two.mesh.normals[i], glm::dvec3(0, 0, -1)) << i;
    for (Mode mode : {Mode::diffuse, Mode::gouraud, Mode::phong}) {
        SimFrame f;
        const ErrorStats e = against_reference(two, mode, 64, &f);
        SCOPED_TRACE(std::string(mode_name(mode)) + " " + format_stats(e));
        EXPECT_EQ(e.covered_both, 30 * 30);  // 2 units at 5 with yfov 0.8 on 64 rows: 30.4 pixels a side
        EXPECT_LE(e.max_abs, 1);
        // Lit from the camera's side: the flipped normal faces the light, so
        // the square is brighter than its ambient term alone.
        const double ambient = 255 * two.material.ka * two.material.Ca.x * two.light.color.x;
        int brightest = 0;
        for (size_t i = 0; i < f.covered.size(); ++i)
            if (f.covered[i]) brightest = std::max(brightest, int(f.rgb888[3 * i]));
        EXPECT_GT(brightest, ambient + 50);
    }
    // One-sided, the same square from behind draws nothing.
    const Scene one = load_gltf_scene(square_seen_from_behind(false).write(file("one.gltf")));
    ASSERT_EQ(one.mesh.positions.size(), 4u);
    const SimFrame f = simulate(*convert_scene(one), qr::Shading::phong, PixelFormat::rgb888, 64, 64);
    EXPECT_EQ(std::count(f.covered.begin(), f.covered.end(), 1), 0);
}

}  // namespace

namespace {

// A directional light (KHR "directional"): L the same at every point. The
// core draws it as a point light 2^28 LU away; every mode within one level of
// the reference's true directional light, and the flat floor lit evenly.
TEST(DirectionalLight, TheSameLAtEveryPointWithinOneLevel) {
    Scene s = load_gltf_scene(floor_scene_path());
    s.light.directional = true;
    // Light travelling along -Z of its node: turned 60 degrees about X, it
    // comes from above and in front (from +Y, +Z), down onto the floor.
    s.nodes[s.light.node].rotation = glm::angleAxis(glm::radians(-60.0), glm::dvec3(1, 0, 0));
    for (Mode mode : {Mode::diffuse, Mode::gouraud, Mode::phong}) {
        SimFrame f;
        const ErrorStats e = against_reference(s, mode, 240, &f);
        SCOPED_TRACE(std::string(mode_name(mode)) + " " + format_stats(e));
        EXPECT_LE(e.max_abs, 1);
        EXPECT_LE(e.only_test + e.only_ref, 8);
        if (mode != Mode::diffuse) continue;
        // The floor's rows below the bunny (the bottom 20 rows): one normal,
        // one L, so one diffuse level (within a level of rounding).
        int lo = 255, hi = 0;
        for (int y = 220; y < 240; ++y)
            for (int x = 0; x < 240; ++x) {
                const size_t i = size_t(y) * 240 + x;
                if (!f.covered[i]) continue;
                lo = std::min(lo, int(f.rgb888[3 * i])), hi = std::max(hi, int(f.rgb888[3 * i]));
            }
        EXPECT_LE(hi - lo, 1) << "floor levels " << lo << " .. " << hi;
    }
    // The same light as a point at its node's origin (0, 30, 0) lights the floor unevenly.
    Scene point = s;
    point.light.directional = false;
    const SimFrame f = simulate(*convert_scene(point), qr::Shading::diffuse, PixelFormat::rgb888, 240, 240);
    int lo = 255, hi = 0;
    for (int y = 220; y < 240; ++y)
        for (int x = 0; x < 240; ++x) {
            const size_t i = size_t(y) * 240 + x;
            if (f.covered[i]) lo = std::min(lo, int(f.rgb888[3 * i])), hi = std::max(hi, int(f.rgb888[3 * i]));
        }
    EXPECT_GT(hi - lo, 1) << "point light: floor levels " << lo << " .. " << hi;
}

class DirectionalFile : public qr::test::TestDir {
protected:
    DirectionalFile() : TestDir("qr_sun_") {}
};

TEST_F(DirectionalFile, AKhrDirectionalLightLoadsAsDirectional) {
    qr::test::Gltf g = qr::test::triangle_scene();
    g.light({{"type", "directional"}, {"intensity", 1}});
    g.doc["nodes"][0]["children"] = {1, 2};
    g.node({{"name", "sun"}, {"extensions", {{"KHR_lights_punctual", {{"light", 0}}}}}});
    const Scene s = load_gltf_scene(g.write(file("a.gltf")));
    EXPECT_TRUE(s.light.directional);
    EXPECT_EQ(s.nodes[s.light.node].name, "sun");
}

}  // namespace

namespace {

// A mesh beyond 16-bit indices (as SciFiHelmet's 70,074 vertices): drawn as
// batches of at most 65,535 vertices, each an object of the core with the
// mesh's frame and material. A 300 x 300 grid (90,601 vertices) bent into a
// bump, so its shading varies, seen by plane_scene's camera.
Scene bump_scene() {
    Scene s = qr::test::plane_scene(240);
    s.mesh = qr::test::jittered_grid(300, 300, 100, 0.2, 7);
    for (size_t i = 0; i < s.mesh.positions.size(); ++i) {
        glm::dvec3& p = s.mesh.positions[i];
        const double h = 30, r2 = 100.0 * 100.0;
        p.z = h * (1 - (p.x * p.x + p.y * p.y) / r2);
        s.mesh.normals[i] = glm::normalize(glm::dvec3(2 * h * p.x / r2, 2 * h * p.y / r2, 1));
    }
    return s;
}

TEST(Batches, AMeshBeyond16BitIndicesIsDrawnInBatchesWithinOneLevel) {
    const Scene s = bump_scene();
    ASSERT_EQ(s.mesh.positions.size(), 301u * 301u);
    const auto c = convert_scene(s);
    ASSERT_EQ(c->fixed.mesh_count, 2);
    uint32_t triangles = 0;
    for (int k = 0; k < c->fixed.mesh_count; ++k) {
        EXPECT_LE(c->fixed.meshes[k].vertex_count, 65535u);
        EXPECT_EQ(c->fixed.meshes[k].frame, c->fixed.meshes[0].frame);
        triangles += c->fixed.meshes[k].triangle_count;
    }
    EXPECT_EQ(triangles, s.mesh.indices.size() / 3);  // every triangle, once
    EXPECT_GE(c->fixed.vertex_count, 301u * 301u);    // plus the copies on the border
    for (Mode mode : {Mode::diffuse, Mode::gouraud, Mode::phong}) {
        SimFrame f;
        const ErrorStats e = against_reference(s, mode, 240, &f);
        SCOPED_TRACE(std::string(mode_name(mode)) + " " + format_stats(e));
        EXPECT_GT(e.covered_both, 30000);
        EXPECT_LE(e.max_abs, 1);
        EXPECT_LE(e.only_test + e.only_ref, 8);
    }
    // In strips, with a cache: the records are numbered past 65,535.
    const qr::Shading sh = qr::Shading::gouraud;
    std::vector<qr::pixel_t> whole, strips;
    std::vector<qr::depth_t> zw, zs;
    ASSERT_NO_FATAL_FAILURE(whole_and_strips(c->fixed, sh, whole, zw, strips, zs));
    EXPECT_TRUE(strips == whole);
    EXPECT_TRUE(zs == zw);
}

}  // namespace

namespace {

// Squares in a row, each its own mesh node: with instanced, the nodes "left"
// and "right" instance mesh 0 and "big" instances it under a scale of 2;
// without, each node has a mesh of its own holding the same data. No NORMAL
// and no extras.phong: each mesh and the material have a notice.
qr::test::Gltf squares(bool instanced) {
    using qr::test::Gltf;
    using json = nlohmann::json;
    Gltf g;
    const json prim = square_primitive(g);
    for (int k = 0; k < (instanced ? 1 : 3); ++k) g.mesh(json::array({prim}), "square");
    g.doc["materials"] = json::array({json{{"pbrMetallicRoughness", {{"baseColorFactor", {0.9, 0.6, 0.3, 1}}}}}});
    g.doc["cameras"] = json::array({json{{"type", "perspective"}, {"perspective", {{"yfov", 0.8}, {"znear", 0.1}}}}});
    g.light({{"type", "point"}, {"intensity", 1}});
    g.node({{"name", "scene"}, {"children", {1, 2, 3, 4, 5}}});
    g.node({{"name", "left"}, {"mesh", 0}, {"translation", {-2.5, -1.5, 0}}});
    g.node({{"name", "right"},  // turned 30 degrees about Y
            {"mesh", instanced ? 0 : 1},
            {"translation", {2.5, -1.5, 0}},
            {"rotation", {0, 0.2588190451, 0, 0.9659258263}}});
    g.node({{"name", "big"}, {"mesh", instanced ? 0 : 2}, {"translation", {0, 2, -1}}, {"scale", {2, 1, 1}}});
    g.node({{"name", "camera"}, {"camera", 0}, {"translation", {0, 0, 12}}});
    g.node({{"name", "lamp"}, {"translation", {2, 4, 10}}, {"extensions", {{"KHR_lights_punctual", {{"light", 0}}}}}});
    return g;
}

class Instances : public qr::test::TestDir {
protected:
    Instances() : TestDir("qr_instances_") {}
    long count(const std::string& text, const std::string& what) {
        long n = 0;
        for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
        return n;
    }
};

// A mesh several nodes instance (issue 12) is read once, its notices (and
// its material's) said once, and the nodes of the same scale share its
// arrays in the core; the picture is that of copies of the mesh.
TEST_F(Instances, AMeshTwoNodesInstanceIsReadOnceItsNoticesSaidOnce) {
    const std::string one = squares(true).write(file("instanced.gltf"));
    const std::string copies = squares(false).write(file("copies.gltf"));
    const Scene s = load_gltf_scene(one);
    ASSERT_EQ(s.more.size(), 2u);
    const std::string no_normal = "meshes[0]: 1 primitive without NORMAL: computed smooth area-weighted normals";
    const std::string no_phong = "materials[0]: no extras.phong: the default Phong coefficients (ka 0.1, kd 0.6, ks 0.3, "
                                 "shininess 100), ambient colour = base colour";
    EXPECT_EQ(std::count(s.notices.begin(), s.notices.end(), no_normal), 1) << qr::test::all_notices(s);
    EXPECT_EQ(std::count(s.notices.begin(), s.notices.end(), no_phong), 1) << qr::test::all_notices(s);
    // "right" is a copy of "left"'s mesh; "big" is the mesh read again under its scale.
    EXPECT_EQ(s.more[0].mesh.positions, s.mesh.positions);
    EXPECT_EQ(s.more[1].mesh.positions[2], glm::dvec3(2, 1, 0));
    const auto c = convert_scene(s);
    ASSERT_EQ(c->fixed.mesh_count, 3);
    EXPECT_EQ(c->meshes.size(), 2u);
    EXPECT_EQ(c->arrays_of, (std::vector<int>{0, 0, 1}));
    EXPECT_EQ(c->fixed.meshes[0].positions, c->fixed.meshes[1].positions);
    EXPECT_NE(c->fixed.meshes[0].frame, c->fixed.meshes[1].frame);
    EXPECT_EQ(c->fixed.vertex_count, 12u);  // each object its own records
    // The copies' scene: three meshes, the material's notice still once;
    // the core's arrays are shared by content, so "left" and "right" share theirs.
    const Scene sc = load_gltf_scene(copies);
    EXPECT_EQ(std::count(sc.notices.begin(), sc.notices.end(), no_phong), 1) << qr::test::all_notices(sc);
    EXPECT_EQ(convert_scene(sc)->arrays_of, (std::vector<int>{0, 0, 1}));
    // The same frames, every mode, within one level of the reference.
    for (Mode mode : {Mode::diffuse, Mode::gouraud, Mode::phong}) {
        SimFrame a, b;
        const ErrorStats e = against_reference(s, mode, 96, &a);
        SCOPED_TRACE(std::string(mode_name(mode)) + " " + format_stats(e));
        against_reference(sc, mode, 96, &b);
        EXPECT_TRUE(a.rgb888 == b.rgb888);
        EXPECT_TRUE(a.covered == b.covered);
        EXPECT_LE(e.max_abs, 1);
        EXPECT_LE(e.only_test + e.only_ref, 4);
        // Three squares: 2 units at 12 with yfov 0.8 on 96 rows is 19 pixels a side; big is twice as wide.
        EXPECT_GT(e.covered_both, 4 * 17 * 17);
        EXPECT_LT(e.covered_both, 4 * 21 * 21);
    }
    // The command line: each notice once on stderr, the same image as the copies'.
    const qr::test::CliRun r = qr::test::run_cli(dir, {"render", one, "--out", file("i.png").string(), "--raw",
                                                       file("i.raw").string(), "--size", "96x96"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(count(r.err, "notice: " + no_normal + "\n"), 1) << r.err;
    EXPECT_EQ(count(r.err, "notice: " + no_phong + "\n"), 1) << r.err;
    const qr::test::CliRun rc = qr::test::run_cli(dir, {"render", copies, "--out", file("c.png").string(), "--raw",
                                                        file("c.raw").string(), "--size", "96x96"});
    ASSERT_EQ(rc.exit_code, 0) << rc.err;
    EXPECT_EQ(qr::test::read_all(file("i.raw")), qr::test::read_all(file("c.raw")));
    EXPECT_EQ(r.out.substr(r.out.find(':')), rc.out.substr(rc.out.find(':')));  // the same triangles drawn and pixels shaded
}

}  // namespace

namespace {

// Many objects (issue 12: 2CylinderEngine's 67 mesh nodes, M4A1's 77): 40
// squares, each its own mesh node with its own material, in 5 rows of 8 under
// row nodes of their own, each turned about Y by its own angle. 48 frames
// (the root, the rows, the squares, the camera, the lamp): more than a
// board's core holds (8 objects, 16 frames), within the host's (255, 1024).
constexpr int kRows = 5, kColumns = 8;
qr::test::Gltf many_squares() {
    using qr::test::Gltf;
    using json = nlohmann::json;
    Gltf g;
    const int pos = g.vec3({-1, -1, 0, 1, -1, 0, 1, 1, 0, -1, 1, 0});
    const int idx = g.indices<uint16_t>({0, 1, 2, 0, 2, 3}, qr::test::kUShort);
    g.doc["materials"] = json::array();
    const int first_square = 1 + kRows, camera = first_square + kRows * kColumns;
    json rows = json::array();
    for (int r = 0; r < kRows; ++r) rows.push_back(1 + r);
    g.node({{"name", "scene"}, {"children", rows}});
    for (int r = 0; r < kRows; ++r) {
        json squares = json::array();
        for (int c = 0; c < kColumns; ++c) squares.push_back(first_square + r * kColumns + c);
        g.node({{"name", "row" + std::to_string(r)}, {"translation", {0, 3.0 * (r - 2), 0}}, {"children", squares}});
    }
    for (int r = 0; r < kRows; ++r)
        for (int c = 0; c < kColumns; ++c) {
            const int k = r * kColumns + c;
            g.doc["materials"].push_back({{"pbrMetallicRoughness",
                                           {{"baseColorFactor", {0.3 + 0.6 * c / (kColumns - 1), 0.3 + 0.6 * r / (kRows - 1), 0.5, 1}}}}});
            nlohmann::json prim = qr::test::primitive(pos, idx);
            prim["material"] = k;
            g.mesh(json::array({prim}), "square" + std::to_string(k));
            const double a = (c - 3.5) * 0.12;  // radians about Y
            g.node({{"name", "square" + std::to_string(k)},
                    {"mesh", k},
                    {"translation", {3.0 * (c - 3.5), 0, 0}},
                    {"rotation", {0, std::sin(a / 2), 0, std::cos(a / 2)}}});
        }
    g.doc["cameras"] = json::array({json{{"type", "perspective"}, {"perspective", {{"yfov", 0.8}, {"znear", 0.1}}}}});
    g.light({{"type", "point"}, {"intensity", 1}});
    g.doc["nodes"][0]["children"].push_back(camera);
    g.doc["nodes"][0]["children"].push_back(camera + 1);
    g.node({{"name", "camera"}, {"camera", 0}, {"translation", {0, 0, 40}}});
    g.node({{"name", "lamp"}, {"translation", {4, 8, 30}}, {"extensions", {{"KHR_lights_punctual", {{"light", 0}}}}}});
    return g;
}

class ManyObjects : public qr::test::TestDir {
protected:
    ManyObjects() : TestDir("qr_many_") {}
};

TEST_F(ManyObjects, FortyMeshNodesAreEveryOneDrawnWithinOneLevel) {
    const std::string path = many_squares().write(file("many.gltf"));
    const Scene s = load_gltf_scene(path);
    ASSERT_EQ(s.more.size(), size_t{kRows * kColumns - 1});
    const auto c = convert_scene(s);
    ASSERT_EQ(c->fixed.mesh_count, kRows * kColumns);
    EXPECT_EQ(c->fixed.frame_count, 1 + kRows + kRows * kColumns + 2);
    EXPECT_EQ(c->fixed.triangle_count, 2u * kRows * kColumns);
    for (Mode mode : {Mode::diffuse, Mode::gouraud, Mode::phong}) {
        SimFrame f;
        const ErrorStats e = against_reference(s, mode, 240, &f);
        SCOPED_TRACE(std::string(mode_name(mode)) + " " + format_stats(e));
        EXPECT_LE(e.max_abs, 1);
        EXPECT_LE(e.mean_abs, 0.05);
        EXPECT_LE(e.only_test + e.only_ref, kRows * kColumns);
        // Each object alone (the others left out) covers its own pixels, and
        // the whole scene's frame has those pixels, bit for bit: every one
        // of the 40 is drawn (the squares do not overlap on screen).
        long alone_total = 0;
        for (int k = 0; k < kRows * kColumns; ++k) {
            Scene a = s;
            if (k > 0) {
                a.mesh_node = s.more[k - 1].node, a.mesh = s.more[k - 1].mesh, a.material = s.more[k - 1].material;
            }
            a.more.clear();
            const SimFrame o = simulate(*convert_scene(a), shading_of(mode), PixelFormat::rgb888, 240, 240);
            long covered = 0, differ = 0;
            for (size_t i = 0; i < o.covered.size(); ++i) {
                if (!o.covered[i]) continue;
                ++covered;
                differ += !f.covered[i] || !std::equal(&o.rgb888[3 * i], &o.rgb888[3 * i + 3], &f.rgb888[3 * i]);
            }
            EXPECT_GT(covered, 100) << "object " << k;
            EXPECT_EQ(differ, 0) << "object " << k;
            alone_total += covered;
        }
        EXPECT_EQ(alone_total, std::count(f.covered.begin(), f.covered.end(), 1));
    }
    // In strips of 16 rows with a cache of 64 records, bit for bit the whole
    // frame (each object's clusters have their own entries in the frame state).
    const qr::Shading sh = qr::Shading::phong;
    std::vector<qr::pixel_t> whole, strips;
    std::vector<qr::depth_t> zw, zs;
    ASSERT_NO_FATAL_FAILURE(whole_and_strips(c->fixed, sh, whole, zw, strips, zs));
    EXPECT_GT(std::count_if(zw.begin(), zw.end(), [](qr::depth_t z) { return z != static_cast<qr::depth_t>(qr::kDepthMax); }), 40 * 100);
    EXPECT_TRUE(strips == whole);
    EXPECT_TRUE(zs == zw);
    // The CLI draws the same scene (exit 0, every triangle).
    const qr::test::CliRun r =
        qr::test::run_cli(dir, {"render", path, "--mode", "phong", "--out", file("many.png").string()});
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_TRUE(fs::exists(file("many.png")));
    EXPECT_NE(r.err.find("drawing 40 mesh nodes"), std::string::npos) << r.err;
    EXPECT_NE(r.out.find("phong 240x240, 80 triangles drawn"), std::string::npos) << r.out;
}

}  // namespace
