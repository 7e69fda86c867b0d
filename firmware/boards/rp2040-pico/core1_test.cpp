// Device test of the second core (firmware.pico.core1, run by
// tools/pico/run.mjs --no-panel): core 0 launches core 1 (core1.h) on its own
// stack; core 1 checks its CPUID and serves commands from the FIFO. The work:
// a checksum of each half of a shared buffer, timed by core 0's SysTick (in
// clk_sys cycles) once on core 0 alone and once with core 1 doing the second
// half while core 0 does the first. Values go both ways through the FIFOs
// (the work's bounds, the results, an echo of 16 values) and through shared
// RAM; the FIFO's error flags are checked (WOF: a write to a full FIFO is
// dropped; ROE: a read of an empty one). Core 0 checks everything and prints
//   qraster-pico core1-test cpu0=0 cpu1=1 words=N one_core_cycles=A two_core_cycles=B permille=P ... result=ok
// (P = 1000 B / A, required within 450..550: the work splits in two),
// "frame 0 phase=one_core", "frame 1 phase=two_cores" (the two timings are
// the harness's frames: see main) and "qraster-pico: done failures=N".
#include "board.h"
#include "core1.h"
#include "pico_board.h"
#include "rp2040.h"
#include "text.h"

using namespace rp2040;

namespace {

constexpr uint32_t kWords = 16384;  // 64 KB of SRAM, shared
constexpr uint32_t kHalf = kWords / 2;
uint32_t g_buf[kWords];
alignas(8) uint32_t g_core1_stack[256];
volatile uint32_t g_core1_id = 0xffffffffu;  // core 1's cpu_id(), through RAM
volatile uint32_t g_core1_sum = 0;           // core 1's checksum, through RAM
volatile uint32_t g_holding = 0;             // core 1 took kCmdHold
volatile uint32_t g_release = 0;             // core 0 lets core 1 drain a full FIFO

constexpr int kPinRender = 26, kPinFrameSent = 27, kPinFrameStart = 28;  // the harness's timing pins
enum Cmd : uint32_t { kCmdSum = 1, kCmdEcho = 2, kCmdHold = 3, kCmdSleep = 4 };

// FNV-1a over words with a shift: order-dependent, about 9 cycles a word.
uint32_t checksum(const uint32_t* p, uint32_t n) {
    uint32_t h = 2166136261u;
    for (uint32_t i = 0; i < n; ++i) {
        h = (h ^ p[i]) * 16777619u;
        h ^= h >> 13;
    }
    return h;
}

uint32_t systick() { return reg(kSystCvr); }
uint32_t elapsed(uint32_t since) { return (since - systick()) & 0xffffffu; }  // SysTick counts down, 24 bits

// Core 1: report its id, then serve commands.
[[noreturn]] void core1_main() {
    g_core1_id = pico::cpu_id();
    pico::fifo_push_blocking(pico::cpu_id());
    for (;;) {
        const uint32_t cmd = pico::fifo_pop_blocking();
        if (cmd == kCmdSum) {
            const uint32_t first = pico::fifo_pop_blocking(), count = pico::fifo_pop_blocking();
            const uint32_t s = checksum(g_buf + first, count);
            g_core1_sum = s;
            pico::fifo_push_blocking(s);
        } else if (cmd == kCmdEcho) {
            const uint32_t v = pico::fifo_pop_blocking();
            pico::fifo_push_blocking(v * 3u + 1u);
        } else if (cmd == kCmdHold) {
            g_holding = 1;
            while (!g_release) __asm volatile("wfe" ::: "memory");
            uint32_t sum = 0;
            for (int i = 0; i < 8; ++i) sum += pico::fifo_pop_blocking();
            pico::fifo_push_blocking(sum);
        } else {
            for (;;) __asm volatile("wfe");  // kCmdSleep (or anything else)
        }
    }
}

}  // namespace

extern "C" void qr_board_fault(void) { pico::uart_puts("qraster-pico: fault\n"); }

int main() {
    pico::clock_init();
    pico::uart_init();
    reg(kSystRvr) = 0xffffffu;
    reg(kSystCvr) = 0;
    reg(kSystCsr) = kSystEnable | kSystClkCpu;

    uint32_t x = 12345u;  // the buffer: an LCG's words
    for (uint32_t i = 0; i < kWords; ++i) g_buf[i] = x = x * 1664525u + 1013904223u;

    int failures = 0;
    const uint32_t cpu0 = pico::cpu_id();
    failures += cpu0 != 0;

    pico::launch_core1(core1_main, g_core1_stack + sizeof g_core1_stack / sizeof g_core1_stack[0]);
    const uint32_t cpu1 = pico::fifo_pop_blocking();
    failures += cpu1 != 1 || g_core1_id != 1;

    // The two phases are the report's frames 0 and 1 (GP28 toggles at a
    // start, GP26 high while working, GP27 toggles at the end), so the
    // harness's per-frame core1_busy_cycles shows core 1 asleep in the first.
    const int pins[] = {kPinRender, kPinFrameSent, kPinFrameStart};
    for (int pin : pins) {
        reg(kSio + kSioOutClr) = 1u << pin;
        reg(kSio + kSioOeSet) = 1u << pin;
        reg(gpio_ctrl(pin)) = kFuncSio;
    }
    // Frame 0: both halves on core 0 alone (core 1 waits in WFE).
    reg(kSio + kSioOutXor) = 1u << kPinFrameStart;
    reg(kSio + kSioOutSet) = 1u << kPinRender;
    uint32_t t = systick();
    const uint32_t ref_a = checksum(g_buf, kHalf);
    const uint32_t ref_b = checksum(g_buf + kHalf, kWords - kHalf);
    const uint32_t one_core = elapsed(t);
    reg(kSio + kSioOutClr) = 1u << kPinRender;
    reg(kSio + kSioOutXor) = 1u << kPinFrameSent;

    // Frame 1: the second half on core 1 while core 0 does the first.
    reg(kSio + kSioOutXor) = 1u << kPinFrameStart;
    reg(kSio + kSioOutSet) = 1u << kPinRender;
    t = systick();
    pico::fifo_push_blocking(kCmdSum);
    pico::fifo_push_blocking(kHalf);
    pico::fifo_push_blocking(kWords - kHalf);
    const uint32_t a = checksum(g_buf, kHalf);
    const uint32_t b = pico::fifo_pop_blocking();
    const uint32_t two_core = elapsed(t);
    reg(kSio + kSioOutClr) = 1u << kPinRender;
    reg(kSio + kSioOutXor) = 1u << kPinFrameSent;
    const bool sums_ok = a == ref_a && b == ref_b && g_core1_sum == ref_b;
    failures += !sums_ok;
    const uint32_t permille = one_core ? two_core * 1000u / one_core : 0;
    const bool split_ok = permille >= 450 && permille <= 550;
    failures += !split_ok;

    // Values both ways: core 1 answers v with 3 v + 1.
    uint32_t echo_ok = 0;
    for (uint32_t i = 0, v = 7; i < 16; ++i, v = v * 2654435761u + 1u) {
        pico::fifo_push_blocking(kCmdEcho);
        pico::fifo_push_blocking(v);
        echo_ok += pico::fifo_pop_blocking() == v * 3u + 1u;
    }
    failures += echo_ok != 16;

    // The FIFO's flags: core 1 holds off while core 0 fills its FIFO (8
    // values), a ninth write is dropped (WOF), a read of the empty RX FIFO
    // sets ROE; a write to FIFO_ST clears both.
    bool flags_ok = pico::fifo_take_errors() == 0;
    pico::fifo_push_blocking(kCmdHold);
    while (!g_holding) {  // until core 1 took the command (its TX FIFO to us is empty)
    }
    uint32_t pushed = 0, expect = 0;
    for (uint32_t v = 100; pico::fifo_wready(); ++v) reg(kSio + kSioFifoWr) = v, expect += v, ++pushed;
    flags_ok = flags_ok && pushed == 8 && !(reg(kSio + kSioFifoSt) & (kSioFifoRdy | kSioFifoWof));
    reg(kSio + kSioFifoWr) = 999u;  // dropped
    flags_ok = flags_ok && (reg(kSio + kSioFifoSt) & (kSioFifoWof | kSioFifoRoe)) == kSioFifoWof;
    const uint32_t none = reg(kSio + kSioFifoRd);  // RX is empty: ROE
    flags_ok = flags_ok && none == 0;
    flags_ok = flags_ok && pico::fifo_take_errors() == (kSioFifoWof | kSioFifoRoe) &&
               (reg(kSio + kSioFifoSt) & (kSioFifoWof | kSioFifoRoe)) == 0;
    g_release = 1;
    __asm volatile("sev" ::: "memory");
    flags_ok = flags_ok && pico::fifo_pop_blocking() == expect;
    failures += !flags_ok;
    pico::fifo_push_blocking(kCmdSleep);

    Text line;
    line << "qraster-pico core1-test cpu0=" << cpu0 << " cpu1=" << cpu1 << " words=" << kWords
         << " one_core_cycles=" << one_core << " two_core_cycles=" << two_core << " permille=" << permille
         << " sums=" << (sums_ok ? "ok" : "WRONG") << " echo=" << echo_ok << "/16" << " fifo_flags=" << (flags_ok ? "ok" : "WRONG")
         << " result=" << (failures ? "FAIL" : "ok") << "\n";
    pico::uart_puts(line.c_str());
    line.clear();
    line << "frame 0 phase=one_core\nframe 1 phase=two_cores\n";
    pico::uart_puts(line.c_str());
    line.clear();
    line << "qraster-pico: done failures=" << failures << "\n";
    pico::uart_puts(line.c_str());
    pico::uart_flush();
    for (;;) __asm volatile("wfi");
}
