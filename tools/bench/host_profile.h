// The core's profiling hook (QR_PROFILE, pipeline.h) on the host, for
// qraster_bench_stages: force-included into its own copy of the pipeline,
// which is then built with -DQR_PROFILE(stage)=qr_bench_mark(stage). As in
// the firmware (firmware/boards/common/profile.h), the ticks since the last
// mark go to the stage that was running. Ticks are the TSC on x86 (a few ns
// per read) and CLOCK_MONOTONIC elsewhere; the benchmark only uses their
// shares, scaled by its own wall-clock time per frame.
#pragma once
#include <stdint.h>

#if defined(__x86_64__) || defined(__i386__)
#include <x86intrin.h>
static inline uint64_t qr_bench_ticks(void) { return __rdtsc(); }
#else
#include <time.h>
static inline uint64_t qr_bench_ticks(void) {
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return static_cast<uint64_t>(ts.tv_sec) * 1000000000u + static_cast<uint64_t>(ts.tv_nsec);
}
#endif

struct QrBenchProfile {
    uint64_t last;      // ticks at the last mark
    uint32_t stage;     // stage running since then (qr::Stage)
    uint64_t ticks[4];  // frame (uniforms, cache reset), vertex, setup, pixel
    uint64_t marks;
};
extern QrBenchProfile qr_bench_profile;

static inline void qr_bench_mark(int stage) {
    const uint64_t now = qr_bench_ticks();
    qr_bench_profile.ticks[qr_bench_profile.stage] += now - qr_bench_profile.last;
    qr_bench_profile.last = now;
    qr_bench_profile.stage = static_cast<uint32_t>(stage);
    ++qr_bench_profile.marks;
}
