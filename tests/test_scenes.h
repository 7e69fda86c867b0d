// Scenes built in code for the tests: meshes in front of a camera whose
// pixel mapping is known, and the default bunny scene.
#pragma once
#include <random>
#include <string>

#include "gltf_scene.h"
#include "scene.h"

namespace qr::test {

inline std::string default_scene_path() { return std::string(QR_SOURCE_DIR) + "/assets/bunny.gltf"; }

// A camera at (0, 0, d) looking down -Z with yfov = 90 degrees, so on a
// size x size screen the plane z = 0 maps x -> size/2 + x * (size/2) / d:
// with d = size/2 one unit is one pixel and the origin is the screen centre.
inline host::Scene plane_scene(int size) {
    host::Scene s;
    s.nodes = {host::Node{"object", -1, glm::dquat(1, 0, 0, 0), glm::dvec3(0)},
               host::Node{"camera", -1, glm::dquat(1, 0, 0, 0), glm::dvec3(0, 0, size / 2.0)},
               host::Node{"light", -1, glm::dquat(1, 0, 0, 0), glm::dvec3(0, 30, 40)}};
    s.mesh_node = 0;
    s.camera = {1, glm::radians(90.0), 1.0};
    s.light = {2, glm::dvec3(1.0)};
    return s;
}

inline void add_triangle(host::Mesh& m, glm::dvec3 a, glm::dvec3 b, glm::dvec3 c, glm::dvec3 n = {0, 0, 1}) {
    const uint32_t base = static_cast<uint32_t>(m.positions.size());
    for (const auto& p : {a, b, c}) m.positions.push_back(p), m.normals.push_back(n);
    for (uint32_t k = 0; k < 3; ++k) m.indices.push_back(base + k);
}

// A grid of (nx x ny) quads over [-half, half]^2 in the plane z = 0 (screen
// pixels with plane_scene), interior vertices jittered by up to `jitter`
// cells (below 0.25 every quad stays convex, so nothing folds over), each
// quad split along a random diagonal. Shared vertices are indexed once, so
// every interior edge is shared by exactly two triangles.
inline host::Mesh jittered_grid(int nx, int ny, double half, double jitter, unsigned seed, bool snap_to_half_pixels = false) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-jitter, jitter);
    std::bernoulli_distribution flip(0.5);
    host::Mesh m;
    const double cw = 2 * half / nx, ch = 2 * half / ny;
    for (int j = 0; j <= ny; ++j)
        for (int i = 0; i <= nx; ++i) {
            double x = -half + i * cw, y = -half + j * ch;
            if (i > 0 && i < nx && j > 0 && j < ny) x += u(rng) * cw, y += u(rng) * ch;
            if (snap_to_half_pixels) x = std::round(x * 2) / 2, y = std::round(y * 2) / 2;
            m.positions.push_back({x, y, 0});
            m.normals.push_back({0, 0, 1});
        }
    auto id = [nx](int i, int j) { return static_cast<uint32_t>(j * (nx + 1) + i); };
    for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) {
            const uint32_t a = id(i, j), b = id(i + 1, j), c = id(i + 1, j + 1), d = id(i, j + 1);
            // Counter-clockwise seen from +z (the camera).
            if (flip(rng)) m.indices.insert(m.indices.end(), {a, b, c, a, c, d});
            else m.indices.insert(m.indices.end(), {a, b, d, b, c, d});
        }
    return m;
}

}  // namespace qr::test
