// The integer rasterizer: every pixel covered exactly once by meshes that tile
// a region (shared edges, fans, vertices on pixel centres and pixel edges,
// slivers), and near-plane clipping against the double reference.
#include <gtest/gtest.h>

#include "convert.h"
#include "metrics.h"
#include "reference.h"
#include "simulate.h"
#include "test_scenes.h"

namespace {

using namespace qr::host;

SimFrame render_mesh(Scene s, const Mesh& m, int size, qr::Shading sh = qr::Shading::diffuse) {
    s.mesh = m;
    auto c = convert_scene(s);
    return simulate(*c, sh, PixelFormat::rgb888, size, size);
}

long count(const std::vector<uint8_t>& v) {
    long n = 0;
    for (uint8_t b : v) n += b != 0;
    return n;
}

// The grid covers more than the screen: each of the size^2 pixels must be hit
// exactly once (fragments counts every coverage hit, before the depth test).
void expect_tiles_screen(const Mesh& m, int size) {
    const SimFrame f = render_mesh(qr::test::plane_scene(size), m, size);
    EXPECT_EQ(count(f.covered), long(size) * size) << "a pixel was missed";
    EXPECT_EQ(f.stats.fragments, uint32_t(size) * size) << "a pixel was covered twice";
}

TEST(Coverage, JitteredGridsTileTheScreenOnce) {
    for (unsigned seed = 1; seed <= 6; ++seed) expect_tiles_screen(qr::test::jittered_grid(24, 24, 70, 0.24, seed), 128);
}

TEST(Coverage, VerticesOnPixelCentresAndEdges) {
    // Every vertex at a multiple of half a pixel: on centres and on edges.
    for (unsigned seed = 1; seed <= 4; ++seed) expect_tiles_screen(qr::test::jittered_grid(16, 16, 66, 0.2, seed, true), 128);
    // An exactly regular grid: every edge passes through rows of pixel centres.
    expect_tiles_screen(qr::test::jittered_grid(16, 16, 64.5, 0.0, 1), 128);
}

TEST(Coverage, SliversAndSharedEdges) {
    // Cells 0.66 px wide and 44 px tall: every triangle is a sliver.
    expect_tiles_screen(qr::test::jittered_grid(200, 3, 66, 0.2, 99), 128);
    expect_tiles_screen(qr::test::jittered_grid(3, 200, 66, 0.2, 98), 128);
}

TEST(Coverage, FanCoversTheSameRegionAsAnotherTriangulation) {
    // A convex 48-gon as a fan around an inner centre vs as a fan from its first vertex.
    const int n = 48, size = 128;
    std::vector<glm::dvec3> ring;
    for (int i = 0; i < n; ++i) {
        const double a = 2 * M_PI * i / n;
        ring.push_back({50 * std::cos(a) + 0.25, 47 * std::sin(a) - 0.3, 0});
    }
    Mesh fan, other;
    for (int i = 0; i < n; ++i) qr::test::add_triangle(fan, {3.5, -2.5, 0}, ring[i], ring[(i + 1) % n]);
    for (int i = 1; i + 1 < n; ++i) qr::test::add_triangle(other, ring[0], ring[i], ring[i + 1]);
    // Indexed once per vertex is not needed for the rule: equal coordinates suffice.
    const SimFrame a = render_mesh(qr::test::plane_scene(size), fan, size);
    const SimFrame b = render_mesh(qr::test::plane_scene(size), other, size);
    EXPECT_EQ(a.covered, b.covered);
    EXPECT_EQ(a.stats.fragments, static_cast<uint32_t>(count(a.covered)));
    EXPECT_EQ(b.stats.fragments, static_cast<uint32_t>(count(b.covered)));
    EXPECT_GT(count(a.covered), 6000);
}

TEST(Coverage, BackFacesAreCulled) {
    Mesh m = qr::test::jittered_grid(8, 8, 70, 0.2, 5);
    for (size_t t = 0; t < m.indices.size(); t += 3) std::swap(m.indices[t + 1], m.indices[t + 2]);
    const SimFrame f = render_mesh(qr::test::plane_scene(128), m, 128);
    EXPECT_EQ(count(f.covered), 0);
    EXPECT_EQ(f.stats.culled, f.stats.triangles);
}

TEST(Clipping, FloorCrossingTheNearPlaneMatchesTheReference) {
    // A floor y = -20 from z = +200 (behind the camera at z = 64) to z = -400.
    Scene s = qr::test::plane_scene(128);
    Mesh m;
    qr::test::add_triangle(m, {-300, -20, 200}, {300, -20, 200}, {0, -20, -400}, {0, 1, 0});
    s.mesh = m;
    auto c = convert_scene(s);
    const SimFrame f = simulate(*c, qr::Shading::diffuse, PixelFormat::rgb888, 128, 128);
    EXPECT_GE(f.stats.clipped, 1u);
    const RefImage ref = render_reference(s, Mode::diffuse, 128, 128);
    std::vector<uint8_t> rgb;
    to_rgb888(ref, rgb);
    const ErrorStats e = compare_images(128, 128, f.rgb888, f.covered, rgb, ref.covered);
    EXPECT_GT(e.covered_both, 3000);
    EXPECT_LE(e.only_test + e.only_ref, 4);  // only pixel centres within a sub-pixel of an edge
    EXPECT_LE(e.max_abs, 1);                 // clipped, not warped
}

}  // namespace
