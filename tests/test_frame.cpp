// The seed's frames: the light (scene frame) and the camera origin (camera
// frame) expressed in the object frame agree with GLM for rotated and
// translated bunny nodes, through a hierarchy.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "convert.h"
#include "qraster/frame.h"
#include "scene.h"

namespace {

using qr::host::Node;

glm::dquat random_rotation(std::mt19937& rng) {
    std::normal_distribution<double> n(0, 1);
    return glm::normalize(glm::dquat(n(rng), n(rng), n(rng), n(rng)));
}

TEST(Frames, LightAndEyeInObjectFrameMatchGlm) {
    std::mt19937 rng(42);
    std::uniform_real_distribution<double> t(-20, 20);
    const int frac = 11;  // the bunny's scale: 1 LU = 2^-11 units
    double worst = 0;
    for (int trial = 0; trial < 500; ++trial) {
        // scene root <- group <- bunny; root <- camera rig <- camera; root <- light
        qr::host::Scene s;
        s.nodes = {Node{"group", -1, random_rotation(rng), {t(rng), t(rng), t(rng)}},
                   Node{"bunny", 0, random_rotation(rng), {t(rng), t(rng), t(rng)}},
                   Node{"rig", -1, random_rotation(rng), {t(rng), t(rng), t(rng)}},
                   Node{"camera", 2, random_rotation(rng), {t(rng), t(rng), t(rng)}},
                   Node{"light", -1, glm::dquat(1, 0, 0, 0), {0, 30, 0}}};
        qr::Frame f[5];
        for (int i = 0; i < 5; ++i) {
            f[i].parent = s.nodes[i].parent >= 0 ? &f[s.nodes[i].parent] : nullptr;
            f[i].to_parent = qr::host::to_fixed_transform(s.nodes[i].rotation, s.nodes[i].translation, frac);
        }
        const glm::dmat4 to_obj = glm::inverse(qr::host::node_to_scene(s, 1));
        const glm::dvec3 light = to_obj * qr::host::node_to_scene(s, 4) * glm::dvec4(0, 0, 0, 1);
        const glm::dvec3 eye = to_obj * qr::host::node_to_scene(s, 3) * glm::dvec4(0, 0, 0, 1);
        const qr::Vec3l li = qr::express_point(f[4], f[1], {0, 0, 0});
        const qr::Vec3l ei = qr::express_point(f[3], f[1], {0, 0, 0});
        const double lu = std::ldexp(1.0, -frac - qr::kMeshFineBits);  // MU
        worst = std::max({worst, std::fabs(li.x * lu - light.x), std::fabs(li.y * lu - light.y), std::fabs(li.z * lu - light.z),
                          std::fabs(ei.x * lu - eye.x), std::fabs(ei.y * lu - eye.y), std::fabs(ei.z * lu - eye.z)});
    }
    // Rounding of the translations (half an MU each) and of the Q30 rotations
    // over distances up to ~70 units: a few 1e-8 units.
    EXPECT_LT(worst, 64 * std::ldexp(1.0, -frac - qr::kMeshFineBits));
}

TEST(Frames, LightStaysInTheSceneFrameWhenTheBunnyRotates) {
    // Rotating the bunny by +a about Y puts the (fixed) light at -a in its frame.
    const int frac = 11;
    qr::Frame scene_bunny{nullptr, qr::host::to_fixed_transform(glm::angleAxis(glm::radians(30.0), glm::dvec3(0, 1, 0)),
                                                                glm::dvec3(0), frac)};
    qr::Frame light{nullptr, qr::host::to_fixed_transform(glm::dquat(1, 0, 0, 0), {10, 30, 0}, frac)};
    const qr::Vec3l l = qr::express_point(light, scene_bunny, {0, 0, 0});
    const double lu = std::ldexp(1.0, -frac - qr::kMeshFineBits);
    const double c = std::cos(glm::radians(30.0)), sn = std::sin(glm::radians(30.0));
    EXPECT_NEAR(l.x * lu, 10 * c, 2 * lu);
    EXPECT_NEAR(l.y * lu, 30, 2 * lu);
    EXPECT_NEAR(l.z * lu, 10 * sn, 2 * lu);
}

TEST(Frames, InverseComposesToIdentity) {
    std::mt19937 rng(3);
    for (int i = 0; i < 200; ++i) {
        const qr::RigidTransform a = qr::host::to_fixed_transform(random_rotation(rng), {1000, -2000, 3000}, 8);
        const qr::RigidTransform id = qr::compose(qr::inverse(a), a);
        for (int r = 0; r < 3; ++r)
            for (int c = 0; c < 3; ++c) EXPECT_NEAR(id.rotation.m[r][c], r == c ? (1 << 30) : 0, 8);
        EXPECT_LE(std::llabs(id.translation.x) + std::llabs(id.translation.y) + std::llabs(id.translation.z), 3);
    }
}

}  // namespace
