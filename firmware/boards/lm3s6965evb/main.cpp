// EK-LM3S6965 (QEMU lm3s6965evb): render the scene in phong mode at 128x64
// GRAY4 (16 grey levels) in strips of QR_OLED_STRIP_ROWS rows and show it on
// the OSRAM OLED (SSD0323 driver over SSI0), report on UART0, then idle.
//
// Two colour strips and one depth strip: while the SSI0 interrupt sends strip
// n from one colour strip (pl022_transport.h), the core renders strip n+1
// into the other. Per strip: begin_frame once, then clear + render_rows; then
// wait until the previous strip's last byte is in the FIFO, the strip's
// window (polled commands, D/C low once the SSI is idle) and its pixels
// handed to the interrupt (D/C high once idle). The vertex records are a
// direct-mapped cache of qr_scene::kCacheSlots (QR_OLED_CACHE_SLOTS).
#include "board.h"
#include "lm3s6965.h"
#include "pl022_transport.h"
#include "profile.h"
#include "qraster/display/ssd0323.h"
#include "qraster/pipeline.h"
#include "scene_data.h"
#include "strip.h"
#include "text.h"
#include "uart.h"

extern "C" uint32_t __data_start[], __data_end[], __bss_start[], __bss_end[];

namespace {

constexpr int kW = qr_scene::kWidth, kH = qr_scene::kHeight;
constexpr int kStripRows = QR_OLED_STRIP_ROWS;
constexpr int kStrips = kH / kStripRows;
constexpr uint32_t kRam = 64 * 1024;                 // the LM3S6965's SRAM
constexpr uint32_t kFrameBytes = kW * kH / 2;        // two pixels a byte on the panel
static_assert(kW == qr::display::Ssd0323::kWidth && kH == qr::display::Ssd0323::kHeight, "render at the panel size");
static_assert(sizeof(qr::pixel_t) == 1, "the OLED firmware renders GRAY4");
static_assert(kStripRows >= 1 && kH % kStripRows == 0, "QR_OLED_STRIP_ROWS must divide the 64 rows (CMake checks it)");

qr::pixel_t g_strip_color[2][kW * kStripRows];  // one renders while the interrupt sends the other
qr::depth_t g_strip_depth[kW * kStripRows];
alignas(8) uint32_t g_work[qr_scene::kCacheWorkspaceBytes / 4];
Pl022Transport g_ssi;

// The crystal (8 MHz) instead of the internal oscillator, PLL bypassed: a
// known clock for the UART and the SSI. (QEMU derives its clock from SYSDIV
// alone, 12.5 MHz; nothing here depends on it.)
void clock_init() {
    using namespace lm3s;
    reg(kRcc) = (reg(kRcc) & ~(kRccUseSysDiv | kRccMoscDis)) | kRccBypass;  // main oscillator on
    for (volatile int i = 0; i < 20000; ++i) {                             // let it start (~ms)
    }
    reg(kRcc) = (reg(kRcc) & ~(kRccXtalMask | kRccOscSrcMask)) | kRccXtal8MHz;  // OSCSRC = main
}

struct FrameResult {
    uint32_t render_ticks = 0;  // the core's calls (begin_frame, render_rows; not the strips' clear: strip.h)
    uint32_t frame_ticks = 0;   // begin_frame to the last byte out: rendering, windows, the interrupt
    qr::RenderStats stats{};
    bool drawn = false, sent = false;
};

FrameResult render_and_send(const qr::SceneGraph& graph, qr::display::Ssd0323& panel) {
    FrameResult f;
    qr::Workspace work{g_work, qr::workspace_cache_bytes(qr_scene::kScene, qr_scene::kCacheSlots, qr::Shading::phong)};
    const uint32_t start = qr_ticks_now();
    const uint32_t t0 = start;
    f.drawn = qr::begin_frame(qr_scene::kScene, graph, qr::Shading::phong, kW, kH, work);
    f.render_ticks += qr_ticks_since(t0);
    f.sent = f.drawn;
    for (int s = 0; f.drawn && f.sent && s < kStrips; ++s) {
        qr::pixel_t* color = g_strip_color[s & 1];  // not the one the interrupt may still be sending
        const int row0 = s * kStripRows;
        qr::Target strip{kW, kH, color, g_strip_depth, row0, kStripRows};
        f.drawn = render_strip(qr_scene::kScene, strip, work, f.stats, &f.render_ticks);
        // The window waits for strip s-1 to be out; then strip s goes to the interrupt.
        f.sent = f.drawn && panel.set_window(0, row0, kW, kStripRows) && g_ssi.send_gray4(color, kW * kStripRows);
    }
    g_ssi.wait_strip();
    f.frame_ticks = qr_ticks_since(start);
    return f;
}

uint32_t bytes_between(const uint32_t* a, const uint32_t* b) { return static_cast<uint32_t>(b - a) * 4; }

}  // namespace

extern "C" void qr_board_fault(void) { uart_puts("qraster-lm3s: fault\n"); }

int main() {
    clock_init();
    uart_init();
    qr_ticks_start();
    const QrCalibration cal = qr_calibrate();
    const auto in = [&](uint32_t tk) { return qr_ticks_to_instructions(&cal, tk); };
    // The generator's workspace size (computed on the host, whose frame state
    // holds 8-byte pointers) must cover what this build's core needs.
    const uint32_t need = qr::workspace_cache_bytes(qr_scene::kScene, qr_scene::kCacheSlots, qr::Shading::phong);
    const bool work_ok = need <= sizeof g_work;

    g_ssi.init();
    qr::display::Ssd0323 panel(g_ssi);
    const bool up = work_ok && panel.init();

    qr::SceneGraph graph;
    qr::init_scene_graph(qr_scene::kScene, &graph);
    graph.frame[qr_scene::kPosedFrame].to_parent = qr_scene::kMeshPoses[0];
    qr_profile_reset();
    const uint32_t polled0 = g_ssi.polled_data_bytes();
    FrameResult f;
    if (up) f = render_and_send(graph, panel);
    const uint32_t polled = g_ssi.polled_data_bytes() - polled0;

    Text t;
    t << "qraster-lm3s: phong " << kW << "x" << kH << " rotate=" << qr_scene::kPoseNames[0]
      << (f.drawn ? "" : " RENDER FAILED") << " strips=" << kStrips << " strip_rows=" << kStripRows
      << " instructions=" << in(f.render_ticks) << " (instructions/tick ";
    t.milli(cal.milli_instructions_per_tick);
    t << ") vertex=" << in(qr_profile.ticks[qr::kStageVertex]) << " setup=" << in(qr_profile.ticks[qr::kStageSetup])
      << " pixel=" << in(qr_profile.ticks[qr::kStagePixel]) << " shaded=" << f.stats.shaded
      << " rasterized=" << f.stats.rasterized << " cache_slots=" << qr_scene::kCacheSlots << " workspace=" << need
      << " of " << static_cast<uint32_t>(sizeof g_work) << (work_ok ? "" : " TOO SMALL") << " B for "
      << qr_scene::kVertexCount << " vertices\n";
    uart_puts(t.c_str());

    // What went out: every data byte of the frame from the interrupt, none polled.
    const uint32_t irq_bytes = g_ssi.interrupt_bytes(), irq_strips = g_ssi.interrupt_strips();
    const bool fed = irq_bytes == kFrameBytes && irq_strips == static_cast<uint32_t>(kStrips) && polled == 0;
    t.clear();
    t << "qraster-lm3s: oled: interrupt_bytes=" << irq_bytes << " of " << kFrameBytes << " interrupt_strips=" << irq_strips
      << " of " << kStrips << " interrupts=" << g_ssi.interrupt_entries() << " polled_data_bytes=" << polled
      << " frame_instructions=" << in(f.frame_ticks) << (fed ? "\n" : " NOT INTERRUPT-FED\n");
    uart_puts(t.c_str());

    // RAM: what the image holds (data, bss) and the stack this run used.
    const uint32_t data = bytes_between(__data_start, __data_end), bss = bytes_between(__bss_start, __bss_end);
    const uint32_t stack = qr_stack_used(), total = data + bss + stack;
    const bool stack_ok = stack < qr_stack_size();
    t.clear();
    t << "qraster-lm3s: ram data=" << data << " bss=" << bss << " stack_used=" << stack << " of " << qr_stack_size()
      << (stack_ok ? "" : " OVERFLOW") << " total=" << total << " of " << kRam << "\n";
    uart_puts(t.c_str());
    // The test harness waits for this line before taking the screendump.
    uart_puts(up && f.drawn && f.sent && fed && stack_ok ? "qraster-lm3s: oled: frame sent\n" : "qraster-lm3s: oled: FAILED\n");
    for (;;) __asm volatile("wfi");
}
