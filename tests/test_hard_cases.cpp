// Numerical stability on hard cases (issue 3): each case states the output it
// must produce and asserts it, against the double reference where one applies.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "convert.h"
#include "metrics.h"
#include "reference.h"
#include "shaders_cpp/gouraud.h"
#include "shaders_cpp/lighting.h"
#include "shaders_cpp/phong.h"
#include "simulate.h"
#include "test_scenes.h"

namespace {

using namespace qr::host;


// A unit vector in the lighting's format (Q1.14).
qr::Vec3s unit(glm::dvec3 v) {
    v = glm::normalize(v);
    return {int16_t(std::lround(v.x * 16384)), int16_t(std::lround(v.y * 16384)), int16_t(std::lround(v.z * 16384))};
}

// Q16 levels (what the shaders compute) to 8-bit levels as a double.
double levels(int32_t q16) { return (q16 - 32768) / 65536.0; }

// A material with every term distinguishable: ambient 0.1, diffuse 0.5, specular 0.4 (grey).
std::unique_ptr<ConvertedScene> material_scene(double shininess, double lc = 1.0, double ka = 0.1, double kd = 0.5,
                                               double ks = 0.4) {
    Scene s = qr::test::plane_scene(64);
    qr::test::add_triangle(s.mesh, {-10, -10, 0}, {10, -10, 0}, {0, 10, 0});
    s.material = {glm::dvec3(1.0), glm::dvec3(1.0), glm::dvec3(1.0), ka, kd, ks, shininess};
    s.light.color = glm::dvec3(lc);
    return convert_scene(s);
}

ErrorStats against_reference(const Scene& s, Mode mode, int size, SimFrame* out = nullptr) {
    auto c = convert_scene(s);
    SimFrame f = simulate(*c, shading_of(mode), PixelFormat::rgb888, size, size);
    const RefImage r = render_reference(s, mode, size, size);
    std::vector<uint8_t> rgb;
    to_rgb888(r, rgb);
    if (out) *out = f;
    return compare_images(size, size, f.rgb888, f.covered, rgb, r.covered);
}

void expect_targets(const Scene& s, const std::string& what, int max_coverage_diff = 8) {
    for (Mode m : {Mode::diffuse, Mode::gouraud, Mode::phong}) {
        const ErrorStats e = against_reference(s, m, 240);
        SCOPED_TRACE(what + " " + mode_name(m) + ": " + format_stats(e));
        EXPECT_GT(e.covered_both, 1000);
        EXPECT_LE(e.max_abs, 1);
        EXPECT_GE(e.psnr_db, m == Mode::phong ? 55.0 : 58.0);
        EXPECT_LE(e.only_test + e.only_ref, max_coverage_diff);
    }
}

// phong_light's shortcut (a component of d at least spec_end_d_q14: spec 0
// without the squares and the lookup) against the plain form it replaced, for
// random unit N, L, V (and d near the cut-off in every direction), shininess
// from 1 to 10000, the light behind the surface either way; and
// specular_cut_by_signs (the same cut before V, from E's signs) never cutting
// a highlight.
TEST(HardCase, SpecularCutOffGivesThePlainFormsBits) {
    std::mt19937 rng(31);
    std::normal_distribution<double> g(0.0, 1.0);
    auto random_unit = [&]() { return unit(glm::dvec3(g(rng), g(rng), g(rng))); };
    for (double sh : {1.0, 5.0, 30.0, 100.0, 1000.0, 10000.0})
        for (const bool behind : {false, true}) {
            auto c = material_scene(sh);
            qr::FixedMaterial fm = c->fixed.meshes[0].material;
            fm.specular_behind = behind;
            const qr::MaterialLevels m = qr::material_levels(fm);
            ASSERT_LE(m.spec_end_d_q14, 23171);
            int cuts = 0;
            for (int i = 0; i < 200000; ++i) {
                const qr::Vec3s n = random_unit(), l = random_unit();
                qr::Vec3s v = random_unit();
                if (i & 1) {  // V near R, |R - V| near the table's end
                    const int32_t k = 2 * qr::n_dot_l_q14(n, l);
                    const glm::dvec3 r(((k * n.x) >> 14) - l.x, ((k * n.y) >> 14) - l.y, ((k * n.z) >> 14) - l.z);
                    const glm::dvec3 off(g(rng), g(rng), g(rng));
                    const double want = m.pow_end_d_q14 * (0.9 + 0.2 * (rng() % 1000) / 1000.0);
                    v = unit(r / 16384.0 + off / glm::length(off) * want / 16384.0);
                }
                const int32_t nl = qr::n_dot_l_q14(n, l);
                uint32_t spec = 0;
                if (nl > 0 || m.specular_behind) {
                    const int32_t k = 2 * nl;
                    spec = qr::pow_lookup_u(*m.pow, qr::u_from_d(((k * n.x) >> 14) - l.x - v.x, ((k * n.y) >> 14) - l.y - v.y,
                                                                 ((k * n.z) >> 14) - l.z - v.z));
                }
                int32_t want[3], got[3];
                qr::compose(m, nl, spec, want);
                qr::phong_light(m, n, l, v, nl, true, got);
                for (int j = 0; j < 3; ++j) ASSERT_EQ(got[j], want[j]) << "s " << sh << " i " << i;
                // The cut decided from E = eye - P's signs: where it holds, the
                // colour with V = normalize_q14(E) has no specular term. E along
                // V at any magnitude, a component zeroed now and then.
                const int mag = static_cast<int>(rng() % 17);
                qr::Vec3i e{v.x * (1 << mag) + static_cast<int32_t>(rng() % 7) - 3, v.y * (1 << mag), v.z * (1 << mag)};
                if (i % 5 == 0) (i % 3 == 0 ? e.x : i % 3 == 1 ? e.y : e.z) = 0;
                if ((nl > 0 || m.specular_behind) && qr::specular_cut_by_signs(m, n, l, nl, e)) {
                    int32_t cut[3], full[3];
                    qr::compose(m, nl, 0, cut);
                    qr::phong_light(m, n, l, qr::normalize_q14(e), nl, true, full);
                    for (int j = 0; j < 3; ++j) ASSERT_EQ(full[j], cut[j]) << "s " << sh << " i " << i;
                    ++cuts;
                }
            }
            if (sh >= 100) EXPECT_GT(cuts, 10000) << "s " << sh;  // exercised (a table ending at |d| > 1.4 never cuts)
        }
}

// 1. Grazing light: N.L a few units either side of 0.
TEST(HardCase, GrazingLightNeverNegativeAndNoHighlightFromBehind) {
    auto c = material_scene(100);
    const qr::MaterialLevels m = qr::material_levels(c->fixed.meshes[0].material);
    const qr::Vec3s n = unit({0, 0, 1});
    for (int units = -4; units <= 4; ++units) {
        // L with a z component of `units` in Q14 (N.L = units).
        const int16_t lz = int16_t(units);
        const int16_t lx = int16_t(std::lround(std::sqrt(16384.0 * 16384.0 - double(lz) * lz)));
        const qr::Vec3s l{lx, 0, lz};
        // V exactly along reflect(-L, N): a light in front would put the peak here.
        const qr::Vec3s v{int16_t(-lx), 0, lz};
        int32_t rgb[3];
        qr::phong_light(m, n, l, v, true, rgb);
        for (int k = 0; k < 3; ++k) {
            EXPECT_GE(rgb[k], m.ambient[k]) << units;
            if (units <= 0) EXPECT_EQ(rgb[k], m.ambient[k]) << "light behind or in the plane: ambient only, " << units;
            else EXPECT_LE(levels(rgb[k]), (0.1 + 0.5 + 0.4) * 255 + 0.01);
        }
    }
}

// 2. Peak highlight: R.V exactly 1 and just below.
TEST(HardCase, PeakHighlightExactlyOneAndJustBelow) {
    for (double sh : {100.0, 127.0, 255.0, 1000.0}) {
        auto c = material_scene(sh);
        const qr::MaterialLevels m = qr::material_levels(c->fixed.meshes[0].material);
        const qr::Vec3s z = unit({0, 0, 1});
        int32_t rgb[3];
        qr::phong_light(m, z, z, z, true, rgb);  // N = L = V: R.V = 1 exactly, d = 0
        // The full colour, 255 levels, within the scaling's rounding (MaterialLevels, 15 bits).
        EXPECT_NEAR(levels(rgb[0]), 255.0, 0.02) << sh;
        // Tilt V until R.V is just below 1: within half a level of x^s.
        for (double a : {1e-4, 1e-3, 3e-3, 1e-2}) {
            const glm::dvec3 vd(std::sin(a), 0, std::cos(a));
            qr::phong_light(m, z, z, unit(vd), true, rgb);
            const double expect = 0.1 + 0.5 + 0.4 * std::pow(std::cos(a), sh);
            EXPECT_NEAR(levels(rgb[0]), expect * 255, 0.5) << "s " << sh << " angle " << a;
        }
    }
}

// 2b. The same peak reached through the fragment program's normalisation
// (phong.h, the exact program): N, L and V arrive unnormalised
// (interpolated) at any magnitude and are each normalised to Q1.14
// (normalize_q14: components within 2^-12.8); the specular power is taken of
// u = |2 (N.L) N - L - V|^2 / 2, whose error is |d| times the vectors', so it
// stays small where x^s is steepest (lighting.h). Stated outcome, for the
// specular term alone (Ks = 0.4) against the exact value from the same
// integer vectors, magnitudes 2^8 to 2^28: within a quarter level at the
// scene's s = 100, within one level at s = 1000 (with the pow table's own
// error included).
void peak_through_normalisation(double shininess, double bound) {
    auto c = material_scene(shininess, 1.0, 0.0, 0.0, 0.4);  // specular alone
    qr::Uniforms u{};
    u.material = qr::material_levels(c->fixed.meshes[0].material);
    std::mt19937 rng(5);
    std::normal_distribution<double> g;
    std::uniform_int_distribution<int> bits(8, 28);
    double worst = 0;
    for (int i = 0; i < 200000; ++i) {
        const glm::dvec3 vd = glm::normalize(glm::dvec3(g(rng), g(rng), std::fabs(g(rng)) + 0.5));
        const glm::dvec3 ld = glm::normalize(glm::dvec3(g(rng), g(rng), std::fabs(g(rng)) + 0.5));
        // N = the half vector, tilted by up to 0.05 rad: R.V from 1 down to about cos 0.1.
        const glm::dvec3 nd = glm::normalize(glm::normalize(vd + ld) + 0.05 * glm::dvec3(g(rng), g(rng), g(rng)) / 1.7);
        const auto scaled = [&](glm::dvec3 d) {
            const double k = std::ldexp(1.0, bits(rng)) - 1;
            return qr::Vec3i{int32_t(std::lround(d.x * k)), int32_t(std::lround(d.y * k)), int32_t(std::lround(d.z * k))};
        };
        const qr::Vec3i ni = scaled(nd), li = scaled(ld), vi = scaled(vd);
        const auto exact_dir = [](qr::Vec3i v) { return glm::normalize(glm::dvec3(v.x, v.y, v.z)); };
        const glm::dvec3 ne = exact_dir(ni), le = exact_dir(li), ve = exact_dir(vi);
        if (glm::dot(ne, le) <= 0.01) continue;
        const uint32_t v[9] = {uint32_t(ni.x), uint32_t(ni.y), uint32_t(ni.z), uint32_t(li.x), uint32_t(li.y),
                               uint32_t(li.z), uint32_t(vi.x), uint32_t(vi.y), uint32_t(vi.z)};
        int32_t rgb[3];
        qr::PhongFrag<1>::shade(u, {}, v, rgb);  // 8-bit levels, truncated: compare the Q16 value instead
        int32_t q16[3];
        qr::phong_light(u.material, qr::normalize_q14(ni), qr::normalize_q14(li), qr::normalize_q14(vi), true, q16);
        EXPECT_EQ(rgb[0], q16[0] >> 16);
        const double rv = glm::dot(glm::reflect(-le, ne), ve);
        const double expect = 0.4 * std::pow(std::max(rv, 0.0), shininess) * 255;
        worst = std::max(worst, std::fabs(levels(q16[0]) - expect));
    }
    EXPECT_LE(worst, bound) << "s = " << shininess;
    EXPECT_GT(worst, 0.0) << "s = " << shininess;  // the sweep reached the peak's slope at all
}

TEST(HardCase, PeakHighlightThroughNormalisation) {
    peak_through_normalisation(100.0, 0.25);
    peak_through_normalisation(1000.0, 1.0);
}

// 3. Zero-length vectors.
TEST(HardCase, LightExactlyAtAVertexGivesAmbientThere) {
    Scene s = qr::test::plane_scene(128);
    qr::test::add_triangle(s.mesh, {-40, -40, 0}, {40, -40, 0}, {0, 40, 0});
    s.nodes[s.light.node].translation = {0, 40, 0};  // on the third vertex
    auto c = convert_scene(s);
    // Per vertex, L = 0 at that vertex: the defined output is the ambient term.
    qr::Uniforms u{};
    u.light_in_object = {0, 40 << c->fixed.length_frac, 0};
    u.eye_in_object = {0, 0, 64 << c->fixed.length_frac};
    u.material = qr::material_levels(c->fixed.meshes[0].material);
    const qr::VertexIn top{c->fixed.meshes[0].positions[2], c->fixed.meshes[0].normals[2]};
    qr::GouraudShader::VertexData v;
    qr::GouraudShader::vertex(u, top, v);
    for (int k = 0; k < 3; ++k) EXPECT_EQ(v.rgb[k], u.material.ambient[k]);
    // And the image matches the reference (same zero rule) everywhere.
    for (Mode m : {Mode::diffuse, Mode::gouraud, Mode::phong}) {
        const ErrorStats e = against_reference(s, m, 128);
        EXPECT_LE(e.max_abs, 1) << mode_name(m) << " " << format_stats(e);
    }
}

TEST(HardCase, CameraExactlyAtAVertex) {
    // The eye on a vertex of the bunny: every triangle using that vertex has
    // the eye in its plane, so it is seen edge-on and draws nothing (and its
    // V = 0 there is never interpolated); the near plane clips what is close;
    // the rest of the mesh renders as the reference does.
    Scene s = load_gltf_scene(qr::test::default_scene_path());
    const glm::dvec3 v = s.mesh.positions[s.mesh.indices[0]];
    s.nodes[s.camera.node].translation = v + glm::dvec3(0, 0, 0);  // object frame = scene frame here
    s.nodes[s.camera.node].rotation = glm::dquat(1, 0, 0, 0);
    s.camera.znear = 0.05;
    ASSERT_EQ(s.nodes[s.mesh_node].parent, s.nodes[s.camera.node].parent);
    for (Mode m : {Mode::gouraud, Mode::phong}) {
        SimFrame f;
        const ErrorStats e = against_reference(s, m, 240, &f);
        EXPECT_GT(e.covered_both, 500) << mode_name(m);
        EXPECT_LE(e.max_abs, 1) << mode_name(m) << " " << format_stats(e);
        EXPECT_LE(e.only_test + e.only_ref, 8) << format_stats(e);
    }
}

TEST(HardCase, NormalInterpolatedThroughZero) {
    // Normals +z, -z, +z: the interpolated N is (0, 0, 1 - 2 l1) and passes
    // through zero on the line l1 = 1/2, where the seed's model jumps from lit
    // (N = +z) to ambient only (N = -z faces away from the light). The stated
    // output: within one level of the reference at every pixel centre farther
    // than 1/16 pixel from that line; on the line, either side's value (never
    // below ambient, never NaN or garbage); exactly on it N = 0: ambient only.
    Scene s = qr::test::plane_scene(128);
    Mesh& m = s.mesh;
    qr::test::add_triangle(m, {-50, -40, 0}, {50, -40, 0}, {0, 50, 0});
    m.normals[0] = {0, 0, 1};
    m.normals[1] = {0, 0, -1};
    m.normals[2] = {0, 0, 1};
    s.material = {glm::dvec3(1.0), glm::dvec3(1.0), glm::dvec3(1.0), 0.2, 0.5, 0.3, 100};
    SimFrame f;
    against_reference(s, Mode::phong, 128, &f);
    const RefImage r = render_reference(s, Mode::phong, 128, 128);
    std::vector<uint8_t> rgb;
    to_rgb888(r, rgb);
    // Screen vertices (1 unit = 1 pixel, origin at the centre, y down).
    const glm::dvec2 v0(64 - 50, 64 + 40), v1(64 + 50, 64 + 40), v2(64, 64 - 50);
    const double area = (v1.x - v0.x) * (v2.y - v0.y) - (v2.x - v0.x) * (v1.y - v0.y);
    const double grad = std::hypot(v2.y - v0.y, v2.x - v0.x) / std::fabs(area);  // |d l1 / d pixel|
    const int ambient = int(std::lround(0.2 * 255));
    long far_pixels = 0;
    for (int y = 0; y < 128; ++y)
        for (int x = 0; x < 128; ++x) {
            const int i = y * 128 + x;
            if (!f.covered[i] || !r.covered[i]) continue;
            const glm::dvec2 c(x + 0.5, y + 0.5);
            const double l1 = ((c.x - v0.x) * (v2.y - v0.y) - (v2.x - v0.x) * (c.y - v0.y)) / area;
            const double dist = std::fabs(l1 - 0.5) / grad;
            ASSERT_GE(f.rgb888[3 * i], ambient - 1) << x << "," << y;
            if (dist < 1.0 / 16) continue;
            ++far_pixels;
            for (int k = 0; k < 3; ++k) ASSERT_LE(std::abs(f.rgb888[3 * i + k] - rgb[3 * i + k]), 1) << x << "," << y;
        }
    EXPECT_GT(far_pixels, 4000);
    // Exactly zero: ambient only.
    int32_t out[3];
    const qr::Vec3s z = unit({0, 0, 1});
    auto cs = convert_scene(s);
    const qr::MaterialLevels ml = qr::material_levels(cs->fixed.meshes[0].material);
    qr::phong_light(ml, {0, 0, 0}, z, z, true, out);
    EXPECT_EQ(out[0], ml.ambient[0]);
    EXPECT_EQ(out[0] >> 16, ambient);
}

// 4. Light inside the bunny, very far and very near.
TEST(HardCase, LightInsideFarAndNear) {
    const Scene base = load_gltf_scene(qr::test::default_scene_path());
    struct L {
        const char* name;
        glm::dvec3 p;
    };
    // The bunny's top is near y = 9.65 (object = scene frame here); 1e-2 above a surface point.
    const glm::dvec3 top = base.mesh.positions[0];
    for (const L& l : {L{"inside", {0, 4, 0}}, L{"far 1e4", {0, 1e4, 0}}, L{"far 1e4 side", {7e3, 7e3, 0}},
                       L{"near 1e-2", top + glm::dvec3(0, 0, 1e-2)}}) {
        Scene s = base;
        Pose p;
        p.set_light = true;
        p.light = l.p;
        apply_pose(s, p);
        expect_targets(s, l.name);
    }
}

// 4b. Far along the diagonal: every component of L near the 15 bits the
// frame's scale allows, so |L|^2 near 3 2^30 (above INT32_MAX: fuzz_raster
// found the sum overflowing). Distances a quarter octave apart, so one of
// them puts the components within 2^-1/4 of the top of the scale.
TEST(HardCase, LightFarAlongTheDiagonal) {
    const Scene base = load_gltf_scene(qr::test::default_scene_path());
    for (int q = 0; q < 4; ++q) {
        const double k = 5e3 * std::exp2(q / 4.0);
        Scene s = base;
        Pose p;
        p.set_light = true;
        p.light = {k, k, k};
        apply_pose(s, p);
        expect_targets(s, "diagonal " + std::to_string(k));
    }
}

// 5. Scale: the same scene scaled by 1e-3 and 1e3 (light and camera alike).
Scene scaled(Scene s, double k) {
    for (auto& p : s.mesh.positions) p *= k;
    for (auto& n : s.nodes) n.translation *= k;
    s.camera.znear *= k;
    return s;
}

TEST(HardCase, ScaleInvariance) {
    const Scene base = load_gltf_scene(qr::test::default_scene_path());
    auto c1 = convert_scene(base);
    const SimFrame ref_frame = simulate(*c1, qr::Shading::phong, PixelFormat::rgb888, 240, 240);
    for (double k : {1e-3, 1e3}) {
        const Scene s = scaled(base, k);
        expect_targets(s, "scale " + std::to_string(k));
        auto c = convert_scene(s);
        const SimFrame f = simulate(*c, qr::Shading::phong, PixelFormat::rgb888, 240, 240);
        const ErrorStats e = compare_images(240, 240, f.rgb888, f.covered, ref_frame.rgb888, ref_frame.covered);
        EXPECT_LE(e.max_abs, 1) << "against scale 1: " << format_stats(e);
        EXPECT_LE(e.only_test + e.only_ref, 8);
        // The host picked another length scale: about log2(k) apart.
        EXPECT_NEAR(c1->fixed.length_frac - c->fixed.length_frac, std::log2(k), 1.0);
    }
}

TEST(HardCase, RangeNoFormatCanHoldIsRefused) {
    Scene s = load_gltf_scene(qr::test::default_scene_path());
    Pose p;
    p.set_light = true;
    p.light = {0, 1e12, 0};
    apply_pose(s, p);
    try {
        convert_scene(s);
        FAIL() << "a light 1e12 away from a 10-unit mesh was accepted";
    } catch (const ConvertError& e) {
        EXPECT_NE(std::string(e.what()).find("does not fit"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("light"), std::string::npos) << e.what();
    }
}

// 6. Near plane, vertices behind the camera, large w ratio.
TEST(HardCase, LargeWRatioIsPerspectiveCorrect) {
    // A floor from 0.5 to 200 units in front of the camera (w ratio 400), lit per fragment.
    Scene s = qr::test::plane_scene(128);
    s.camera.znear = 0.25;
    qr::test::add_triangle(s.mesh, {-100, -8, 63.5}, {100, -8, 63.5}, {0, -8, -136}, {0, 1, 0});
    s.nodes[s.light.node].translation = {5, 10, 30};
    for (Mode m : {Mode::diffuse, Mode::gouraud, Mode::phong}) {
        SimFrame f;
        const ErrorStats e = against_reference(s, m, 128, &f);
        EXPECT_GT(e.covered_both, 3000) << mode_name(m);
        EXPECT_LE(e.max_abs, 1) << mode_name(m) << " " << format_stats(e);
        // The programs for a w ratio this large: the 64-bit perspective colour
        // (vertex_colour.h, Frag<2>), phong's exact program (Frag<1>).
        EXPECT_GE(f.stats.variant[m == Mode::phong ? 1 : 2], 1u) << "expected a triangle with its w ratio's program";
    }
}

// 6b. A w ratio past 2^15 (fuzz_raster: the camera inside a large mesh, znear
// 1): the far corner's weight r_1 = w_0 / w_1 rounds to 0, so the corners' D
// are 0 and 2, the ends of the range where Newton's 1/D converges, and the
// plane's rounding steps D past them. At D = -347 (the finding) or as far past
// 2, with N = 0 there, the colour is the reference corner's c_0, exactly: the
// steps grew r past 2^63 before D was held inside (0, 2).
TEST(HardCase, PerspectiveColourDenominatorPastItsRange) {
    const int32_t colour[3][3] = {{100 << 16, 80 << 16, 60 << 16}, {200 << 16, 10 << 16, 0}, {50 << 16, 250 << 16, 9 << 16}};
    const uint32_t w[3] = {1, 1u << 20, 1};
    qr::TriangleIn t{};
    for (int k = 0; k < 3; ++k) {
        const qr::Recip rw = qr::recip(w[k]);
        t.attr[k] = colour[k], t.w[k] = static_cast<int32_t>(w[k]), t.rw[k] = rw.m, t.rw_shift[k] = rw.shift;
    }
    t.clipped = true;
    qr::ColourTriangle tri;
    qr::Corners corners;
    const qr::Uniforms u{};
    ASSERT_EQ(tri.setup(u, t, corners), 2);  // the 64-bit program
    EXPECT_EQ(corners.v[1][3], 0);           // D at the far corner
    EXPECT_EQ(corners.v[0][3], 2 << 28);     // and at the others
    EXPECT_EQ(tri.perspective.steps, 30);
    for (const int32_t d : {-347, (2 << 28) + 347}) {
        const uint32_t v[4] = {0, 0, 0, static_cast<uint32_t>(d)};
        int32_t rgb[3];
        qr::ColourFrag<2>::shade(u, tri.perspective, v, rgb);
        for (int c = 0; c < 3; ++c) EXPECT_EQ(rgb[c], colour[0][c] >> 16) << "D " << d << " channel " << c;
    }
}

// 6c. Corners of one colour (the ambient term alone): the flat program, whose
// pixel is that colour exactly, whatever the w ratio; one unit of difference
// in one channel and the triangle is interpolated again.
TEST(HardCase, OneColourAtEveryCornerIsFlat) {
    int32_t colour[3][3] = {{(37 << 16) + 5, 200 << 16, 1 << 15}, {(37 << 16) + 5, 200 << 16, 1 << 15},
                            {(37 << 16) + 5, 200 << 16, 1 << 15}};
    const uint32_t w[3] = {1, 1u << 20, 7};
    qr::TriangleIn t{};
    for (int k = 0; k < 3; ++k) {
        const qr::Recip rw = qr::recip(w[k]);
        t.attr[k] = colour[k], t.w[k] = static_cast<int32_t>(w[k]), t.rw[k] = rw.m, t.rw_shift[k] = rw.shift;
    }
    t.clipped = true;
    const qr::Uniforms u{};
    {
        qr::ColourTriangle tri;
        qr::Corners corners;
        ASSERT_EQ(tri.setup(u, t, corners), 3);
        int32_t rgb[3];
        qr::ColourFrag<3>::shade(u, tri.flat, nullptr, rgb);
        EXPECT_EQ(rgb[0], 37);
        EXPECT_EQ(rgb[1], 200);
        EXPECT_EQ(rgb[2], 0);
    }
    colour[1][2] += 1;
    qr::ColourTriangle tri;
    qr::Corners corners;
    EXPECT_EQ(tri.setup(u, t, corners), 2);  // this w ratio's program
    // And on the bunny: a mode's frame has flat triangles (the dark side).
    Scene s = load_gltf_scene(qr::test::default_scene_path());
    for (Mode m : {Mode::diffuse, Mode::gouraud}) {
        SimFrame f;
        const ErrorStats e = against_reference(s, m, 240, &f);
        EXPECT_GE(f.stats.variant[3], f.stats.rasterized / 4) << mode_name(m);
        EXPECT_LE(e.max_abs, 1) << mode_name(m) << " " << format_stats(e);
    }
}

TEST(HardCase, VerticesBehindTheCamera) {
    Scene s = qr::test::plane_scene(128);
    qr::test::add_triangle(s.mesh, {-60, -10, 200}, {60, -10, 200}, {0, -10, -100}, {0, 1, 0});
    for (Mode m : {Mode::diffuse, Mode::phong}) {
        SimFrame f;
        const ErrorStats e = against_reference(s, m, 128, &f);
        EXPECT_GE(f.stats.clipped, 1u);
        EXPECT_LE(e.max_abs, 1) << format_stats(e);
        EXPECT_LE(e.only_test + e.only_ref, 4) << format_stats(e);
    }
}

// 7. Guard band and huge triangles: no overflow, no crack, no double hit.
TEST(HardCase, TrianglesManyTimesTheScreenTileItOnce) {
    const int size = 128;
    for (double half : {1100.0, 5000.0, 60000.0}) {  // just beyond the guard band, and far beyond
        Scene s = qr::test::plane_scene(size);
        s.mesh = qr::test::jittered_grid(5, 5, half, 0.2, 3);
        auto c = convert_scene(s);
        const SimFrame f = simulate(*c, qr::Shading::phong, PixelFormat::rgb888, size, size);
        long covered = 0;
        for (uint8_t b : f.covered) covered += b;
        EXPECT_EQ(covered, size * size) << half;
        EXPECT_EQ(f.stats.fragments, uint32_t(size * size)) << half;
    }
}

TEST(HardCase, DegenerateTrianglesDrawNothing) {
    Scene s = qr::test::plane_scene(64);
    Mesh& m = s.mesh;
    qr::test::add_triangle(m, {-10, -10, 0}, {10, 10, 0}, {0, 0, 0});  // collinear
    qr::test::add_triangle(m, {5, 5, 0}, {5, 5, 0}, {20, 5, 0});       // repeated vertex
    qr::test::add_triangle(m, {-20, 0, 0}, {20, 0.001, 0}, {-20, 0.002, 0});  // sub-pixel sliver
    m.positions.push_back({0, 0, 0});  // keep the mesh non-empty in extent
    m.normals.push_back({0, 0, 1});
    auto c = convert_scene(s);
    const SimFrame f = simulate(*c, qr::Shading::phong, PixelFormat::rgb888, 64, 64);
    EXPECT_LE(f.stats.fragments, 1u);
    EXPECT_EQ(f.stats.rasterized + f.stats.culled, f.stats.triangles);
}

// 8. Colour saturation clamps, never wraps.
TEST(HardCase, SaturationClampsNeverWraps) {
    Scene s = load_gltf_scene(qr::test::default_scene_path());
    s.material.ka = 0.6, s.material.kd = 0.9, s.material.ks = 0.8;  // sum 2.3
    s.light.color = {3.0, 2.5, 4.0};                                // brighter than white
    expect_targets(s, "saturated");
    auto c = convert_scene(s);
    const SimFrame f = simulate(*c, qr::Shading::phong, PixelFormat::rgb888, 240, 240);
    long saturated = 0;
    for (size_t i = 0; i < f.covered.size(); ++i)
        if (f.covered[i]) {
            // Ambient alone is 0.6 * Ca * LC > 1 in every channel: every covered pixel is 255.
            ASSERT_EQ(f.rgb888[3 * i + 2], 255) << i;
            ++saturated;
        }
    EXPECT_GT(saturated, 10000);
    s.light.color = {40, 40, 40};
    EXPECT_THROW(convert_scene(s), ConvertError);
}

}  // namespace
