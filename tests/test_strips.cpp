// A frame rendered as strips of rows (pipeline.h: begin_frame, then
// render_rows per strip) against the same frame rendered whole: every pixel
// and every depth value identical, for any strip height, in any order, with
// a vertex cache smaller than the mesh; and the clusters keep each strip's
// work to the triangles near it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <vector>

#include "convert.h"
#include "qraster/framebuffer.h"
#include "qraster/pipeline.h"
#include "simulate.h"
#include "test_scenes.h"

namespace {

using namespace qr::host;

struct Frame {
    std::vector<qr::pixel_t> color;
    std::vector<qr::depth_t> depth;
    uint32_t visited = 0;     // triangles each render_rows call looked at (set up or culled), summed
    uint32_t rasterized = 0;  // triangles set up, summed over the strips
    uint32_t shaded = 0;
    uint32_t kept = 0;  // of the rasterized, drawn from an earlier strip's setup
};

// The whole frame, or strips of `strip` rows in the order given by `reverse`,
// each strip into its own buffers (as a device would), copied into the frame.
Frame render_frame(const ConvertedScene& c, qr::Shading sh, int size, int strip, bool reverse, uint32_t work_bytes) {
    Frame f;
    f.color.assign(size_t(size) * size, 0);
    f.depth.assign(size_t(size) * size, 0);
    std::vector<uint64_t> memory((work_bytes + 7) / 8);
    qr::Workspace work{memory.data(), work_bytes};
    qr::SceneGraph graph;
    qr::init_scene_graph(c.fixed, &graph);
    EXPECT_TRUE(qr::begin_frame(c.fixed, graph, sh, size, size, work));
    const int strips = (size + strip - 1) / strip;
    for (int i = 0; i < strips; ++i) {
        const int k = reverse ? strips - 1 - i : i;
        const int row0 = k * strip, rows = std::min(strip, size - row0);
        std::vector<qr::pixel_t> color(size_t(size) * rows);
        std::vector<qr::depth_t> depth(size_t(size) * rows);
        qr::Target t{size, size, color.data(), depth.data(), row0, rows};
        qr::clear_target(t, qr::pixel_t{});
        qr::RenderStats st{};
        EXPECT_TRUE(qr::render_rows(c.fixed, t, work, &st));
        f.visited += st.rasterized + st.culled;
        f.rasterized += st.rasterized;
        f.shaded += st.shaded;
        f.kept += st.kept;
        std::copy(color.begin(), color.end(), f.color.begin() + size_t(row0) * size);
        std::copy(depth.begin(), depth.end(), f.depth.begin() + size_t(row0) * size);
    }
    return f;
}

class Strips : public ::testing::TestWithParam<qr::Shading> {};

TEST_P(Strips, EqualTheWholeFrameBitForBit) {
    const qr::Shading sh = GetParam();
    const Scene base = load_gltf_scene(qr::test::default_scene_path());
    const std::vector<Pose> poses = accuracy_poses();
    const int size = 240;
    for (size_t p : {size_t{0}, size_t{3}, poses.size() - 1}) {
        Scene s = base;
        apply_pose(s, poses[p]);
        auto c = convert_scene(s);
        const uint32_t all = qr::workspace_bytes(c->fixed, sh);
        const Frame whole = render_frame(*c, sh, size, size, false, all);
        ASSERT_GT(whole.shaded, 10000u);
        // A cache of 64 records: strips re-project what it evicts.
        const uint32_t small = qr::workspace_cache_bytes(c->fixed, 64, sh);
        // And every triangle's rows: later strips skip what an earlier one found outside them.
        const uint32_t rows = qr::workspace_strip_bytes(c->fixed, sh);
        for (int strip : {1, 7, 8, 16, 100}) {
            for (bool reverse : {false, true}) {
                for (uint32_t bytes : {all, small, rows}) {
                    SCOPED_TRACE("pose " + std::to_string(p) + " strip " + std::to_string(strip) + (reverse ? " reversed" : "") +
                                 (bytes == all ? " full records" : bytes == small ? " 64-record cache" : " triangle rows"));
                    const Frame f = render_frame(*c, sh, size, strip, reverse, bytes);
                    EXPECT_EQ(f.shaded, whole.shaded);
                    EXPECT_TRUE(f.color == whole.color);
                    EXPECT_TRUE(f.depth == whole.depth);
                }
            }
        }
    }
}

INSTANTIATE_TEST_SUITE_P(Modes, Strips, ::testing::Values(qr::Shading::diffuse, qr::Shading::gouraud, qr::Shading::phong),
                         [](const auto& info) {
                             return std::string(info.param == qr::Shading::diffuse   ? "diffuse"
                                                : info.param == qr::Shading::gouraud ? "gouraud"
                                                                                     : "phong");
                         });

TEST(Strips, ClustersKeepEachStripToTheTrianglesNearIt) {
    // 30 strips of 8 rows. Without the clusters every strip would look at
    // every triangle: 30 times the whole frame's 3,674. With them (bounding
    // spheres 51 rows high on average, 23 of 115 clusters facing away) the
    // strips looked at 7.3 times as many (26,664); once a strip has projected
    // a cluster, the rest test its vertices' rows instead of its sphere: 4.8
    // times (17,614). They set up 1.58 times as many (2,453 against 1,557):
    // the triangles across a strip border, twice.
    auto c = convert_scene(load_gltf_scene(qr::test::default_scene_path()));
    ASSERT_GT(c->fixed.meshes[0].cluster_count, 1);
    const uint32_t all = qr::workspace_bytes(c->fixed, qr::Shading::gouraud);
    const Frame whole = render_frame(*c, qr::Shading::gouraud, 240, 240, false, all);
    const Frame strips = render_frame(*c, qr::Shading::gouraud, 240, 8, false, all);
    EXPECT_LE(2 * strips.visited, 11 * whole.visited) << "whole " << whole.visited << " strips " << strips.visited;
    EXPECT_LE(10 * strips.rasterized, 17 * whole.rasterized)
        << "whole " << whole.rasterized << " strips " << strips.rasterized;
}

TEST(Strips, TriangleRowsAndKeptTrianglesCutTheWorkNotTheFrame) {
    // With each triangle's rows kept (workspace_strip_bytes), a strip skips
    // the triangles an earlier strip found outside it or facing away, and a
    // cluster facing away is culled once: 30 strips of 8 rows culled or set
    // up 6,158 against 17,614 without the rows (the test above). They
    // rasterize the same 2,453, and top down 895 of those come from the
    // setup a strip above kept (QR_KEPT_TRIANGLES 128); in reverse order
    // nothing kept is for the next strip.
    auto c = convert_scene(load_gltf_scene(qr::test::default_scene_path()));
    const qr::Shading sh = qr::Shading::gouraud;
    const Frame whole = render_frame(*c, sh, 240, 240, false, qr::workspace_strip_bytes(c->fixed, sh));
    const Frame without = render_frame(*c, sh, 240, 8, false, qr::workspace_bytes(c->fixed, sh));
    ASSERT_GT(whole.shaded, 10000u);
    EXPECT_EQ(whole.kept, 0u);
    EXPECT_EQ(without.kept, 0u);
    for (bool reverse : {false, true}) {
        SCOPED_TRACE(reverse ? "reversed" : "top down");
        const Frame strips = render_frame(*c, sh, 240, 8, reverse, qr::workspace_strip_bytes(c->fixed, sh));
        EXPECT_TRUE(strips.color == whole.color && strips.depth == whole.depth);
        EXPECT_EQ(strips.rasterized, without.rasterized);
        EXPECT_LE(100 * strips.visited, 40 * without.visited) << "without " << without.visited << " with " << strips.visited;
        if (!reverse) EXPECT_GE(strips.kept, 880u) << "of " << strips.rasterized - whole.rasterized << " set up again";
    }
    // One byte short: neither, the strips do what they did without them.
    const Frame short_one = render_frame(*c, sh, 240, 8, false, qr::workspace_strip_bytes(c->fixed, sh) - 1);
    EXPECT_EQ(short_one.visited, without.visited);
    EXPECT_EQ(short_one.kept, 0u);
}

// The micro:bit's scene has clusters of QR_DEFAULT_MICROBIT_CLUSTER_TRIANGLES
// (scene_to_c --cluster-triangles): the frame of every cluster size is the
// frame of config.h's, whole and in strips through a 16-record cache, and
// no cluster holds more than asked.
TEST(Strips, ClusterSizeChangesTheWorkNotTheFrame) {
    const Scene s = load_gltf_scene(qr::test::default_scene_path());
    const auto base = convert_scene(s);
    for (qr::Shading sh : {qr::Shading::diffuse, qr::Shading::phong}) {
        const Frame want = render_frame(*base, sh, 240, 240, false, qr::workspace_bytes(base->fixed, sh));
        ASSERT_GT(want.shaded, 10000u);
        for (int n : {1, 8, 16, 64}) {
            SCOPED_TRACE("clusters of " + std::to_string(n));
            const auto c = convert_scene(s, n);
            const qr::FixedMesh& m = c->fixed.meshes[0];
            uint32_t triangles = 0;
            for (uint16_t k = 0; k < m.cluster_count; ++k) {
                EXPECT_LE(m.clusters[k].count, static_cast<uint32_t>(n)) << "cluster " << k;
                triangles += m.clusters[k].count;
            }
            EXPECT_EQ(triangles, m.triangle_count);
            EXPECT_GE(m.cluster_count * n, m.triangle_count);
            // (The fragments shaded depend on the order: a nearer triangle
            // drawn later shades a pixel again. The frame does not.)
            const Frame f = render_frame(*c, sh, 240, 8, false, qr::workspace_cache_bytes(c->fixed, 16, sh));
            EXPECT_TRUE(f.color == want.color);
            EXPECT_TRUE(f.depth == want.depth);
        }
    }
    EXPECT_THROW(convert_scene(s, 0), ConvertError);
}

TEST(Strips, RenderRowsNeedsAStartedFrameOfItsSize) {
    auto c = convert_scene(load_gltf_scene(qr::test::default_scene_path()));
    const uint32_t bytes = qr::workspace_bytes(c->fixed, qr::Shading::diffuse);
    std::vector<uint64_t> memory((bytes + 7) / 8, 0);
    qr::Workspace work{memory.data(), bytes};
    std::vector<qr::pixel_t> color(240 * 8);
    std::vector<qr::depth_t> depth(240 * 8);
    qr::Target t{240, 240, color.data(), depth.data(), 0, 8};
    EXPECT_FALSE(qr::render_rows(c->fixed, t, work, nullptr));  // no frame started
    qr::SceneGraph graph;
    qr::init_scene_graph(c->fixed, &graph);
    ASSERT_TRUE(qr::begin_frame(c->fixed, graph, qr::Shading::diffuse, 240, 120, work));
    EXPECT_FALSE(qr::render_rows(c->fixed, t, work, nullptr));  // started for 240x120
    qr::Workspace tiny{memory.data(), qr::workspace_cache_bytes(c->fixed, 1, qr::Shading::diffuse) - 1};
    EXPECT_FALSE(qr::begin_frame(c->fixed, graph, qr::Shading::diffuse, 240, 240, tiny));
    ASSERT_TRUE(qr::begin_frame(c->fixed, graph, qr::Shading::diffuse, 240, 240, work));
    t.row0 = 236;  // 8 rows from 236 run past the frame
    EXPECT_FALSE(qr::render_rows(c->fixed, t, work, nullptr));
    t.row0 = 232;
    EXPECT_TRUE(qr::render_rows(c->fixed, t, work, nullptr));
}

}  // namespace
