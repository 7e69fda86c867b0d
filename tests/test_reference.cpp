// Tests of the float reference renderer (host/reference.*), the image files
// (host/image.*) and the error metrics (host/metrics.*).
#include "image.h"
#include "metrics.h"
#include "reference.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>

using namespace qr::host;

namespace {

// Deterministic uniform in [lo, hi) from a fixed-seed generator.
struct Rng {
    std::mt19937 gen{12345};
    double operator()(double lo, double hi) { return lo + (hi - lo) * (gen() / 4294967296.0); }
};

// Runs rasterize_triangle on triangles (screen coordinates) and counts how
// often each pixel is covered. Fails the test if a triangle is culled.
std::vector<int> coverage_counts(const std::vector<glm::dvec2>& v, const std::vector<int>& tris, int w, int h) {
    std::vector<int> count(size_t(w) * h, 0);
    for (size_t t = 0; t < tris.size(); t += 3) {
        const glm::dvec2 s[3] = {v[tris[t]], v[tris[t + 1]], v[tris[t + 2]]};
        const bool drawn = rasterize_triangle(s, w, h, [&](int i, int j, double, double, double) {
            ++count[size_t(j) * w + i];
        });
        EXPECT_TRUE(drawn) << "triangle " << t / 3 << " was culled";
    }
    return count;
}

// A scene with node 0 = camera, 1 = mesh, 2 = light, all at the scene root.
Scene make_scene(const std::vector<glm::dvec3>& pos, const std::vector<glm::dvec3>& nrm,
                 const std::vector<uint32_t>& idx) {
    Scene s;
    s.nodes.resize(3);
    s.nodes[0].name = "camera";
    s.nodes[1].name = "mesh";
    s.nodes[2].name = "light";
    s.camera.node = 0;
    s.mesh_node = 1;
    s.light.node = 2;
    s.mesh.positions = pos;
    s.mesh.normals = nrm;
    s.mesh.indices = idx;
    return s;
}

glm::dvec3 unit(glm::dvec3 v) { return v / std::sqrt(v.x * v.x + v.y * v.y + v.z * v.z); }

}  // namespace

// ------------------------------------------------------------------ coverage --

// A jittered grid tiling the rectangle [x0,x1) x [y0,y1), with two 8-triangle
// fans, a row of horizontal and a column of vertical interior edges through
// pixel centres, and vertices snapped onto pixel centres and pixel edges.
// Each pixel centre inside must be covered exactly once, none outside. The
// rectangle's left and top sides are left/top edges, so the expected set is
// x0 <= x < x1 and y0 <= y < y1 exactly.
TEST(Raster, JitteredGridTilesRectangleExactlyOnce) {
    const int W = 64, H = 48, NX = 8, NY = 6;
    const double x0 = 3.5, x1 = 60.25, y0 = 2.0, y1 = 45.5;  // left side on centres, top on pixel edges
    const double cw = (x1 - x0) / NX, ch = (y1 - y0) / NY;
    Rng rng;
    std::vector<glm::dvec2> v;
    auto vid = [&](int a, int b) { return b * (NX + 1) + a; };
    for (int b = 0; b <= NY; ++b) {
        for (int a = 0; a <= NX; ++a) {
            glm::dvec2 p(x0 + cw * a, y0 + ch * b);
            const bool side_x = a == 0 || a == NX, side_y = b == 0 || b == NY;
            if (!side_x) p.x += rng(-0.15, 0.15) * cw;  // boundary vertices stay on their side
            if (!side_y) p.y += rng(-0.15, 0.15) * ch;
            const int k = vid(a, b);
            if (k % 3 == 0) {  // onto a pixel centre (along the side for boundary vertices)
                if (!side_x) p.x = std::floor(p.x) + 0.5;
                if (!side_y) p.y = std::floor(p.y) + 0.5;
            } else if (k % 5 == 0) {  // onto a pixel edge / corner
                if (!side_x) p.x = std::floor(p.x);
                if (!side_y) p.y = std::floor(p.y);
            }
            if (a == 4) p.x = 30.5;  // vertical interior edges through centres
            if (b == 3) p.y = 24.5;  // horizontal interior edges through centres
            v.push_back(p);
        }
    }
    // Fans replace the 2x2 cell blocks whose centre vertices are (2,2) and (6,4).
    const int fans[2][2] = {{2, 2}, {6, 4}};
    auto in_fan = [&](int a, int b) {
        for (const auto& f : fans)
            if (a >= f[0] - 1 && a <= f[0] && b >= f[1] - 1 && b <= f[1]) return true;
        return false;
    };
    std::vector<int> tris;
    for (int b = 0; b < NY; ++b) {
        for (int a = 0; a < NX; ++a) {
            if (in_fan(a, b)) continue;
            // Counter-clockwise on the picture (front faces): top-left, bottom-left, bottom-right, ...
            const int tl = vid(a, b), tr = vid(a + 1, b), bl = vid(a, b + 1), br = vid(a + 1, b + 1);
            if ((a + b) % 2) tris.insert(tris.end(), {tl, bl, br, tl, br, tr});
            else tris.insert(tris.end(), {tl, bl, tr, tr, bl, br});
        }
    }
    for (const auto& f : fans) {
        const int c = vid(f[0], f[1]);
        const int ring[8][2] = {{-1, -1}, {-1, 0}, {-1, 1}, {0, 1}, {1, 1}, {1, 0}, {1, -1}, {0, -1}};
        for (int k = 0; k < 8; ++k) {
            const int* r0 = ring[k];
            const int* r1 = ring[(k + 1) % 8];
            tris.insert(tris.end(), {c, vid(f[0] + r0[0], f[1] + r0[1]), vid(f[0] + r1[0], f[1] + r1[1])});
        }
    }
    ASSERT_EQ(tris.size() / 3, size_t(2 * NX * NY - 2 * 8 + 2 * 8));  // each fan: 8 triangles for 4 cells

    const std::vector<int> count = coverage_counts(v, tris, W, H);
    long inside = 0, bad = 0;
    for (int j = 0; j < H; ++j) {
        for (int i = 0; i < W; ++i) {
            const double cx = i + 0.5, cy = j + 0.5;
            const int expected = (cx >= x0 && cx < x1 && cy >= y0 && cy < y1) ? 1 : 0;
            inside += expected;
            if (count[size_t(j) * W + i] != expected) {
                ++bad;
                ADD_FAILURE() << "pixel (" << i << "," << j << ") covered " << count[size_t(j) * W + i]
                              << " times, expected " << expected;
            }
        }
    }
    EXPECT_EQ(bad, 0);
    EXPECT_EQ(inside, 57L * 43L);  // columns 3..59, rows 2..44
}

// A 64-spoke fan (slivers meeting at a centre that is itself a pixel centre,
// ring vertices partly on pixel centres): no pixel twice; every centre clearly
// inside the polygon once, every one clearly outside never.
TEST(Raster, ManySpokeFanCoversPolygonOnce) {
    const int W = 48, H = 40, N = 64;
    const glm::dvec2 c(20.5, 19.5);
    Rng rng;
    std::vector<glm::dvec2> v{c};
    for (int k = 0; k < N; ++k) {
        const double a = -2.0 * 3.14159265358979323846 * k / N;  // negative angle: counter-clockwise on the y-down picture
        glm::dvec2 p = c + rng(13.0, 16.0) * glm::dvec2(std::cos(a), std::sin(a));
        if (k % 4 == 0) p = glm::floor(p) + 0.5;
        v.push_back(p);
    }
    std::vector<int> tris;
    for (int k = 0; k < N; ++k) tris.insert(tris.end(), {0, 1 + k, 1 + (k + 1) % N});
    const std::vector<int> count = coverage_counts(v, tris, W, H);

    long covered = 0;
    for (int j = 0; j < H; ++j) {
        for (int i = 0; i < W; ++i) {
            const glm::dvec2 p(i + 0.5, j + 0.5);
            // Even-odd point in polygon, and distance to the ring.
            bool in = false;
            double dist = 1e9;
            for (int k = 0; k < N; ++k) {
                const glm::dvec2 a = v[1 + k], b = v[1 + (k + 1) % N];
                if ((a.y > p.y) != (b.y > p.y) && p.x < a.x + (p.y - a.y) * (b.x - a.x) / (b.y - a.y)) in = !in;
                const double t = glm::clamp(glm::dot(p - a, b - a) / glm::dot(b - a, b - a), 0.0, 1.0);
                dist = std::min(dist, glm::length(p - (a + t * (b - a))));
            }
            const int n = count[size_t(j) * W + i];
            covered += n;
            ASSERT_LE(n, 1) << "pixel (" << i << "," << j << ") covered twice";
            if (dist > 1e-6) { ASSERT_EQ(n, in ? 1 : 0) << "pixel (" << i << "," << j << ")"; }
        }
    }
    EXPECT_GT(covered, 500);
}

// Shared edges that pass within ~1e-12 of pixel centres, from endpoints that
// are not exactly representable: plain double edge functions evaluated from
// each triangle's own vertices give such a centre to both triangles or to
// neither; the exact predicate gives it to exactly one.
TEST(Raster, NearlyDegenerateSharedEdgesStayExact) {
    const int W = 64, H = 64;
    Rng rng;
    long checked = 0;
    for (int trial = 0; trial < 2000; ++trial) {
        const glm::dvec2 p1(std::floor(rng(2, 10)) + 0.5, std::floor(rng(2, 10)) + 0.5);
        const glm::dvec2 step(std::floor(rng(1, 6)), std::floor(rng(-5, 6)));
        const int n = 8;
        const glm::dvec2 p2 = p1 + double(n) * step;
        if (p2.x >= W - 1 || p2.y >= H - 1 || p2.y < 1) continue;
        const glm::dvec2 a = p1 + glm::dvec2(rng(-1e-12, 1e-12), rng(-1e-12, 1e-12));
        const glm::dvec2 c = p2 + glm::dvec2(rng(-1e-12, 1e-12), rng(-1e-12, 1e-12));
        const glm::dvec2 side(-step.y, step.x);  // perpendicular to the edge
        const glm::dvec2 mid = 0.5 * (a + c);
        std::vector<glm::dvec2> v = {a, mid + 2.0 * side, c, mid - 2.0 * side};
        std::vector<int> tris = {0, 1, 2, 0, 2, 3};
        // Orient both triangles counter-clockwise on the picture.
        const glm::dvec2 e = v[1] - v[0], f = v[2] - v[0];
        if (e.x * f.y - e.y * f.x > 0) tris = {0, 2, 1, 0, 3, 2};
        const std::vector<int> count = coverage_counts(v, tris, W, H);
        for (int m = 1; m < n; ++m) {  // the centres on the shared edge, away from its ends
            const glm::dvec2 q = p1 + double(m) * step;
            ASSERT_EQ(count[size_t(q.y - 0.5) * W + size_t(q.x - 0.5)], 1) << "trial " << trial << " centre " << m;
            ++checked;
        }
    }
    EXPECT_GT(checked, 5000);
}

TEST(Raster, BackFacesAndZeroAreaDrawNothing) {
    int calls = 0;
    auto frag = [&](int, int, double, double, double) { ++calls; };
    const glm::dvec2 front[3] = {{2, 2}, {2, 20}, {20, 20}};  // counter-clockwise on the picture
    const glm::dvec2 back[3] = {{2, 2}, {20, 20}, {2, 20}};
    const glm::dvec2 flat[3] = {{0.1, 0.1}, {10.1, 20.1}, {20.1, 40.1}};  // nearly collinear
    EXPECT_TRUE(rasterize_triangle(front, 32, 32, frag));
    EXPECT_GT(calls, 0);
    calls = 0;
    EXPECT_FALSE(rasterize_triangle(back, 32, 32, frag));
    const glm::dvec2 line[3] = {{1, 1}, {11, 21}, {21, 41}};  // exactly collinear
    EXPECT_FALSE(rasterize_triangle(line, 32, 32, frag));
    EXPECT_EQ(calls, 0);
    // (0.1,0.1),(10.1,20.1),(20.1,40.1) are not exactly collinear in binary; whatever the
    // exact sign says, the predicate must agree with itself under vertex rotation.
    const glm::dvec2 rot[3] = {flat[1], flat[2], flat[0]};
    int a = 0, b = 0;
    const bool da = rasterize_triangle(flat, 32, 48, [&](int, int, double, double, double) { ++a; });
    const bool db = rasterize_triangle(rot, 32, 48, [&](int, int, double, double, double) { ++b; });
    EXPECT_EQ(da, db);
    EXPECT_EQ(a, b);
}

// ------------------------------------------------------------- near clipping --

namespace {

// Renders mesh `big` (crossing the near plane) and mesh `front` (the same
// visible part, analytically clipped, entirely in front) in phong mode and
// requires the same coverage, depth and colour.
void expect_same_render(const std::vector<glm::dvec3>& big, const std::vector<uint32_t>& big_idx,
                        const std::vector<glm::dvec3>& front, const std::vector<uint32_t>& front_idx) {
    const int W = 64, H = 48;
    const glm::dvec3 n = unit(glm::cross(big[1] - big[0], big[2] - big[0]));
    Scene a = make_scene(big, std::vector<glm::dvec3>(big.size(), n), big_idx);
    Scene b = make_scene(front, std::vector<glm::dvec3>(front.size(), n), front_idx);
    for (Scene* s : {&a, &b}) {
        s->camera.znear = 0.5;
        s->camera.yfov = 0.9;
        s->nodes[2].translation = {0.5, 2.0, 1.0};
        s->material.shininess = 5.0;
    }
    // Exact positions: with the sub-pixel snap the two triangulations of the
    // snapped quad interpolate slightly differently (by ~1e-4, not 1e-9).
    const RefImage ra = render_reference(a, Mode::phong, W, H, 0);
    const RefImage rb = render_reference(b, Mode::phong, W, H, 0);
    long covered = 0;
    for (size_t px = 0; px < ra.covered.size(); ++px) {
        ASSERT_EQ(ra.covered[px], rb.covered[px]) << "pixel " << px % W << "," << px / W;
        if (!ra.covered[px]) continue;
        ++covered;
        EXPECT_NEAR(ra.depth[px], rb.depth[px], 1e-9 * rb.depth[px]);
        EXPECT_GE(ra.depth[px], 0.5 * (1 - 1e-12));
        for (int c = 0; c < 3; ++c) EXPECT_NEAR(ra.color[px][c], rb.color[px][c], 1e-9);
    }
    EXPECT_GT(covered, 300);
    EXPECT_LT(covered, long(W) * H);
}

}  // namespace

// One vertex in front (w = 4), two behind the camera (w = -4); znear = 0.5 so
// the crossing is at t = 3.5/8 along each edge and the clipped vertices are
// exact: the visible part is the triangle A, P_AB, P_AC.
TEST(NearClip, OneVertexInFrontKeepsTheFrontPart) {
    const glm::dvec3 A(0, 1, -4), B(-4, -2, 4), C(4, -2, 4);
    const double t = 3.5 / 8.0;
    const glm::dvec3 PAB = A + t * (B - A), PAC = A + t * (C - A);
    ASSERT_EQ(PAB, glm::dvec3(-1.75, -0.3125, -0.5));
    expect_same_render({A, B, C}, {0, 1, 2}, {A, PAB, PAC}, {0, 1, 2});
}

// Two vertices in front, one behind: the visible part is the quad A, B, P_BC,
// P_CA; the analytic version splits it along the other diagonal than the
// clipper's fan, which must not change coverage.
TEST(NearClip, TwoVerticesInFrontKeepTheQuad) {
    const glm::dvec3 A(-1, 1, -4), B(-1, -1, -4), C(2, 0, 4);
    const double t = 3.5 / 8.0;
    const glm::dvec3 PBC = B + t * (C - B), PCA = A + t * (C - A);
    ASSERT_EQ(PBC.z, -0.5);
    expect_same_render({A, B, C}, {0, 1, 2}, {A, B, PBC, PCA}, {1, 2, 3, 1, 3, 0});
}

TEST(NearClip, EntirelyBehindDrawsNothing) {
    const glm::dvec3 n(0, 0, 1);
    // Behind the camera (w < 0) and between the camera and the near plane (0 < w < znear).
    for (double z : {3.0, -0.05}) {
        Scene s = make_scene({{-1, -1, z}, {1, -1, z}, {0, 1, z}}, {n, n, n}, {0, 1, 2});
        s.camera.znear = 0.1;
        const RefImage r = render_reference(s, Mode::diffuse, 32, 24);
        for (uint8_t c : r.covered) ASSERT_EQ(c, 0) << "z = " << z;
    }
}

// ------------------------------------------------------------------- shading --

// One triangle in the tilted object plane z = 0.3x + 0.2y (so w varies from
// about 3 to 5 and perspective correction matters), equal normals. The mesh
// node is rotated 180 degrees about Z and moved, the camera moved too, so that
// light_obj = (-1,-2,5) and eye_obj = (0,0,4); the pixel centre (xs, ys) looks
// along d_obj = (-(xs-W/2)/f, -(H/2-ys)/f, -1), which hits the plane at
// P = eye + t*d_obj with depth w = t. Every covered pixel must have the
// analytic colour within 1e-9 (for diffuse and gouraud: the vertex colours
// weighted by the object-space barycentric coordinates of P).
TEST(Shading, AnalyticColourAtEveryPixelCentre) {
    const int W = 64, H = 48;
    const glm::dvec3 n(-0.3, -0.2, 1.0), N = unit(n);
    auto on_plane = [](double x, double y) { return glm::dvec3(x, y, 0.3 * x + 0.2 * y); };
    const std::vector<glm::dvec3> P = {on_plane(-3, -2), on_plane(3, -2.5), on_plane(0.5, 3)};
    Scene s = make_scene(P, {N, N, N}, {0, 1, 2});
    s.camera.yfov = 0.9;
    s.nodes[0].translation = {0.5, -0.25, 1};
    s.nodes[1].translation = {0.5, -0.25, -3};
    s.nodes[1].rotation = glm::dquat(0, 0, 0, 1);  // 180 degrees about Z
    s.nodes[2].translation = {1.5, 1.75, 2};
    s.light.color = {1.2, 1.0, 0.8};
    Material& m = s.material;
    m.Ca = {0.2, 0.3, 0.4};
    m.Cd = {0.9, 0.5, 0.1};
    m.Cs = {1.0, 0.9, 0.8};
    m.ka = 0.1, m.kd = 0.6, m.ks = 0.5, m.shininess = 8.0;
    const glm::dvec3 light(-1, -2, 5), eye(0, 0, 4), LC = s.light.color;

    // The seed's formula, written out: R = reflect(-L, N) = 2*(N.L)*N - L.
    auto phong = [&](const glm::dvec3& p, bool spec) {
        const glm::dvec3 L = unit(light - p), V = unit(eye - p);
        const double nl = glm::dot(N, L);
        const glm::dvec3 R = 2.0 * nl * N - L;
        glm::dvec3 I = m.ka * m.Ca + m.kd * m.Cd * std::max(nl, 0.0);
        if (spec) I += m.ks * m.Cs * std::pow(std::max(glm::dot(R, V), 0.0), m.shininess);
        return LC * I;
    };
    const double f = (H / 2.0) / std::tan(0.45);
    for (Mode mode : {Mode::diffuse, Mode::gouraud, Mode::phong}) {
        const RefImage r = render_reference(s, mode, W, H, 0);  // exact positions: analytic values
        const bool spec = mode == Mode::gouraud;
        const glm::dvec3 c[3] = {phong(P[0], spec), phong(P[1], spec), phong(P[2], spec)};
        long covered = 0;
        double max_spec = 0.0, min_w = 1e9, max_w = 0.0;
        for (int j = 0; j < H; ++j) {
            for (int i = 0; i < W; ++i) {
                const size_t px = size_t(j) * W + i;
                const glm::dvec3 d(-(i + 0.5 - W / 2.0) / f, -(H / 2.0 - (j + 0.5)) / f, -1.0);
                const double t = -glm::dot(n, eye) / glm::dot(n, d);
                const glm::dvec3 q = eye + t * d;
                // Barycentric coordinates of q in the triangle (its xy projection is affine).
                const double D = (P[1].x - P[0].x) * (P[2].y - P[0].y) - (P[2].x - P[0].x) * (P[1].y - P[0].y);
                const double b1 = ((q.x - P[0].x) * (P[2].y - P[0].y) - (P[2].x - P[0].x) * (q.y - P[0].y)) / D;
                const double b2 = ((P[1].x - P[0].x) * (q.y - P[0].y) - (q.x - P[0].x) * (P[1].y - P[0].y)) / D;
                const double b0 = 1.0 - b1 - b2;
                const double margin = std::min({b0, b1, b2});
                if (margin > 1e-9) { EXPECT_TRUE(r.covered[px]) << i << "," << j; }
                if (margin < -1e-9) { EXPECT_FALSE(r.covered[px]) << i << "," << j; }
                if (!r.covered[px]) continue;
                ++covered;
                ASSERT_NEAR(r.depth[px], t, 1e-12 * t);
                min_w = std::min(min_w, t), max_w = std::max(max_w, t);
                const glm::dvec3 expected = mode == Mode::phong ? phong(q, true) : b0 * c[0] + b1 * c[1] + b2 * c[2];
                for (int k = 0; k < 3; ++k) ASSERT_NEAR(r.color[px][k], expected[k], 1e-9) << mode_name(mode);
                max_spec = std::max(max_spec, (phong(q, true) - phong(q, false)).x);
            }
        }
        EXPECT_GT(covered, 800) << mode_name(mode);
        EXPECT_GT(max_w - min_w, 1.0);                            // really tilted
        if (mode == Mode::phong) { EXPECT_GT(max_spec, 0.3); }  // the highlight is in view
    }
}

// With equal normals, no specular and a light 5e7 away, L is constant to
// ~1e-7 across the mesh, so per-fragment lighting equals interpolated
// per-vertex lighting.
TEST(Shading, PhongWithFarLightMatchesDiffuse) {
    const glm::dvec3 N(0, 0, 1);
    Scene s = make_scene({{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}}, {N, N, N, N}, {0, 1, 2, 0, 2, 3});
    s.nodes[1].translation = {0.2, 0.1, -3};
    s.nodes[1].rotation = glm::dquat(std::cos(0.15), std::sin(0.15), 0, 0);  // 0.3 rad about X
    s.nodes[2].translation = {1e7, 2e7, 4.5e7};
    s.material.ks = 0.0;
    const RefImage d = render_reference(s, Mode::diffuse, 80, 60);
    const RefImage p = render_reference(s, Mode::phong, 80, 60);
    long covered = 0;
    for (size_t px = 0; px < d.covered.size(); ++px) {
        ASSERT_EQ(d.covered[px], p.covered[px]);
        if (!d.covered[px]) continue;
        ++covered;
        EXPECT_EQ(d.depth[px], p.depth[px]);
        for (int c = 0; c < 3; ++c) EXPECT_NEAR(d.color[px][c], p.color[px][c], 1e-6);
        EXPECT_GT(d.color[px].x, s.material.ka * 1.5);  // lit, not only ambient
    }
    EXPECT_GT(covered, 1000);
}

TEST(Shading, DepthTestNearestWinsAndTiesKeepFirst) {
    const glm::dvec3 n0(0, 0, 1), n1 = unit({0.6, 0, 0.8});
    const glm::dvec3 a(-1, -1, -3), b(1, -1, -3), c(0, 1, -3);
    const glm::dvec3 z(0, 0, 1);
    auto render = [](const Scene& s) { return render_reference(s, Mode::diffuse, 40, 30); };
    // Tie: the same triangle twice with different normals: the first one drawn stays.
    const RefImage tie = render(make_scene({a, b, c, a, b, c}, {n0, n0, n0, n1, n1, n1}, {0, 1, 2, 3, 4, 5}));
    const RefImage first = render(make_scene({a, b, c}, {n0, n0, n0}, {0, 1, 2}));
    // Nearer drawn second wins over the far one.
    const RefImage both = render(make_scene({a, b, c, a + z, b + z, c + z}, {n1, n1, n1, n0, n0, n0}, {0, 1, 2, 3, 4, 5}));
    const RefImage nearer = render(make_scene({a + z, b + z, c + z}, {n0, n0, n0}, {0, 1, 2}));
    for (size_t px = 0; px < tie.covered.size(); ++px) {
        ASSERT_EQ(tie.covered[px], first.covered[px]);
        if (tie.covered[px]) { EXPECT_EQ(tie.color[px], first.color[px]); }
        if (nearer.covered[px]) {
            EXPECT_EQ(both.color[px], nearer.color[px]);
            EXPECT_EQ(both.depth[px], nearer.depth[px]);
        }
    }
}

// The zero-length rule: a light exactly at a vertex gives L = 0 there, which
// must turn the diffuse and specular terms into 0, never NaN.
TEST(Shading, LightAtVertexGivesNoNaN) {
    const glm::dvec3 n(0, 0, 1);
    Scene s = make_scene({{-1, -1, -3}, {1, -1, -3}, {0, 1, -3}}, {n, n, n}, {0, 1, 2});
    s.nodes[2].translation = {1, -1, -3};
    for (Mode mode : {Mode::diffuse, Mode::gouraud, Mode::phong}) {
        const RefImage r = render_reference(s, mode, 40, 30);
        long covered = 0;
        for (size_t px = 0; px < r.covered.size(); ++px) {
            if (!r.covered[px]) continue;
            ++covered;
            for (int c = 0; c < 3; ++c) ASSERT_TRUE(std::isfinite(r.color[px][c])) << mode_name(mode);
            EXPECT_GE(r.color[px].x, s.material.ka * s.material.Ca.x - 1e-12);
        }
        EXPECT_GT(covered, 50);
    }
}

TEST(Reference, ModeNamesAndRgb888) {
    Mode m = Mode::diffuse;
    for (Mode k : {Mode::diffuse, Mode::gouraud, Mode::phong}) {
        ASSERT_TRUE(parse_mode(mode_name(k), &m));
        EXPECT_EQ(m, k);
    }
    EXPECT_FALSE(parse_mode("flat", &m));
    RefImage r;
    r.width = 3, r.height = 1;
    r.color = {{-0.5, 0.5, 2.0}, {1.0 / 255.0, 0.499 / 255.0, 254.5 / 255.0}, {1, 1, 1}};
    r.covered = {1, 1, 0};
    r.depth = {1, 1, 1};
    std::vector<uint8_t> rgb;
    to_rgb888(r, rgb);
    EXPECT_EQ(rgb, (std::vector<uint8_t>{0, 128, 255, 1, 0, 255, 0, 0, 0}));
}

// ------------------------------------------------------------------- metrics --

TEST(Metrics, HandMadeImagesGiveExactStats) {
    // 4x2 pixels: four covered by both with known errors, one test-only, two
    // ref-only, one by neither. Differences at the other pixels must not count.
    const int W = 4, H = 2;
    std::vector<uint8_t> t(W * H * 3, 100), r(W * H * 3, 100);
    const std::vector<uint8_t> tc = {1, 1, 1, 1, 1, 0, 0, 0}, rc = {1, 1, 1, 1, 0, 1, 1, 0};
    // px0 exact; px1 (+1,0,0); px2 (-2,0,+1); px3 (0,+5,-3); px4..7 garbage.
    t[3] = 101;
    t[6] = 98, t[8] = 101;
    t[10] = 105, t[11] = 97;
    for (int k = 12; k < 24; ++k) t[k] = uint8_t(7 * k);
    const ErrorStats s = compare_images(W, H, t, tc, r, rc);
    EXPECT_EQ(s.width, 4);
    EXPECT_EQ(s.height, 2);
    EXPECT_EQ(s.covered_both, 4);
    EXPECT_EQ(s.only_test, 1);
    EXPECT_EQ(s.only_ref, 2);
    EXPECT_EQ(s.max_abs, 5);
    EXPECT_DOUBLE_EQ(s.mean_abs, 12.0 / 12.0);                          // (0 + 1 + 3 + 8) / 12 samples
    EXPECT_NEAR(s.psnr_db, 10.0 * std::log10(65025.0 / (40.0 / 12.0)), 1e-12);  // squares 0+1+5+34
    EXPECT_DOUBLE_EQ(s.share_over1, 0.5);                               // px2, px3
    EXPECT_DOUBLE_EQ(s.share_exact, 0.25);                              // px0
    EXPECT_FALSE(format_stats(s).empty());
    EXPECT_EQ(format_stats(s).find('\n'), std::string::npos);

    const ErrorStats same = compare_images(W, H, r, rc, r, rc);
    EXPECT_EQ(same.psnr_db, 99.0);
    EXPECT_EQ(same.max_abs, 0);
    EXPECT_EQ(same.share_exact, 1.0);
    EXPECT_THROW(compare_images(W, H, t, tc, r, std::vector<uint8_t>(3)), std::invalid_argument);

    // Heat map classes: 0 black, 1 blue, 2 green, 3-4 yellow, >=5 red, one-sided magenta, neither grey.
    std::vector<uint8_t> a(W * H * 3, 50), b(W * H * 3, 50), hm;
    const int err[5] = {0, 1, 2, 4, 9};
    for (int px = 0; px < 5; ++px) b[px * 3 + 1] = uint8_t(50 + err[px]);
    error_heatmap(W, H, a, {1, 1, 1, 1, 1, 1, 0, 0}, b, {1, 1, 1, 1, 1, 0, 1, 0}, hm);
    const std::vector<uint8_t> expect = {0, 0, 0, 0, 0, 255, 0, 255, 0, 255, 255, 0,
                                         255, 0, 0, 255, 0, 255, 255, 0, 255, 64, 64, 64};
    EXPECT_EQ(hm, expect);
}

// -------------------------------------------------------------------- images --

TEST(Image, PngRoundTripAndAtomicWrite) {
    const std::string path = testing::TempDir() + "qr_test_reference.png";
    const int W = 7, H = 5;
    std::vector<uint8_t> rgb(W * H * 3);
    for (size_t k = 0; k < rgb.size(); ++k) rgb[k] = uint8_t(k * 37 + 11);
    write_png(path, W, H, rgb.data());
    EXPECT_FALSE(std::ifstream(path + ".tmp").good());
    int w = 0, h = 0;
    std::vector<uint8_t> back;
    ASSERT_TRUE(read_png(path, &w, &h, back));
    EXPECT_EQ(w, W);
    EXPECT_EQ(h, H);
    EXPECT_EQ(back, rgb);
    std::remove(path.c_str());
    std::string err;
    EXPECT_FALSE(read_png(path, &w, &h, back, &err));
    EXPECT_EQ(err.rfind(path + ": ", 0), 0u) << err;

    const std::string bad = testing::TempDir() + "no_such_dir_qr/x.png";
    try {
        write_png(bad, W, H, rgb.data());
        FAIL() << "no exception";
    } catch (const std::runtime_error& e) {
        const std::string msg = e.what();
        EXPECT_EQ(msg.rfind(bad + ": ", 0), 0u) << msg;
        EXPECT_EQ(msg.find('\n'), std::string::npos);
    }
}

TEST(Image, Rgb565RoundingAndRawFile) {
    // 565 -> 888 -> 565 is the identity, and 888 -> 565 picks the nearest level.
    for (unsigned v = 0; v < 65536; ++v) {
        const uint16_t px = uint16_t(v);
        std::vector<uint8_t> rgb;
        rgb565_to_rgb888(&px, 1, rgb);
        ASSERT_EQ(rgb888_to_rgb565(rgb[0], rgb[1], rgb[2]), px);
    }
    for (int c = 0; c < 256; ++c) {
        const uint16_t px = rgb888_to_rgb565(uint8_t(c), uint8_t(c), uint8_t(c));
        const int r5 = px >> 11, g6 = (px >> 5) & 63;
        for (int k = 0; k < 32; ++k) ASSERT_LE(std::abs(r5 * 255 - c * 31), std::abs(k * 255 - c * 31));
        for (int k = 0; k < 64; ++k) ASSERT_LE(std::abs(g6 * 255 - c * 63), std::abs(k * 255 - c * 63));
    }
    const std::string path = testing::TempDir() + "qr_test_reference.raw";
    const uint16_t fb[2] = {0x1234, 0xABCD};
    write_raw_rgb565_le(path, 2, 1, fb);
    std::ifstream in(path, std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_EQ(bytes, std::string("\x34\x12\xCD\xAB", 4));
    std::remove(path.c_str());
}
