// The fragment programs against double arithmetic, one triangle at a time:
// corner values from the shader's own setup, interpolated in double (what the
// rasterizer's planes do, within their stated error), shaded, and compared
// with the seed's model evaluated exactly: perspective-correct N, L, V
// normalised per fragment (shaders_cpp/phong.h, vertex_colour.h).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include "pow_table_gen.h"
#include "qraster/fixmath.h"
#include "shaders_cpp/phong.h"

namespace {

struct Dvec {
    double x, y, z;
};
Dvec operator+(Dvec a, Dvec b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
Dvec operator-(Dvec a, Dvec b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
Dvec operator*(double k, Dvec a) { return {k * a.x, k * a.y, k * a.z}; }
double dot(Dvec a, Dvec b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
Dvec unit(Dvec a) { return (1.0 / std::sqrt(dot(a, a))) * a; }

// A scene's worth of phong: light and eye far from a patch of triangles, as
// the bunny's are (about 25 and 30 units from a 10-unit mesh, triangles of
// 0.2 units), in LU (2^11 per unit).
struct PhongCase {
    qr::FixedMaterial fm{};
    qr::host::PowTableData pow;
    qr::Uniforms u{};
    qr::FixedMesh scene{};
    double ka = 0.15, kd = 0.55, ks = 0.3;

    bool behind;

    explicit PhongCase(double shininess, bool specular_behind = false)
        : pow(qr::host::make_pow_table(shininess)), behind(specular_behind) {
        for (int c = 0; c < 3; ++c) {
            fm.ambient[c] = int32_t(std::lround(ka * 65536));
            fm.diffuse[c] = int32_t(std::lround(kd * 65536));
            fm.specular[c] = int32_t(std::lround(ks * 65536));
        }
        fm.pow = pow.view();
        fm.specular_behind = specular_behind;
        u.material = qr::material_levels(fm);
        u.light_in_object = {0, 30 << 11, 0};
        u.eye_in_object = {0, int32_t(4.8 * 2048), 27 << 11};
        scene.bound_centre = {0, 0, 0};
        scene.bound_radius = (6 << 11) << 8;
        scene.max_edge = int32_t(0.4 * 2048);
        u.mesh = &scene;
        u.light_field = qr::vector_field(scene, u.light_in_object);
        u.eye_field = qr::vector_field(scene, u.eye_in_object);
    }
};

// The exact colour (8-bit levels) at a point with barycentrics (l0, l1, l2)
// of corners with unit normals n, positions p and depths w.
double exact_level(const PhongCase& c, const Dvec n[3], const Dvec p[3], const double w[3], const double l[3],
                   double* specular = nullptr) {
    // Perspective-correct: weights l_k / w_k.
    double q[3], s = 0;
    for (int k = 0; k < 3; ++k) s += q[k] = l[k] / w[k];
    Dvec N{0, 0, 0}, P{0, 0, 0};
    for (int k = 0; k < 3; ++k) N = N + (q[k] / s) * n[k], P = P + (q[k] / s) * p[k];
    const Dvec light{double(c.u.light_in_object.x), double(c.u.light_in_object.y), double(c.u.light_in_object.z)};
    const Dvec eye{double(c.u.eye_in_object.x), double(c.u.eye_in_object.y), double(c.u.eye_in_object.z)};
    const Dvec Nu = unit(N), L = unit(light - P), V = unit(eye - P);
    const double nl = dot(Nu, L);
    double I = c.ka;
    if (nl > 0 || c.behind) {  // specular_behind: the specular term where N.L <= 0 too
        I += c.kd * std::max(nl, 0.0);
        const Dvec R = (2 * nl) * Nu - L;
        const double rv = dot(R, V);
        I += c.ks * std::pow(std::max(rv, 0.0), c.pow.exponent);
        if (specular) *specular = c.ks * std::pow(std::max(rv, 0.0), c.pow.exponent) * 255;
    }
    return I * 255;
}

// Random small triangles on the near side of a sphere of radius 5 (their
// normals the sphere's, so neighbours differ by a few degrees, and tilted by
// up to `tilt`), w about 27 units, spread by up to 1 %: the fast program's
// case. Returns the largest error of Frag<0> / Frag<2> / Frag<3> over
// fragments inside each triangle, in 8-bit levels before the store's
// truncation, and how many triangles each program drew.
struct Worst {
    double level = 0;
    double unlit_specular = 0;
    uint32_t q_min = ~0u, q_max = 0;  // the fast programs' |x|^2 (Q28) of N', L', V' at the fragments  // the largest exact specular term (levels) at a fragment of Frag<2> or <3>
    long fragments = 0, off = 0;  // off: fragments whose rounded level differs
    long triangles[5] = {0, 0, 0, 0, 0};
    // Frag<0>'s fragments by its per-fragment highlight test (skipped: V and
    // d not formed), and those whose colour differs from the program without
    // the test (t below any value: never skipped).
    long skipped = 0, full = 0, skip_differs = 0;
};
Worst fast_programs_error(double shininess, double tilt, int count, uint32_t seed, bool behind = false) {
    PhongCase c(shininess, behind);
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> U(-1, 1);
    Worst out;
    for (int it = 0; it < count; ++it) {
        const Dvec centre = 5.0 * 2048 * unit({U(rng), U(rng), 1.5 + U(rng)});
        Dvec n[3], p[3];
        double w[3];
        qr::phong::Vertex vd[3];
        int32_t attr[3][9];
        for (int k = 0; k < 3; ++k) {
            p[k] = centre + 0.2 * 2048 * Dvec{U(rng), U(rng), U(rng)};
            n[k] = unit(unit(p[k]) + tilt * Dvec{U(rng), U(rng), U(rng)});
            const qr::Vec3s nq{int16_t(std::lround(n[k].x * 16384)), int16_t(std::lround(n[k].y * 16384)),
                               int16_t(std::lround(n[k].z * 16384))};
            n[k] = unit({double(nq.x), double(nq.y), double(nq.z)});  // what the mesh holds
            const qr::Vec3i pmu{int32_t(std::lround(p[k].x * 256)), int32_t(std::lround(p[k].y * 256)),
                                int32_t(std::lround(p[k].z * 256))};
            const qr::Vec3i plu = qr::position_lu(pmu);
            p[k] = {double(plu.x), double(plu.y), double(plu.z)};
            qr::PhongShader::vertex(c.u, {pmu, nq}, vd[k]);
            const int32_t a[9] = {nq.x, nq.y, nq.z, 0, 0, 0, 0, 0, 0};
            for (int j = 0; j < 9; ++j) attr[k][j] = a[j];
            w[k] = 27 * 2048.0 * 256 * (1 + 0.005 * U(rng));
        }
        qr::TriangleIn t;
        qr::FacePlane face{};
        double chord = 0;
        for (int k = 0; k < 3; ++k) chord = std::max(chord, std::sqrt(dot(n[k] - n[(k + 1) % 3], n[k] - n[(k + 1) % 3])));
        face.normal_chord = uint16_t(std::ceil(chord * 16384) + 1);
        for (int k = 0; k < 3; ++k) {
            t.attr[k] = attr[k];
            t.w[k] = int32_t(std::lround(w[k]));
            const qr::Recip r = qr::recip(uint32_t(t.w[k]));
            t.rw[k] = r.m, t.rw_shift[k] = r.shift;
            t.data[k] = reinterpret_cast<const int32_t*>(&vd[k]);
            w[k] = t.w[k];
        }
        t.clipped = false;
        t.face = &face;
        qr::Corners corners;
        qr::PhongTriangle tri;
        const int variant = tri.setup(c.u, t, corners);
        ++out.triangles[variant];
        if (variant == 1) continue;  // the exact program: tested in test_hard_cases
        for (int s = 0; s < 20; ++s) {
            double l[3] = {std::fabs(U(rng)), std::fabs(U(rng)), std::fabs(U(rng))};
            const double sum = l[0] + l[1] + l[2];
            for (double& x : l) x /= sum;
            // The planes interpolate corner values affinely in screen space:
            // screen barycentrics are the perspective weights' l_k / w_k ratios
            // inverted; for the comparison use the screen weights directly.
            uint32_t v[qr::kMaxVaryings];
            const int nv = variant == 0 || variant == 4 ? qr::PhongFrag<0>::kVaryings : variant == 2 ? qr::PhongFrag<2>::kVaryings : 0;
            for (int j = 0; j < nv; ++j)
                v[j] = uint32_t(int64_t(std::llround(l[0] * corners.v[0][j] + l[1] * corners.v[1][j] + l[2] * corners.v[2][j])));
            // The seed table's range (phong::inv_length): each vector's |x|^2
            // (x = value >> 14, Q14) within [0.27, 2) 2^28.
            for (int g = 0; g < nv / 3; ++g) {
                const uint32_t q = qr::phong::length2(int32_t(v[3 * g]) >> 14, int32_t(v[3 * g + 1]) >> 14, int32_t(v[3 * g + 2]) >> 14);
                out.q_min = std::min(out.q_min, q), out.q_max = std::max(out.q_max, q);
            }
            int32_t rgb[3];
            double got;
            if (variant == 0 || variant == 4) {
                qr::phong::HighlightTest never = tri.const_of<0>();
                never.t = -(1 << 30);
                int32_t rgb_full[3];
                if (variant == 0) {
                    qr::PhongFrag<0>::shade(c.u, tri.const_of<0>(), v, rgb);
                    qr::PhongFrag<0>::shade(c.u, never, v, rgb_full);
                } else {
                    qr::PhongFrag<4>::shade(c.u, tri.const_of<4>(), v, rgb);
                    qr::PhongFrag<4>::shade(c.u, never, v, rgb_full);
                }
                out.skip_differs += rgb[0] != rgb_full[0] || rgb[1] != rgb_full[1] || rgb[2] != rgb_full[2];
                // The test as the program forms it: a (q - a) against t (phong.h).
                int32_t x[9];
                for (int j = 0; j < 9; ++j) x[j] = int32_t(v[j]) >> 14;
                const int32_t yn = qr::phong::inv_length(qr::phong::length2(x[0], x[1], x[2]));
                const int32_t yl = qr::phong::inv_length(qr::phong::length2(x[3], x[4], x[5]));
                const int32_t nl = x[0] * x[3] + x[1] * x[4] + x[2] * x[5];
                const int32_t a = ((((nl + (1 << 13)) >> 14) * yl) >> 14) * yn >> 14;
                const qr::phong::HighlightTest& k = tri.const_of<0>();
                const int32_t q = (((x[0] * k.s[0] + x[1] * k.s[1] + x[2] * k.s[2]) >> 14) * yn) >> 14;
                if (a > 0 || behind) ++(a * (q - a) > k.t ? out.full : out.skipped);
            } else if (variant == 2) {
                qr::PhongFrag<2>::shade(c.u, {}, v, rgb);
            } else {
                qr::PhongFrag<3>::shade(c.u, {}, v, rgb);
            }
            got = rgb[0];  // truncated levels of (value + 1/2): the rounded level
            // Screen barycentrics l are what the rasterizer steps; the
            // perspective-correct point has weights l_k / w_k.
            double spec = 0;
            const double e = std::fabs(got - std::round(exact_level(c, n, p, w, l, &spec)));
            if (variant != 0 && variant != 4) out.unlit_specular = std::max(out.unlit_specular, spec);
            out.level = std::max(out.level, e);
            ++out.fragments;
            out.off += e > 0;
        }
    }
    return out;
}

// Stated bound for the fast programs: at most one level from the exactly
// rounded seed model, and that only where the exact value lies within the
// arithmetic's error (2^-14 quantisation of N, L, V, the Newton lengths, the
// pow table) of a rounding boundary: under 1 % of fragments (0.55 % measured
// here at s = 100).
TEST(PhongFast, WithinOneLevelOfTheSeedModel) {
    const Worst w = fast_programs_error(100, 0.15, 20000, 1);
    std::printf("worst %.0f level, %.3f%% of %ld fragments off by one; triangles by program: %ld %ld %ld %ld; "
                "largest exact specular term in the unlit programs %.2g level\n", w.level,
                100.0 * w.off / w.fragments, w.fragments, w.triangles[0], w.triangles[1], w.triangles[2], w.triangles[3],
                w.unlit_specular);
    EXPECT_LE(w.level, 1.0);
    EXPECT_LE(w.off, w.fragments / 100);
    EXPECT_GT(w.triangles[0], 500);  // the cases reached the full program
    // Its per-fragment test changes no colour and skips most of its lit fragments.
    std::printf("full program: %ld lit fragments skip the highlight, %ld form it\n", w.skipped, w.full);
    EXPECT_EQ(w.skip_differs, 0);
    EXPECT_GT(w.skipped, 1000);
    EXPECT_GT(w.full, 1000);
    EXPECT_GT(w.triangles[2] + w.triangles[3], 100);  // and the unlit ones
    // The unlit programs' bound (phong.h, PhongTriangle::fast): no fragment of
    // theirs is nearer the highlight than the pow table's end, where the
    // table's x^s is 0 (below half a Q16 unit: 255 Ks 2^-17 < 0.001 level).
    EXPECT_LT(w.unlit_specular, 0.001);
    std::printf("|x|^2 of the fast programs' vectors in [%.3f, %.3f]\n", w.q_min / 268435456.0, w.q_max / 268435456.0);
    EXPECT_GE(w.q_min, uint32_t(0.27 * (1 << 28)));
    EXPECT_LT(w.q_max, 1u << 29);
}

// The same with a wider spread of the normals (tilted by up to 0.5: the
// pairwise no-highlight bound on large chords) and with specular_behind (the
// specular term where N.L <= 0 too: Frag<4>, its per-fragment test on either
// sign of N.L, no facing-away program).
TEST(PhongFast, WideNormalsAndSpecularBehind) {
    for (const bool behind : {false, true}) {
        const Worst w = fast_programs_error(100, 0.5, 20000, 2, behind);
        std::printf("%s: worst %.0f level, %.3f%% of %ld fragments off by one; triangles by program: %ld %ld %ld %ld %ld; "
                    "largest exact specular term in the unlit programs %.2g level; full program: %ld skip, %ld form d\n",
                    behind ? "specular_behind" : "default", w.level, 100.0 * w.off / w.fragments, w.fragments, w.triangles[0],
                    w.triangles[1], w.triangles[2], w.triangles[3], w.triangles[4], w.unlit_specular, w.skipped, w.full);
        EXPECT_LE(w.level, 1.0);
        EXPECT_LE(w.off, w.fragments / 100);
        EXPECT_LT(w.unlit_specular, 0.001);
        EXPECT_EQ(w.skip_differs, 0);
        EXPECT_GT(w.triangles[behind ? 4 : 0], 500);
        EXPECT_GT(w.triangles[2], 500);
        EXPECT_GT(w.skipped, 1000);
        EXPECT_GT(w.full, 1000);
        if (behind) EXPECT_EQ(w.triangles[0] + w.triangles[3], 0);
    }
}

}  // namespace
