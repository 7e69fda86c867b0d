// ram_table: the RAM a frame needs on the device, whole frame against strips,
// per mode and panel size, and what each board's firmware allocates
// (docs/firmware.md's RAM tables). From the core's own workspace sizes for
// the scene (pipeline.h), so it follows the core.
//   pixel bytes: the framebuffer format of the panel's board: 128x64 is the
//                SSD0323 OLED (lm3s6965evb), GRAY4, one byte a pixel in the
//                strips (the panel gets two a byte); 240x240 and 320x240 RGB565.
//   whole frame: colour and depth for every pixel + a vertex record per vertex
//   strips:      one depth strip of ROWS rows + a cache of SLOTS records, and
//                one colour strip (the send blocks while nothing renders:
//                micro:bit) or two (one renders while the other is sent: the
//                lm3s interrupt, the Pico's DMA)
// workspace: the frame state (per-cluster rows included) and the vertex
// records. The boards' table uses their build defaults
// (firmware/boards/cmake/board_defaults.cmake) and sizes the workspace as
// the firmware does, for the mode that needs most (scene_to_c). Not counted:
// the stack (the firmware prints its high-water mark), the scene itself,
// which is in flash, and the boards' few small variables. The host's frame
// state holds 8-byte pointers, so a 32-bit device could do with up to 16 B
// less; the firmware allocates what the host computes.
// Usage: ram_table [SCENE.gltf] [--rows N] [--slots N]
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "convert.h"
#include "gltf_scene.h"
#include "qraster/pipeline.h"
#include "qraster/q.h"

namespace {

using namespace qr::host;

int positive(const char* opt, const char* v) {
    char* end = nullptr;
    const long n = v ? std::strtol(v, &end, 10) : 0;
    if (!v || *end || n < 1 || n > 65535) {
        std::fprintf(stderr, "ram_table: %s: expected a whole number in 1..65535, got '%s'\n", opt, v ? v : "");
        std::exit(2);
    }
    return static_cast<int>(n);
}

constexpr uint32_t kDepth = sizeof(qr::depth_t);
const qr::Shading kModes[] = {qr::Shading::diffuse, qr::Shading::gouraud, qr::Shading::phong};
const char* const kModeNames[] = {"diffuse", "gouraud", "phong"};

struct Panel {
    int w, h;
    const char* format;
    uint32_t pixel;  // bytes a pixel in the board's colour buffer
};
const Panel kPanels[] = {{128, 64, "GRAY4", 1}, {240, 240, "RGB565", 2}, {320, 240, "RGB565", 2}};

// What a board allocates: colour buffers of `rows` rows (0: the whole frame),
// a depth buffer as tall, and a workspace of `slots` records (0: one per
// vertex) in the mode that needs most (as scene_to_c sizes it).
struct Board {
    const char* name;
    const Panel* panel;
    int rows;
    int colour_strips;
    int slots;
    int cluster_triangles;  // scene_to_c --cluster-triangles of its scene
    bool strip_extras;      // the triangles' rows and kept triangles (workspace_strip_bytes)
    bool pixel_core;        // the second core's ring of set-up triangles (qr::PixelQueue)
};

uint32_t board_workspace(const qr::FixedScene& f, const Board& b) {
    uint32_t most = 0;
    for (qr::Shading m : kModes)
        most = std::max(most, b.slots          ? qr::workspace_cache_bytes(f, static_cast<uint16_t>(b.slots), m)
                              : b.strip_extras ? qr::workspace_strip_bytes(f, m)
                                               : qr::workspace_bytes(f, m));
    return most;
}

}  // namespace

int main(int argc, char** argv) {
    std::string scene = QR_DEFAULT_SCENE;
    int rows = 8, slots = 64;
    for (int i = 1; i < argc; ++i) {
        if (!std::strcmp(argv[i], "--rows")) rows = positive("--rows", i + 1 < argc ? argv[++i] : nullptr);
        else if (!std::strcmp(argv[i], "--slots")) slots = positive("--slots", i + 1 < argc ? argv[++i] : nullptr);
        else if (argv[i][0] == '-') {
            std::fprintf(stderr, "ram_table: unknown option '%s' (usage: ram_table [SCENE.gltf] [--rows N] [--slots N])\n", argv[i]);
            return 2;
        } else scene = argv[i];
    }
    for (const Panel& p : kPanels)
        if (rows > p.h) {
            std::fprintf(stderr, "ram_table: --rows %d: taller than the %dx%d panel\n", rows, p.w, p.h);
            return 2;
        }
    try {
        const Scene loaded = load_gltf_scene(scene);
        const auto c = convert_scene(loaded);
        const qr::FixedScene& f = c->fixed;
        unsigned clusters = 0;
        for (uint8_t k = 0; k < f.mesh_count; ++k) clusters += f.meshes[k].cluster_count;
        std::printf("RAM per frame, bytes (%s: %u vertices, %u triangles, %u clusters; %u-byte depth)\n", scene.c_str(),
                    f.vertex_count, f.triangle_count, clusters, kDepth);
        std::printf("strips: %d rows, one depth strip, a cache of %d vertex records; one colour strip (blocking send) "
                    "or two (render overlapped with the send)\n\n",
                    rows, slots);
        std::printf("| panel | mode | whole frame | of which workspace | strips, 1 colour | strips, 2 colour | of which workspace |\n"
                    "|---|---|---:|---:|---:|---:|---:|\n");
        for (const Panel& p : kPanels)
            for (int m = 0; m < 3; ++m) {
                const uint32_t px = uint32_t(p.w) * p.h, strip = uint32_t(p.w) * rows;
                const uint32_t whole_work = qr::workspace_bytes(f, kModes[m]);
                const uint32_t strip_work = qr::workspace_cache_bytes(f, static_cast<uint16_t>(slots), kModes[m]);
                const uint32_t one = strip * (p.pixel + kDepth) + strip_work;
                std::printf("| %dx%d %s | %s | %u | %u | %u | %u | %u |\n", p.w, p.h, p.format, kModeNames[m],
                            px * (p.pixel + kDepth) + whole_work, whole_work, one, one + strip * p.pixel, strip_work);
            }

        // The boards as their presets build them.
        const Board boards[] = {
            {"mps2-an385 (qraster_mps2)", &kPanels[1], 0, 1, 0, QR_CLUSTER_TRIANGLES, false, false},
            {"microbit", &kPanels[1], QR_DEFAULT_STRIP_ROWS, 1, QR_DEFAULT_MICROBIT_CACHE_SLOTS,
             QR_DEFAULT_MICROBIT_CLUSTER_TRIANGLES, false, false},
            {"lm3s6965evb", &kPanels[0], QR_DEFAULT_OLED_STRIP_ROWS, 2, QR_DEFAULT_OLED_CACHE_SLOTS, QR_CLUSTER_TRIANGLES,
             false, false},
            {"rp2040-pico (full updates)", &kPanels[1], QR_DEFAULT_PICO_STRIP_ROWS, 2, 0, QR_CLUSTER_TRIANGLES, true, true},
        };
        std::printf("\nWhat each board's firmware allocates (its preset's defaults; the workspace for the mode that needs most)\n\n");
        std::printf("| board | frame | rows | colour | depth | workspace | records | total |\n|---|---|---:|---:|---:|---:|---|---:|\n");
        for (const Board& b : boards) {
            const Panel& p = *b.panel;
            const int r = b.rows ? b.rows : p.h;
            const uint32_t colour = uint32_t(b.colour_strips) * p.w * r * p.pixel, depth = uint32_t(p.w) * r * kDepth;
            // A board whose scene has clusters of another size: its own conversion.
            const auto own = b.cluster_triangles == QR_CLUSTER_TRIANGLES ? nullptr
                                                                         : convert_scene(loaded, b.cluster_triangles);
            const uint32_t work = board_workspace(own ? own->fixed : f, b);
            const uint32_t ring = b.pixel_core ? static_cast<uint32_t>(sizeof(qr::PixelQueue)) : 0;
            char records[128];
            if (b.slots) std::snprintf(records, sizeof records, "cache of %d", b.slots);
            else std::snprintf(records, sizeof records, "one per vertex (%u)%s", f.vertex_count,
                               b.strip_extras ? ", triangle rows, kept triangles" : "");
            if (own) {
                const size_t n = std::strlen(records);
                std::snprintf(records + n, sizeof records - n, ", clusters of %d", b.cluster_triangles);
            }
            if (ring) {
                const size_t n = std::strlen(records);
                std::snprintf(records + n, sizeof records - n, "; the pixel core's ring, %u", ring);
            }
            std::printf("| %s | %dx%d %s | %d | %d x %u | %u | %u | %s | %u |\n", b.name, p.w, p.h, p.format, r, b.colour_strips, uint32_t(p.w) * r * p.pixel, depth, work, records,
                        colour + depth + work + ring);
        }
        return 0;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "ram_table: %s\n", e.what());
        return 1;
    }
}
