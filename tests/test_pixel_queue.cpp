// The pixel stage on a second core (pipeline.h, PixelQueue): render_rows
// puts each set-up triangle into the ring and another thread draws them
// (draw_queued), as the Pico's second core does. Every pixel and depth value
// equals the one-core frame's, whole or in strips, with every record, a
// small vertex cache or the strips' kept triangles, for the bunny in three
// poses and the bunny-and-floor scene (precise planes); the other thread
// draws exactly the rasterized triangles, and the counts of fragments come
// back to render_rows.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <memory>
#include <thread>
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
    uint32_t rasterized = 0, fragments = 0, shaded = 0, clipped = 0;
    uint32_t variant[4] = {0, 0, 0, 0};  // triangles per fragment program
    uint32_t drawn_there = 0;  // triangles and clears the other thread drew
    uint32_t strips = 0;
};

void yield() { std::this_thread::yield(); }

// The frame in strips of `strip` rows, the pixels drawn here or by another thread.
Frame render(const qr::FixedScene& scene, qr::Shading sh, int size, int strip, uint32_t bytes, bool queued) {
    Frame f;
    f.color.assign(size_t(size) * size, 0);
    f.depth.assign(size_t(size) * size, 0);
    std::vector<uint64_t> memory((bytes + 7) / 8);
    qr::Workspace work{memory.data(), bytes};
    qr::SceneGraph graph;
    qr::init_scene_graph(scene, &graph);
    EXPECT_TRUE(qr::begin_frame(scene, graph, sh, size, size, work));
    auto q = std::make_unique<qr::PixelQueue>();
    qr::reset_pixel_queue(*q);
    q->wait = yield;
    std::atomic<bool> stop{false};
    std::atomic<uint32_t> drawn{0};
    std::thread pixel_core;
    if (queued)
        pixel_core = std::thread([&] {
            while (!stop.load()) {
                const uint32_t n = qr::draw_queued(*q);
                if (n) drawn += n;
                else yield();
            }
        });
    for (int row0 = 0; row0 < size; row0 += strip) {
        const int rows = std::min(strip, size - row0);
        qr::Target t{size, size, f.color.data() + size_t(row0) * size, f.depth.data() + size_t(row0) * size, row0, rows};
        // Cleared to a colour the frame would not have by chance, by the other thread when it draws.
        if (queued) qr::clear_target(t, qr::pixel_t(0x1234), *q);
        else qr::clear_target(t, qr::pixel_t(0x1234));
        qr::RenderStats st{};
        EXPECT_TRUE(qr::render_rows(scene, t, work, &st, queued ? q.get() : nullptr));
        f.rasterized += st.rasterized, f.fragments += st.fragments, f.shaded += st.shaded, f.clipped += st.clipped;
        ++f.strips;
        for (int i = 0; i < 4; ++i) f.variant[i] += st.variant[i];
    }
    if (queued) {
        stop = true;
        pixel_core.join();
    }
    f.drawn_there = drawn;
    EXPECT_EQ(q->head, q->tail);
    return f;
}

void expect_same(const qr::FixedScene& scene, qr::Shading sh, int strip, uint32_t bytes, uint32_t* clipped = nullptr,
                 int size = 240) {
    const Frame one = render(scene, sh, size, strip, bytes, false);
    const Frame two = render(scene, sh, size, strip, bytes, true);
    EXPECT_TRUE(one.color == two.color);
    EXPECT_TRUE(one.depth == two.depth);
    EXPECT_EQ(one.rasterized, two.rasterized);
    EXPECT_EQ(two.drawn_there, two.rasterized + two.strips);  // every set-up triangle and every clear went through the ring
    EXPECT_EQ(one.drawn_there, 0u);
    EXPECT_EQ(one.fragments, two.fragments);
    EXPECT_EQ(one.shaded, two.shaded);
    for (int i = 0; i < 4; ++i) EXPECT_EQ(one.variant[i], two.variant[i]) << "program " << i;
    EXPECT_GT(two.shaded, 1000u);
    if (clipped) *clipped += two.clipped;
}

class PixelQueue : public ::testing::TestWithParam<qr::Shading> {};

TEST_P(PixelQueue, AnotherThreadDrawsTheSamePixels) {
    const qr::Shading sh = GetParam();
    const Scene base = load_gltf_scene(qr::test::default_scene_path());
    const std::vector<Pose> poses = accuracy_poses();
    for (size_t p : {size_t{0}, size_t{3}, poses.size() - 1}) {
        SCOPED_TRACE("pose " + std::to_string(p));
        Scene s = base;
        apply_pose(s, poses[p]);
        auto c = convert_scene(s);
        expect_same(c->fixed, sh, 240, qr::workspace_bytes(c->fixed, sh));
        expect_same(c->fixed, sh, 8, qr::workspace_strip_bytes(c->fixed, sh));  // kept triangles, the Pico's case
        expect_same(c->fixed, sh, 7, qr::workspace_cache_bytes(c->fixed, 64, sh));
    }
}

TEST_P(PixelQueue, TwoObjectsAndTheFloorsPrecisePlanes) {
    const qr::Shading sh = GetParam();
    Scene s = load_gltf_scene(std::string(QR_SOURCE_DIR) + "/assets/bunny_floor.gltf");
    Pose p;
    p.rotate_deg = {0, 30, 0};
    apply_pose(s, p);
    auto c = convert_scene(s);
    uint32_t clipped = 0;
    expect_same(c->fixed, sh, 240, qr::workspace_bytes(c->fixed, sh), &clipped);
    expect_same(c->fixed, sh, 8, qr::workspace_strip_bytes(c->fixed, sh), &clipped);
}

// Triangles through the near plane: the clipper's fan goes through the ring too.
TEST_P(PixelQueue, ClippedTriangles) {
    const qr::Shading sh = GetParam();
    Scene s = qr::test::plane_scene(128);
    qr::test::add_triangle(s.mesh, {-60, -10, 200}, {60, -10, 200}, {0, -10, -100}, {0, 1, 0});
    auto c = convert_scene(s);
    uint32_t clipped = 0;
    expect_same(c->fixed, sh, 128, qr::workspace_bytes(c->fixed, sh), &clipped, 128);
    expect_same(c->fixed, sh, 8, qr::workspace_strip_bytes(c->fixed, sh), &clipped, 128);
    EXPECT_GE(clipped, 2u);
}

INSTANTIATE_TEST_SUITE_P(Modes, PixelQueue,
                         ::testing::Values(qr::Shading::diffuse, qr::Shading::gouraud, qr::Shading::phong),
                         [](const auto& info) {
                             return std::string(info.param == qr::Shading::diffuse ? "diffuse"
                                                : info.param == qr::Shading::gouraud ? "gouraud" : "phong");
                         });

}  // namespace
