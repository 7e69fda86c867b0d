// Instruction counting and the core's profiling hook for the firmware builds.
//
// SysTick runs free (reload 0xFFFFFF) on the processor clock. Under QEMU with
// -icount shift=0 the virtual clock advances 1 ns per instruction, so a tick
// of a 25 MHz clock (mps2-an385) is 40 instructions; qr_calibrate() measures
// the ratio on a loop of known length instead of assuming it.
//
// The cross build force-includes this header into the pipeline and defines
// QR_PROFILE(stage)=qr_profile_mark(stage): at each stage transition of the
// core (pipeline.h: frame, vertex, setup, pixel) the ticks since the last mark
// go to the stage that was running. One mark is a dozen instructions, inlined.
#pragma once
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define QR_SYST_CSR (*(volatile uint32_t*)0xE000E010u)
#define QR_SYST_RVR (*(volatile uint32_t*)0xE000E014u)
#define QR_SYST_CVR (*(volatile uint32_t*)0xE000E018u)
#define QR_TICK_MASK 0x00FFFFFFu  // SysTick counts down, 24 bits

struct QrProfile {
    uint32_t last;      // SysTick value at the last mark
    uint32_t stage;     // stage running since then
    uint32_t ticks[4];  // per stage: frame (uniforms, cache reset, ...), vertex, setup, pixel
};
extern struct QrProfile qr_profile;

static inline uint32_t qr_ticks_now(void) { return QR_SYST_CVR; }
static inline uint32_t qr_ticks_since(uint32_t then) { return (then - QR_SYST_CVR) & QR_TICK_MASK; }

static inline void qr_profile_mark(int stage) {
    const uint32_t now = QR_SYST_CVR;
    qr_profile.ticks[qr_profile.stage] += (qr_profile.last - now) & QR_TICK_MASK;
    qr_profile.last = now;
    qr_profile.stage = (uint32_t)stage;
}

void qr_ticks_start(void);  // SysTick free-running on the processor clock
void qr_count_loop(uint32_t n);  // count_loop.S: n > 0 times (subs, bne), 2n instructions
void qr_profile_reset(void);

// Ticks for a loop of known instruction count: instructions = ticks * milli / 1000.
struct QrCalibration {
    uint32_t instructions, ticks, milli_instructions_per_tick;
};
struct QrCalibration qr_calibrate(void);
uint32_t qr_ticks_to_instructions(const struct QrCalibration* c, uint32_t ticks);

#ifdef __cplusplus
}
#endif
