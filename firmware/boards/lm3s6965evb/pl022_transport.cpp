#include "pl022_transport.h"

#include "board.h"
#include "lm3s6965.h"
#include "profile.h"

using namespace lm3s;

namespace {
constexpr uint32_t kPinClk = 1u << 2, kPinFss = 1u << 3, kPinTx = 1u << 5;  // port A
constexpr uint32_t kPinDc = 1u << 7;                                      // port C
constexpr uint32_t kPinSdCs = 1u << 0;                                    // port D

// The strip the interrupt is sending. Owned by the interrupt while `busy`
// (main writes it only with TXIM clear, before it sets `busy` and TXIM);
// the interrupt clears TXIM before it clears `busy`.
struct StripJob {
    const uint8_t* volatile next;  // the next pixel pair
    volatile uint32_t pairs;       // pixel pairs (bytes) still to queue
    volatile bool busy;
};
StripJob g_job;
volatile uint32_t g_irq_bytes, g_irq_strips, g_irq_entries;

inline void barrier() { __asm volatile("dsb" ::: "memory"); }

void drain_rx() {
    while (reg(kSsi0 + kSsiSr) & kSsiSrRne) (void)read(kSsi0 + kSsiDr);
}
// Idle: the TX FIFO empty, nothing shifting (BSY clear), the RX FIFO drained.
void wait_idle() {
    while ((reg(kSsi0 + kSsiSr) & (kSsiSrBsy | kSsiSrTfe)) != kSsiSrTfe) drain_rx();
    drain_rx();
}
inline uint32_t level(uint8_t v) { return v > 15 ? 15u : v; }
}  // namespace

// SSI0's vector (IRQ 7). Queues up to a FIFO's worth of the strip per entry
// (on the hardware the interrupt returns once the FIFO is half empty again),
// draining the receive FIFO as it goes: the OLED sends nothing back, and
// QEMU's PL022 stalls the transmitter while the receive FIFO is full.
extern "C" void qr_ssi0_isr(void) {
    g_irq_entries = g_irq_entries + 1;
    if (!g_job.busy) {  // nothing to send (a stale request): stop asking
        reg(kSsi0 + kSsiIm) = 0;
        return;
    }
    const uint8_t* p = g_job.next;
    uint32_t left = g_job.pairs, sent = 0;
    while (left && sent < kSsiFifoDepth && (reg(kSsi0 + kSsiSr) & kSsiSrTnf)) {
        reg(kSsi0 + kSsiDr) = level(p[0]) << 4 | level(p[1]);
        p += 2, --left, ++sent;
        drain_rx();
    }
    g_job.next = p;
    g_job.pairs = left;
    g_irq_bytes = g_irq_bytes + sent;
    if (!left) {  // the last byte is in the FIFO: hand the job back to main
        reg(kSsi0 + kSsiIm) = 0;
        g_irq_strips = g_irq_strips + 1;
        barrier();
        g_job.busy = false;
    }
}

// The device vectors after the 16 system ones (sections.ld): IRQ 0..7, SSI0 the last.
extern "C" __attribute__((section(".vectors.device"), used)) void (*const qr_device_vectors[kIrqCount])(void) = {
    qr_default_handler, qr_default_handler, qr_default_handler, qr_default_handler,  // GPIO A-D
    qr_default_handler, qr_default_handler, qr_default_handler,                      // GPIO E, UART0, UART1
    qr_ssi0_isr,                                                                     // SSI0
};
static_assert(kIrqSsi0 == kIrqCount - 1, "SSI0 is the last device vector of the table");

void Pl022Transport::init() {
    reg(kRcgc1) |= kRcgc1Ssi0;
    reg(kRcgc2) |= kRcgc2GpioA | kRcgc2GpioC | kRcgc2GpioD;
    (void)read(kRcgc2);  // a few cycles before the peripherals may be touched

    // SSI pins to the SSI (alternate function), 8 mA, pull-up as the vendor driver does.
    const uint32_t ssi = kPinClk | kPinFss | kPinTx;
    reg(kGpioA + kGpioAfsel) |= ssi;
    reg(kGpioA + kGpioDr8r) |= ssi;
    reg(kGpioA + kGpioPur) |= ssi;
    reg(kGpioA + kGpioDen) |= ssi;
    // D/C: output, data level to start with.
    reg(kGpioC + kGpioDir) |= kPinDc;
    reg(kGpioC + kGpioDr8r) |= kPinDc;
    reg(kGpioC + kGpioDen) |= kPinDc;
    gpio_data(kGpioC, kPinDc) = kPinDc;
    // The SD card's chip select: output, high (deselected).
    reg(kGpioD + kGpioDir) |= kPinSdCs;
    reg(kGpioD + kGpioDen) |= kPinSdCs;
    gpio_data(kGpioD, kPinSdCs) = kPinSdCs;

    reg(kSsi0 + kSsiCr1) = 0;                     // disabled, master
    reg(kSsi0 + kSsiCpsr) = 2;                    // 8 MHz / 2 / (1 + SCR 0) = 4 MHz
    reg(kSsi0 + kSsiCr0) = (1u << 6) | (8u - 1);  // SPO = 1, SPH = 0, Motorola SPI, 8-bit frames
    reg(kSsi0 + kSsiIm) = 0;                      // no interrupt until a strip is handed over
    reg(kSsi0 + kSsiCr1) = kSsiCr1Sse;
    drain_rx();
    g_job.busy = false;
    reg(kNvicIser0) = 1u << kIrqSsi0;  // SSI0 in the NVIC (PRIMASK is clear from reset)
}

bool Pl022Transport::write(bool data, const uint8_t* bytes, uint32_t count) {
    wait_strip();
    wait_idle();  // D/C may change only once the previous bytes are out
    gpio_data(kGpioC, kPinDc) = data ? kPinDc : 0;
    for (uint32_t i = 0; i < count; ++i) {
        while (!(reg(kSsi0 + kSsiSr) & kSsiSrTnf)) drain_rx();
        reg(kSsi0 + kSsiDr) = bytes[i];
        drain_rx();  // the OLED sends nothing back; keep the receive FIFO from filling
    }
    wait_idle();
    if (data) polled_data_ += count;
    return true;
}

bool Pl022Transport::send_gray4(const uint8_t* pixels, uint32_t count) {
    if (g_job.busy || count == 0 || (count & 1)) return false;
    wait_idle();  // D/C to data only once the previous bytes are out
    gpio_data(kGpioC, kPinDc) = kPinDc;
    g_job.next = pixels;
    g_job.pairs = count / 2;
    g_job.busy = true;
    barrier();
    reg(kSsi0 + kSsiIm) = kSsiImTxim;  // from here the interrupt owns the job
    return true;
}

bool Pl022Transport::strip_busy() const { return g_job.busy; }

void Pl022Transport::wait_strip() {
    // Interrupts masked between the test and the WFI, so the interrupt that
    // ends the strip cannot slip in between and leave the core asleep; WFI
    // wakes on a pending interrupt even while masked, and it runs at cpsie.
    for (;;) {
        __asm volatile("cpsid i" ::: "memory");
        if (!g_job.busy) break;
        __asm volatile("wfi");
        __asm volatile("cpsie i" ::: "memory");
    }
    __asm volatile("cpsie i" ::: "memory");
}

uint32_t Pl022Transport::interrupt_bytes() const { return g_irq_bytes; }
uint32_t Pl022Transport::interrupt_strips() const { return g_irq_strips; }
uint32_t Pl022Transport::interrupt_entries() const { return g_irq_entries; }

bool Pl022Transport::reset(bool) { return true; }      // no reset line on this board
bool Pl022Transport::backlight(bool) { return true; }  // an OLED: no backlight

void Pl022Transport::delay_ms(uint32_t ms) {
    // A loop of (subs, bne): 3 cycles per iteration on the Cortex-M3 (as the
    // vendor library's SysCtlDelay). No device register is polled, which
    // under QEMU's -icount would be slow in real time.
    for (; ms; --ms) qr_count_loop(kSysClockHz / 1000 / 3);
}
