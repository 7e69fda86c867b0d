#include "profile.h"

extern "C" {

QrProfile qr_profile;

void qr_ticks_start(void) {
    QR_SYST_CSR = 0;
    QR_SYST_RVR = QR_TICK_MASK;
    QR_SYST_CVR = 0;      // any write clears the counter; it reloads on the next tick
    QR_SYST_CSR = 1u | 4u;  // ENABLE | CLKSOURCE (processor clock), no interrupt
}

void qr_profile_reset(void) {
    qr_profile.stage = 0;
    for (uint32_t& t : qr_profile.ticks) t = 0;
    qr_profile.last = QR_SYST_CVR;
}

static uint32_t loop_ticks(uint32_t n) {
    const uint32_t t0 = qr_ticks_now();
    qr_count_loop(n);
    return qr_ticks_since(t0);
}

QrCalibration qr_calibrate(void) {
    // The difference of two loops cancels the cost of the call and of reading the counter.
    const uint32_t n1 = 25000, n2 = 125000;
    const uint32_t t1 = loop_ticks(n1), t2 = loop_ticks(n2);
    QrCalibration c;
    c.instructions = 2 * (n2 - n1);
    c.ticks = t2 - t1;
    c.milli_instructions_per_tick =
        c.ticks ? static_cast<uint32_t>((static_cast<uint64_t>(c.instructions) * 1000 + c.ticks / 2) / c.ticks) : 0;
    return c;
}

uint32_t qr_ticks_to_instructions(const QrCalibration* c, uint32_t ticks) {
    return static_cast<uint32_t>((static_cast<uint64_t>(ticks) * c->milli_instructions_per_tick + 500) / 1000);
}

}  // extern "C"
