// BBC micro:bit (nRF51822: Cortex-M0, 16 KB RAM, 256 KB flash) under QEMU:
// the 16 KB target of issue 11. Renders the scene at 240x240 RGB565 in every
// mode and pose as strips of QR_STRIP_ROWS rows (begin_frame, then clear +
// render_rows per strip) with a direct-mapped cache of qr_scene::kCacheSlots
// vertex records, and sends each strip as an ST7789 240x240 panel receives
// it: the DcsPanel driver (firmware/display) sets the strip's window
// (CASET/RASET) and RAMWR, then the big-endian pixels. The bytes go to the
// host over semihosting as a qraster capture, <mode>_pose<k>.cap (one panel
// power-up and one frame each; capture_out.h), which tools/panel_decode turns
// back into the frame. report.txt gets a line per frame with its instruction
// count (the core's calls only: sending is not counted) and the RAM used:
// data + bss + the painted stack's high-water mark, at most 16,384 B.
// Exits with status 0 when every frame was rendered and sent and the RAM fits.
#include "board.h"
#include "capture_out.h"
#include "profile.h"
#include "qraster/display/mipi_dcs.h"
#include "qraster/display/panels.h"
#include "qraster/pipeline.h"
#include "scene_data.h"
#include "report.h"
#include "semihost.h"
#include "strip.h"
#include "text.h"

extern "C" uint32_t __data_start[], __data_end[], __bss_start[], __bss_end[];

namespace {

constexpr int kW = qr_scene::kWidth, kH = qr_scene::kHeight;
constexpr int kStripRows = QR_STRIP_ROWS;
constexpr uint32_t kRamBudget = 16384;  // the nRF51822's SRAM
static_assert(sizeof(qr::pixel_t) == 2, "the micro:bit firmware sends RGB565");
static_assert(kStripRows >= 1 && kH % kStripRows == 0, "QR_STRIP_ROWS must divide the frame height (CMake checks it)");

// Everything static: one colour strip and one depth strip (the send is
// blocking, so no second colour strip), and the workspace: the frame state
// and kCacheSlots vertex records. The depth strip doubles as the driver's
// scratch for the big-endian pixels: it is not needed between the end of a
// strip's render_rows and the next strip's clear.
qr::pixel_t g_strip_color[kW * kStripRows];
qr::depth_t g_strip_depth[kW * kStripRows];
alignas(8) uint32_t g_work[qr_scene::kCacheWorkspaceBytes / 4];

const char* const kModeNames[] = {"diffuse", "gouraud", "phong"};
const qr::Shading kModes[] = {qr::Shading::diffuse, qr::Shading::gouraud, qr::Shading::phong};
const qr::display::PanelSpec& kPanel = qr::display::kSt7789_240x240;

struct FrameResult {
    uint32_t ticks = 0;  // the core's calls (begin_frame, render_rows; not the strips' clear: strip.h)
    uint32_t covered = 0;
    qr::RenderStats stats{};
    bool drawn = false, sent = false;
};

// The frame as strips, each sent to the panel once drawn.
FrameResult render_strips(const qr::SceneGraph& graph, qr::Shading mode, qr::display::DcsPanel& panel) {
    FrameResult f;
    qr::Workspace work{g_work, qr::workspace_cache_bytes(qr_scene::kScene, qr_scene::kCacheSlots, mode)};
    const uint32_t t0 = qr_ticks_now();
    f.drawn = qr::begin_frame(qr_scene::kScene, graph, mode, kW, kH, work);
    f.ticks += qr_ticks_since(t0);
    f.sent = f.drawn;
    for (int row0 = 0; f.drawn && f.sent && row0 < kH; row0 += kStripRows) {
        qr::Target strip{kW, kH, g_strip_color, g_strip_depth, row0, kStripRows};
        f.drawn = render_strip(qr_scene::kScene, strip, work, f.stats, &f.ticks);
        for (int i = 0; i < kW * kStripRows; ++i) f.covered += g_strip_depth[i] != qr::kDepthMax;
        // The strip's window and RAMWR, then its pixels (through the depth strip as scratch).
        f.sent = f.drawn && panel.set_window(0, static_cast<uint16_t>(row0), kW - 1, static_cast<uint16_t>(row0 + kStripRows - 1)) &&
                 panel.begin_write() && panel.write_pixels(g_strip_color, kW * kStripRows);
    }
    return f;
}

uint32_t bytes_between(const uint32_t* a, const uint32_t* b) { return static_cast<uint32_t>(b - a) * 4; }

}  // namespace

extern "C" void qr_board_fault(void) {
    semihost::write0("qraster-microbit: fault\n");
    semihost::exit(3);
}

extern "C" void qr_board_exit(int status) { semihost::exit(status); }

int main() {
    qr_ticks_start();
    const QrCalibration cal = qr_calibrate();
    // The generator's workspace size (computed on the host, whose frame state
    // holds 8-byte pointers) must cover what this build's core needs.
    uint32_t need = 0;
    for (qr::Shading m : kModes) {
        const uint32_t b = qr::workspace_cache_bytes(qr_scene::kScene, qr_scene::kCacheSlots, m);
        need = b > need ? b : need;
    }
    int failures = need <= sizeof g_work ? 0 : 1;
    {
        Report report;
        Text t;
        t << "qraster-microbit cpu=" << QR_MCU_CPU_NAME << " size=" << kW << "x" << kH << " panel=" << kPanel.name
          << " vertices=" << qr_scene::kVertexCount << " triangles=" << qr_scene::kTriangleCount
          << " strip_rows=" << kStripRows << " cache_slots=" << qr_scene::kCacheSlots << " workspace=" << need << " of "
          << static_cast<uint32_t>(sizeof g_work) << (need <= sizeof g_work ? "" : " TOO SMALL");
        report.line(t);
        t << "calibration instructions=" << cal.instructions << " ticks=" << cal.ticks << " instructions_per_tick=";
        t.milli(cal.milli_instructions_per_tick);
        report.line(t);
        for (int m = 0; m < 3 && !failures; ++m)
            for (int k = 0; k < qr_scene::kPoseCount; ++k) {
                qr::SceneGraph graph;
                qr::init_scene_graph(qr_scene::kScene, &graph);
                graph.frame[qr_scene::kPosedFrame].to_parent = qr_scene::kMeshPoses[k];
                t << kModeNames[m] << "_pose" << k << ".cap";
                CaptureOut bus(t.c_str(), "panel=st7789-240x240 rotation=0 mirror=0");
                t.clear();
                qr::display::DcsPanel panel(bus, kPanel, reinterpret_cast<uint8_t*>(g_strip_depth), sizeof g_strip_depth);
                const bool up = bus.ok() && panel.init(qr::display::Rotation::r0, false) && panel.width() == kW &&
                                panel.height() == kH;
                FrameResult f;
                if (up) f = render_strips(graph, kModes[m], panel);
                // The glass is lit once the whole frame is in the panel's RAM.
                const bool sent = up && f.drawn && f.sent && bus.backlight(true) && bus.mark_frame(0) && bus.ok();
                failures += !sent;
                const qr::RenderStats& s = f.stats;
                t << "frame mode=" << kModeNames[m] << " pose=" << k << " rotate=" << qr_scene::kPoseNames[k]
                  << " file=" << kModeNames[m] << "_pose" << k << ".cap" << (sent ? "" : " FAILED")
                  << " instructions=" << qr_ticks_to_instructions(&cal, f.ticks) << " ticks=" << f.ticks
                  << " strips=" << kH / kStripRows << " bytes_sent=" << bus.bytes() << " covered=" << f.covered
                  << " shaded=" << s.shaded << " fragments=" << s.fragments << " triangles=" << s.triangles
                  << " rasterized=" << s.rasterized << " culled=" << s.culled << " skipped=" << s.skipped;
                report.line(t);
            }
        // RAM: what the image holds (data, bss) and the stack this run used.
        const uint32_t data = bytes_between(__data_start, __data_end), bss = bytes_between(__bss_start, __bss_end);
        const uint32_t stack = qr_stack_used(), total = data + bss + stack;
        const bool stack_ok = stack < qr_stack_size(), ram_ok = total <= kRamBudget;
        failures += !stack_ok + !ram_ok;
        t << "ram data=" << data << " bss=" << bss << " stack_used=" << stack << " of " << qr_stack_size()
          << (stack_ok ? "" : " OVERFLOW") << " total=" << total << " of " << kRamBudget << (ram_ok ? "" : " OVER")
          << " failures=" << failures;
        report.line(t);
        failures += !report.ok();
    }
    return failures ? 1 : 0;
}
