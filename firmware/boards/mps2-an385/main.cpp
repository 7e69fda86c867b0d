// MPS2 AN385 under QEMU: render the scene in every mode and pose into a static
// RGB565 framebuffer, write each frame to the host as <mode>_pose<k>.raw
// (little-endian RGB565, as `qraster render --raw`) over semihosting, and a
// line per frame with its instruction counts to report.txt and the console.
// Exits with status 0 when every frame was rendered and written.
// Built with QR_STRIP_ROWS=N (qraster_mps2_strips, _tiny), each frame is
// drawn as strips of N rows into a strip's own colour and depth rows
// (begin_frame, then render_rows per strip), with QR_STRIP_CACHE_SLOTS vertex
// records (0: one per vertex); each strip is copied into the frame for the
// dump outside the counted instructions, as a device would send it.
#include "board.h"
#include "profile.h"
#include "qraster/pipeline.h"
#include "scene_data.h"
#include "report.h"
#include "semihost.h"
#include "strip.h"
#include "text.h"

namespace {

constexpr int kW = qr_scene::kWidth, kH = qr_scene::kHeight;
static_assert(sizeof(qr::pixel_t) == 2, "the mps2 firmware writes RGB565 dumps");

// Everything static: no heap. A vertex record per vertex (the largest the
// modes need), so each vertex is transformed exactly once per frame.
qr::pixel_t g_color[kW * kH];
qr::depth_t g_depth[kW * kH];
#ifdef QR_STRIP_ROWS
#ifndef QR_STRIP_CACHE_SLOTS
#define QR_STRIP_CACHE_SLOTS 0
#endif
constexpr int kStripRows = QR_STRIP_ROWS;
qr::pixel_t g_strip_color[kW * kStripRows];
qr::depth_t g_strip_depth[kW * kStripRows];
// A record per vertex and each triangle's rows (the strips after the first
// skip the triangles a strip found outside them), or the cache's records.
constexpr uint32_t kWorkBytes = QR_STRIP_CACHE_SLOTS ? qr_scene::kWorkspaceBytes : qr_scene::kStripWorkspaceBytes;
#else
constexpr uint32_t kWorkBytes = qr_scene::kWorkspaceBytes;
#endif
alignas(8) uint32_t g_work[kWorkBytes / 4];

const char* const kModeNames[] = {"diffuse", "gouraud", "phong"};
const qr::Shading kModes[] = {qr::Shading::diffuse, qr::Shading::gouraud, qr::Shading::phong};

#ifdef QR_FIRMWARE_NOPROF
constexpr const char* kProfile = "off";
#else
constexpr const char* kProfile = "on";
#endif

#ifdef QR_STRIP_ROWS
// The frame as strips; returns the ticks the core spent (copies excluded).
// noinline: one call per frame, for mcu-profile --frame render_strips.
__attribute__((noinline)) uint32_t render_strips(const qr::SceneGraph& graph, qr::Shading mode, qr::RenderStats& total, bool& drawn) {
    const uint32_t bytes =
        QR_STRIP_CACHE_SLOTS ? qr::workspace_cache_bytes(qr_scene::kScene, QR_STRIP_CACHE_SLOTS, mode) : kWorkBytes;
    qr::Workspace work{g_work, bytes};
    uint32_t ticks = 0;
    const uint32_t t0 = qr_ticks_now();
    drawn = qr::begin_frame(qr_scene::kScene, graph, mode, kW, kH, work);
    ticks += qr_ticks_since(t0);
    for (int row0 = 0; drawn && row0 < kH; row0 += kStripRows) {
        const int rows = kH - row0 < kStripRows ? kH - row0 : kStripRows;
        qr::Target strip{kW, kH, g_strip_color, g_strip_depth, row0, rows};
        drawn = render_strip(qr_scene::kScene, strip, work, total, &ticks);
        for (int i = 0; i < kW * rows; ++i) g_color[row0 * kW + i] = g_strip_color[i], g_depth[row0 * kW + i] = g_strip_depth[i];
    }
    return ticks;
}
#endif

bool write_dump(const char* name) {
    const int h = semihost::open(name, true);
    if (h < 0) return false;
    // The framebuffer is little-endian RGB565 in memory already.
    const bool ok = semihost::write(h, g_color, sizeof g_color);
    return semihost::close(h) && ok;
}

}  // namespace

extern "C" void qr_board_fault(void) {
    semihost::write0("qraster-mps2: fault\n");
    semihost::exit(3);
}

extern "C" void qr_board_exit(int status) { semihost::exit(status); }

int main() {
    qr_ticks_start();
    const QrCalibration cal = qr_calibrate();
    // The generator's workspace size (computed on the host, whose frame state
    // holds 8-byte pointers) must cover what this build's core needs.
#if defined(QR_STRIP_ROWS)
    const uint32_t need = QR_STRIP_CACHE_SLOTS ? qr::workspace_bytes_all_modes(qr_scene::kScene)
                                               : qr::workspace_strip_bytes_all_modes(qr_scene::kScene);
#else
    const uint32_t need = qr::workspace_bytes_all_modes(qr_scene::kScene);
#endif
    int failures = need <= kWorkBytes ? 0 : 1;
    {
        Report report;
        Text t;
        t << "qraster-mps2 cpu=" << QR_MCU_CPU_NAME << " size=" << kW << "x" << kH << " vertices=" << qr_scene::kVertexCount
          << " triangles=" << qr_scene::kTriangleCount << " profile=" << kProfile << " workspace=" << need << " of "
          << kWorkBytes << (need <= kWorkBytes ? "" : " TOO SMALL");
#ifdef QR_STRIP_ROWS
        t << " strip_rows=" << kStripRows << " cache_slots=" << QR_STRIP_CACHE_SLOTS;
#endif
        report.line(t);
        t << "calibration instructions=" << cal.instructions << " ticks=" << cal.ticks << " instructions_per_tick=";
        t.milli(cal.milli_instructions_per_tick);
        report.line(t);
        for (int m = 0; m < 3; ++m)
            for (int k = 0; k < qr_scene::kPoseCount; ++k) {
                qr::SceneGraph graph;
                qr::init_scene_graph(qr_scene::kScene, &graph);
                graph.frame[qr_scene::kPosedFrame].to_parent = qr_scene::kMeshPoses[k];
                qr::RenderStats stats{};
                qr_profile_reset();
#ifdef QR_STRIP_ROWS
                bool drawn = false;
                const uint32_t ticks = render_strips(graph, kModes[m], stats, drawn);
#else
                qr::Target target{kW, kH, g_color, g_depth, 0, 0};
                qr::clear_target(target, qr::pixel_t{});
                qr::Workspace work{g_work, kWorkBytes};
                const uint32_t t0 = qr_ticks_now();
                const bool drawn = qr::render(qr_scene::kScene, graph, kModes[m], target, work, &stats);
                const uint32_t ticks = qr_ticks_since(t0);
#endif

                uint32_t covered = 0;
                for (int i = 0; i < kW * kH; ++i) covered += g_depth[i] != qr::kDepthMax;
                Text name;
                name << kModeNames[m] << "_pose" << k << ".raw";
                const bool written = drawn && write_dump(name.c_str());
                failures += !written;

                const auto in = [&](uint32_t tk) { return qr_ticks_to_instructions(&cal, tk); };
                t << "frame mode=" << kModeNames[m] << " pose=" << k << " rotate=" << qr_scene::kPoseNames[k]
                  << " file=" << name.c_str() << (written ? "" : " FAILED") << " instructions=" << in(ticks)
                  << " vertex=" << in(qr_profile.ticks[qr::kStageVertex]) << " setup=" << in(qr_profile.ticks[qr::kStageSetup])
                  << " pixel=" << in(qr_profile.ticks[qr::kStagePixel]) << " other=" << in(qr_profile.ticks[qr::kStageFrame])
                  << " ticks=" << ticks << " covered=" << covered << " shaded=" << stats.shaded
                  << " fragments=" << stats.fragments << " triangles=" << stats.triangles
                  << " rasterized=" << stats.rasterized << " kept=" << stats.kept << " culled=" << stats.culled
                  << " skipped=" << stats.skipped << " clipped=" << stats.clipped
                  << " variants=" << stats.variant[0] << "," << stats.variant[1] << "," << stats.variant[2] << "," << stats.variant[3];
                report.line(t);
            }
        const bool stack_ok = qr_stack_used() < qr_stack_size();
        failures += !stack_ok;
        t << "stack_used=" << qr_stack_used() << " of " << qr_stack_size() << (stack_ok ? "" : " OVERFLOW")
          << " failures=" << failures;
        report.line(t);
        failures += !report.ok();
    }
    return failures ? 1 : 0;
}
