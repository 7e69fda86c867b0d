// Raspberry Pi Pico (RP2040, Cortex-M0+) with a Waveshare Pico-LCD-1.3
// (ST7789, 240x240, on SPI1): clocks to 125 MHz from the 12 MHz crystal
// through PLL_SYS, the panel initialised by the ST7789 row of
// firmware/display, then every mode rendered in strips of QR_STRIP_ROWS rows
// and sent by DMA while the next strip renders (pico_spi.h). The frames:
// for each mode (diffuse, gouraud, phong) the poses 0, 0, 3, 4, 1, 2 (the
// second pose-0 frame follows a frame still on the wire: the steady-state
// figure; 3 and 4 are small turntable steps from pose 0, 1 and 2 large turns).
//
// Updates (QR_PICO_UPDATE, one ELF each: 0 full, 1 spans, 2 rect;
// qraster/display/partial.h): full sends every strip; spans and rect keep
// the previous frame (kW x kH RGB565) and send, per strip, only what differs
// from that frame's rows (send_band, the rule send_frame applies to a whole
// frame). Either way a strip's windows and pixels go into a queue that the
// DMA channel's completion interrupt sends from (window commands with D/C low
// once the SPI is idle, then the pixels by DMA), so the next strip renders
// while the previous one's windows go out.
//
// Timing pins, for a logic analyser (the harness tools/pico/run.mjs reads them):
//   GP26 high while the core renders (begin_frame, clear + render_rows, and
//        for partial updates the strip's comparison with the previous frame)
//   GP27 toggles when every byte of a frame has left the SPI
//   GP28 toggles when a frame starts (before begin_frame)
// After the last frame a line per frame and a summary go out on UART0 (GP0,
// 115200 8N1); "qraster-pico: done failures=0" ends a good run. Then it idles.
#include "board.h"
#include "core1.h"
#include "pico_board.h"
#include "pico_spi.h"
#include "qraster/display/mipi_dcs.h"
#include "qraster/display/panels.h"
#include "qraster/display/partial.h"
#include "qraster/pipeline.h"
#include "rp2040.h"
#include "scene_data.h"
#include "strip.h"
#include "text.h"

#include <string.h>

#ifndef QR_PICO_UPDATE
#define QR_PICO_UPDATE 0
#endif
#ifndef QR_PICO_CORES
#define QR_PICO_CORES 2
#endif

using namespace rp2040;

namespace {

constexpr int kW = qr_scene::kWidth, kH = qr_scene::kHeight;
static_assert(sizeof(qr::pixel_t) == 2, "the Pico firmware renders RGB565");
constexpr int kStripRows = QR_STRIP_ROWS;
static_assert(kStripRows >= 1 && kStripRows <= kH, "QR_STRIP_ROWS: 1 to the frame height");
constexpr int kPinRender = 26, kPinFrameSent = 27, kPinFrameStart = 28;

// Two colour strips (one renders while DMA sends the other), one depth
// strip, a vertex record per vertex, and for partial updates the previous
// frame. No heap.
using qr::display::UpdateMode;
static_assert(QR_PICO_UPDATE >= 0 && QR_PICO_UPDATE <= 2, "QR_PICO_UPDATE: 0 full, 1 spans, 2 rect");
constexpr UpdateMode kUpdate = QR_PICO_UPDATE == 1 ? UpdateMode::spans : QR_PICO_UPDATE == 2 ? UpdateMode::rect : UpdateMode::full;
constexpr bool kPartial = kUpdate != UpdateMode::full;
const char* const kUpdateName = QR_PICO_UPDATE == 1 ? "spans" : QR_PICO_UPDATE == 2 ? "rect" : "full";
qr::pixel_t g_strip_color[2][kW * kStripRows];
qr::depth_t g_strip_depth[kW * kStripRows];
qr::pixel_t g_prev[kPartial ? kW * kH : 1];  // what the panel shows once the queue is sent
bool g_prev_valid = false;
// With full updates also each triangle's rows (the strips after the first
// skip what a strip found outside them); the partial builds' previous frame
// leaves no room for them (docs/firmware.md's RAM table).
constexpr uint32_t kWorkBytes = kPartial ? qr_scene::kWorkspaceBytes : qr_scene::kStripWorkspaceBytes;
alignas(8) uint32_t g_work[kWorkBytes / 4];
// The second core draws the pixels (pipeline.h, PixelQueue): each strip's
// triangles, set up here, go to it through the ring; it waits in WFE for
// the next (every put is a SEV), on its own stack.
static_assert(QR_PICO_CORES == 1 || QR_PICO_CORES == 2, "QR_PICO_CORES: 1 or 2");
constexpr bool kTwoCores = QR_PICO_CORES == 2;
qr::PixelQueue g_pixels;
constexpr uint32_t kCore1StackWords = 1024;
constexpr uint32_t kCore1StackFill = 0x5A5A5A5Au;
alignas(8) uint32_t g_core1_stack[kTwoCores ? kCore1StackWords : 1];
void core1_main() {
    for (;;)
        if (!qr::draw_queued(g_pixels)) __asm volatile("wfe");
}
// Bytes of core 1's stack ever written (its fill overwritten from the top down).
uint32_t core1_stack_used() {
    uint32_t i = 0;
    while (i < kCore1StackWords && g_core1_stack[i] == kCore1StackFill) ++i;
    return 4 * (kCore1StackWords - i);
}
uint8_t g_scratch[32];  // the DCS driver's big-endian buffer (commands only: pixels go by DMA)
pico::Spi1Transport g_spi;
qr::display::DcsPanel* g_panel = nullptr;

const char* const kModeNames[] = {"diffuse", "gouraud", "phong"};
const qr::Shading kModes[] = {qr::Shading::diffuse, qr::Shading::gouraud, qr::Shading::phong};
constexpr int kFramePoses[] = {0, 0, 3, 4, 1, 2};
constexpr int kFramesPerMode = sizeof kFramePoses / sizeof kFramePoses[0];
constexpr int kFrames = 3 * kFramesPerMode;
static_assert(qr_scene::kPoseCount >= 5, "the frame list uses poses 0 to 4 (QR_PICO_POSES)");

struct FrameLog {
    uint8_t mode, pose;
    bool drawn;
    qr::RenderStats stats;
    qr::display::UpdateResult update;  // summed over the strips
};
FrameLog g_log[kFrames];

void sio_set(int pin) { reg(kSio + kSioOutSet) = 1u << pin; }
void sio_clr(int pin) { reg(kSio + kSioOutClr) = 1u << pin; }
void sio_toggle(int pin) { reg(kSio + kSioOutXor) = 1u << pin; }
void sio_out(int pin) {
    sio_clr(pin);
    reg(kSio + kSioOeSet) = 1u << pin;
    reg(gpio_ctrl(pin)) = kFuncSio;
}

void uart_line(Text& t) {
    t << "\n";
    pico::uart_puts(t.c_str());
    t.clear();
}

// --- The send queue ---------------------------------------------------------
// Written by the core (push), read by pump(), which runs in the DMA
// interrupt or, with interrupts masked, from push() when nothing is in
// flight. An entry is a window (CASET/RASET + RAMWR, D/C low: the transport
// waits for the idle SPI), pixels (one DMA transfer; pump returns until its
// completion interrupt), the end of a strip (its colour buffer is free
// again) or the end of a frame (once the SPI is idle: GP27, the backlight
// after the first frame).
enum OpKind : uint8_t { kOpWindow, kOpPixels, kOpStripDone, kOpFrameDone };
struct Op {
    OpKind kind;
    uint16_t x0, y0, x1, y1;
    const uint16_t* px;
    uint32_t n;
};
constexpr uint32_t kQueueLen = 256;  // a power of two; a full queue makes push() wait
static_assert((kQueueLen & (kQueueLen - 1)) == 0, "kQueueLen: a power of two");
Op g_ops[kQueueLen];
volatile uint32_t g_head = 0, g_tail = 0;  // entries pushed, entries taken
volatile bool g_busy = false;              // a DMA transfer of the queue is in flight
volatile uint32_t g_strips_done = 0;       // strips whose pixels the DMA has read
volatile bool g_bus_ok = true;
uint32_t g_strips_queued = 0;

void pump() {
    while (g_tail != g_head) {
        const Op& o = g_ops[g_tail & (kQueueLen - 1)];
        g_tail = g_tail + 1;
        switch (o.kind) {
            case kOpWindow:
                if (!g_panel->set_window(o.x0, o.y0, o.x1, o.y1) || !g_panel->begin_write()) g_bus_ok = false;
                break;
            case kOpPixels:
                g_spi.start_pixels(o.px, o.n);
                g_busy = true;
                return;
            case kOpStripDone:
                g_strips_done = g_strips_done + 1;
                break;
            case kOpFrameDone:
                g_spi.wait_idle();
                sio_toggle(kPinFrameSent);             // the frame is on the panel
                if (o.n == 0) g_spi.backlight(true);  // the first frame filled the glass
                break;
        }
    }
    g_busy = false;
}

extern "C" void qr_pico_dma_irq0(void) {
    reg(kDma + kDmaInts0) = 1u;
    pump();
}

void push(const Op& o) {
    while (g_head - g_tail >= kQueueLen) {  // the interrupt takes entries
    }
    g_ops[g_head & (kQueueLen - 1)] = o;
    __asm volatile("" ::: "memory");
    g_head = g_head + 1;
    __asm volatile("cpsid i" ::: "memory");
    if (!g_busy) pump();
    __asm volatile("cpsie i" ::: "memory");
}

void drain_queue() {
    while (g_busy || g_tail != g_head) {
    }
    g_spi.wait_idle();
}

// The strips' updates into the queue.
class QueueSink final : public qr::display::UpdateSink {
public:
    bool window(uint16_t x0, uint16_t y0, uint16_t x1, uint16_t y1) override {
        push(Op{kOpWindow, x0, y0, x1, y1, nullptr, 0});
        return true;
    }
    bool pixels(const uint16_t* px, uint32_t count) override {
        push(Op{kOpPixels, 0, 0, 0, 0, px, count});
        return true;
    }
    bool rows(const uint16_t* first, uint32_t stride, uint16_t w, uint16_t h) override {
        if (stride == w) return pixels(first, static_cast<uint32_t>(w) * h);
        for (uint16_t r = 0; r < h; ++r) pixels(first + static_cast<uint32_t>(r) * stride, w);
        return true;
    }
};

// The vector table in RAM: the common one (firmware/boards/common/startup.c)
// plus the RP2040's 32 IRQs, DMA_IRQ_0 taken here, the others to the fault
// handler. VTOR needs a 256-byte alignment for 48 entries.
extern "C" void (*const qr_vectors[16])(void);
alignas(256) void (*g_vectors[16 + 32])(void);
void irq_init() {
    for (int i = 0; i < 16; ++i) g_vectors[i] = qr_vectors[i];
    for (int i = 16; i < 48; ++i) g_vectors[i] = qr_vectors[3];  // HardFault's: the board's fault hook
    g_vectors[16 + kIrqDma0] = qr_pico_dma_irq0;
    reg(kScbVtor) = reinterpret_cast<uint32_t>(g_vectors);
    reg(kDma + kDmaInte0) = 1u;  // channel 0
    reg(kNvicIser) = 1u << kIrqDma0;
}

// One frame: begin_frame, then per strip clear + render_rows into one colour
// strip while the queue sends the other; then the strip's update (the whole
// strip, or for partial updates what differs from the previous frame's rows)
// goes into the queue. A full frame opens one window for the whole frame.
bool render_and_send(const qr::SceneGraph& graph, qr::Shading mode, int frame, FrameLog& log) {
    qr::Workspace work{g_work, kWorkBytes};
    QueueSink sink;
    sio_toggle(kPinFrameStart);
    sio_set(kPinRender);
    bool drawn = qr::begin_frame(qr_scene::kScene, graph, mode, kW, kH, work);
    sio_clr(kPinRender);
    const bool compare = kPartial && g_prev_valid;
    for (int row0 = 0, s = 0; drawn && row0 < kH; row0 += kStripRows, ++s) {
        const int rows = kH - row0 < kStripRows ? kH - row0 : kStripRows;
        const uint32_t q = g_strips_queued;
        qr::pixel_t* color = g_strip_color[q & 1];
        while (g_strips_done + 1 < q) {  // strip q - 2 (the same buffer) has been read
        }
        qr::Target strip{kW, kH, color, g_strip_depth, row0, rows};
        sio_set(kPinRender);
        drawn = render_strip(qr_scene::kScene, strip, work, log.stats, nullptr,  // timed by the harness (GP26)
                             kTwoCores ? &g_pixels : nullptr);
        if (!drawn) {
            sio_clr(kPinRender);
            break;
        }
        qr::display::UpdateResult r{0, 0, 0};
        if (kPartial) {
            qr::pixel_t* prev = g_prev + static_cast<uint32_t>(row0) * kW;
            qr::display::send_band(sink, kW, static_cast<uint16_t>(row0), static_cast<uint16_t>(rows), color,
                                   compare ? prev : nullptr, kUpdate, &r);
            memcpy(prev, color, sizeof(qr::pixel_t) * kW * static_cast<uint32_t>(rows));
        } else {
            if (s == 0) sink.window(0, 0, kW - 1, kH - 1);
            sink.pixels(color, static_cast<uint32_t>(kW * rows));
            r.changed_pixels = r.sent_pixels = static_cast<uint32_t>(kW * rows);
            r.windows = s == 0;
        }
        sio_clr(kPinRender);
        log.update.changed_pixels += r.changed_pixels, log.update.sent_pixels += r.sent_pixels;
        log.update.windows += r.windows;
        push(Op{kOpStripDone, 0, 0, 0, 0, nullptr, 0});
        g_strips_queued = q + 1;
    }
    g_prev_valid = kPartial && drawn;
    if (drawn) push(Op{kOpFrameDone, 0, 0, 0, 0, nullptr, static_cast<uint32_t>(frame)});
    return drawn;
}

}  // namespace

extern "C" void qr_board_fault(void) { pico::uart_puts("qraster-pico: fault\n"); }

int main() {
    pico::clock_init();
    pico::uart_init();
    sio_out(kPinRender);
    sio_out(kPinFrameSent);
    sio_out(kPinFrameStart);
    g_spi.init();
    irq_init();
    if (kTwoCores) {
        qr::reset_pixel_queue(g_pixels);
        for (uint32_t& w : g_core1_stack) w = kCore1StackFill;
        pico::launch_core1(core1_main, g_core1_stack + kCore1StackWords);
    }

    Text t;
    const uint32_t need =
        kPartial ? qr::workspace_bytes_all_modes(qr_scene::kScene) : qr::workspace_strip_bytes_all_modes(qr_scene::kScene);
    int failures = need <= kWorkBytes ? 0 : 1;
    qr::display::DcsPanel panel(g_spi, qr::display::kSt7789_240x240, g_scratch, sizeof g_scratch);
    static_assert(kW == 240 && kH == 240, "the Pico-LCD-1.3 is 240x240");
    const bool panel_ok = need <= kWorkBytes && panel.init(qr::display::Rotation::r0, false);
    g_panel = &panel;  // from here on the queue alone talks to the panel
    failures += !panel_ok;

    int frame = 0;
    for (int m = 0; panel_ok && m < 3; ++m)
        for (int i = 0; i < kFramesPerMode; ++i, ++frame) {
            const int k = kFramePoses[i];
            qr::SceneGraph graph;
            qr::init_scene_graph(qr_scene::kScene, &graph);
            graph.frame[qr_scene::kPosedFrame].to_parent = qr_scene::kMeshPoses[k];
            FrameLog& log = g_log[frame];
            log.mode = static_cast<uint8_t>(m), log.pose = static_cast<uint8_t>(k), log.stats = qr::RenderStats{};
            log.update = qr::display::UpdateResult{0, 0, 0};
            log.drawn = render_and_send(graph, kModes[m], frame, log);
            failures += !log.drawn;
        }
    drain_queue();
    failures += !g_bus_ok;

    t << "qraster-pico cpu=" << QR_MCU_CPU_NAME << " size=" << kW << "x" << kH << " panel=" << panel.spec().name
      << " strip_rows=" << kStripRows << " update=" << kUpdateName << " frames=" << kFrames
      << " prev_frame_bytes=" << (kPartial ? static_cast<uint32_t>(sizeof g_prev) : 0u) << " vertices=" << qr_scene::kVertexCount << " triangles=" << qr_scene::kTriangleCount
      << " workspace=" << need << " of " << kWorkBytes << (need <= kWorkBytes ? "" : " TOO SMALL")
      << (panel_ok ? "" : " PANEL INIT FAILED") << (g_bus_ok ? "" : " BUS FAILED");
    uart_line(t);
    for (int f = 0; f < frame; ++f) {
        const FrameLog& l = g_log[f];
        t << "frame " << f << " mode=" << kModeNames[l.mode] << " pose=" << static_cast<int>(l.pose)
          << " rotate=" << qr_scene::kPoseNames[l.pose] << (l.drawn ? "" : " FAILED") << " shaded=" << l.stats.shaded
          << " fragments=" << l.stats.fragments << " rasterized=" << l.stats.rasterized << " kept=" << l.stats.kept << " culled=" << l.stats.culled
          << " update=" << kUpdateName << " changed_pixels=" << l.update.changed_pixels
          << " sent_pixels=" << l.update.sent_pixels << " windows=" << l.update.windows;
        uart_line(t);
    }
    const bool stack_ok = qr_stack_used() < qr_stack_size();
    failures += !stack_ok;
    const bool core1_stack_ok = !kTwoCores || core1_stack_used() < 4 * kCore1StackWords;
    failures += !core1_stack_ok;
    const qr::display::BusCounts& c = panel.counts();
    t << "stack_used=" << qr_stack_used() << " of " << qr_stack_size() << (stack_ok ? "" : " OVERFLOW") << " cores="
      << QR_PICO_CORES;
    if (kTwoCores) t << " core1_stack_used=" << core1_stack_used() << " of " << 4 * kCore1StackWords << (core1_stack_ok ? "" : " OVERFLOW");
    t
      << " command_bytes=" << c.command_bytes << " param_bytes=" << c.param_bytes;
    uart_line(t);
    t << "qraster-pico: done failures=" << failures;
    uart_line(t);
    pico::uart_flush();
    for (;;) __asm volatile("wfi");
}
