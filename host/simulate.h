// The host simulator: the integer core rendering a converted scene into a
// framebuffer in memory, in any of the core's pixel formats.
#pragma once
#include <cstdint>
#include <vector>

#include "convert.h"
#include "qraster/pipeline.h"
#include "reference.h"
#include "scene.h"

namespace qr::host {

enum class PixelFormat { rgb565, rgb888, gray4 };

struct SimFrame {
    int width = 0, height = 0;
    PixelFormat format = PixelFormat::rgb888;
    std::vector<uint8_t> rgb888;    // always filled: the framebuffer shown as RGB888
    std::vector<uint8_t> covered;   // 1 where a fragment was written
    std::vector<uint16_t> rgb565;   // the RGB565 framebuffer (format rgb565)
    std::vector<uint8_t> gray4;     // the 4-bit grey framebuffer, one pixel per byte (format gray4)
    RenderStats stats{};
};

// Renders with the frames of the converted scene (as posed on the host).
// Throws std::runtime_error if the size is outside [1, kMaxTargetSize].
SimFrame simulate(const ConvertedScene& scene, Shading shading, PixelFormat format, int width, int height);

// The core's shading for a renderer mode (host/reference.h).
Shading shading_of(Mode mode);

// One per format, in simulate_<format>.cpp (the same source, another QR_PIXEL_FORMAT).
SimFrame simulate_rgb565(const ConvertedScene&, Shading, int width, int height);
SimFrame simulate_rgb888(const ConvertedScene&, Shading, int width, int height);
SimFrame simulate_gray4(const ConvertedScene&, Shading, int width, int height);

// A pose of the scene: rotate (degrees, about the parent frame's X, Y, Z axes,
// applied in that order) and move the mesh node; put the light at a point of
// the scene frame. The light stays where it is when the bunny moves (seed 2.1.2).
struct Pose {
    glm::dvec3 rotate_deg{0.0};
    glm::dvec3 move{0.0};
    bool set_light = false;
    glm::dvec3 light{0.0};
};
void apply_pose(Scene& scene, const Pose& pose);

// The poses the accuracy targets are asserted on (tests/test_modes.cpp) and
// the sweep measures (tools/report): the scene as authored, 7 more rotations
// of the mesh, then 3 light positions with the mesh turned 30 degrees about Y.
// The first kAccuracyRotations move only the mesh.
constexpr int kAccuracyRotations = 8;
std::vector<Pose> accuracy_poses();

}  // namespace qr::host
