// qraster_bench: host time per frame of the integer core on the default scene
// (240x240, RGB565), one benchmark per shading mode, with Google Benchmark.
//
//   frame/<mode>   clear + render(); counters: covered_px (RenderStats::shaded),
//                  time_per_px (CPU time per covered pixel, seconds: "40ns"),
//                  triangles (rasterized)
//   clear          clear_target() alone (part of every frame/<mode>)
//
// Built a second time as qraster_bench_stages (QR_BENCH_STAGES), linked with
// its own copy of the pipeline whose QR_PROFILE marks read the TSC
// (host_profile.h); it adds
//   stages/<mode>  render() with per-stage counters: <stage>_pct, the share of
//                  the TSC ticks, and <stage>_ns, that share of the thread's
//                  CPU time per frame, for the uniforms/cache reset ("frame"),
//                  vertex, setup and pixel stages; marks per frame. A mark
//                  costs a few ns: compare this program's frame/<mode> (the
//                  profiled pipeline, marks taken but unused) with
//                  qraster_bench's to see the overhead.
//
// A benchmark, not a test: it prints figures and checks nothing (CTest only
// runs it briefly, bench_smoke). Usage: qraster_bench [--scene FILE] [benchmark flags]
#include <benchmark/benchmark.h>
#include <time.h>

#include <cstdio>
#include <cstring>
#include <memory>
#include <string>

#include "convert.h"
#include "frame_runner.h"
#include "gltf_scene.h"
#include "reference.h"
#include "simulate.h"

#ifdef QR_BENCH_STAGES
#include "host_profile.h"
QrBenchProfile qr_bench_profile;
#endif

#ifndef QR_DEFAULT_SCENE
#define QR_DEFAULT_SCENE "assets/bunny.gltf"
#endif

namespace {

using namespace qr;
using namespace qr::host;

constexpr int kSize = 240;
std::unique_ptr<ConvertedScene> g_scene;

void set_frame_counters(benchmark::State& state, const RenderStats& st) {
    state.counters["covered_px"] = benchmark::Counter(st.shaded);
    state.counters["triangles"] = benchmark::Counter(st.rasterized);
    // Covered pixels per second, inverted: seconds per covered pixel (printed as e.g. "40ns").
    state.counters["time_per_px"] =
        benchmark::Counter(st.shaded, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

void bm_frame(benchmark::State& state, Mode mode) {
    bench::FrameRunner runner(*g_scene, kSize, kSize);
    RenderStats st{};
    for (auto _ : state) {
        st = runner.frame(shading_of(mode));
        benchmark::DoNotOptimize(runner.color().data());
        benchmark::ClobberMemory();
    }
    set_frame_counters(state, st);
}

void bm_clear(benchmark::State& state) {
    bench::FrameRunner runner(*g_scene, kSize, kSize);
    for (auto _ : state) {
        runner.clear();
        benchmark::DoNotOptimize(runner.color().data());
        benchmark::ClobberMemory();
    }
}

#ifdef QR_BENCH_STAGES
double thread_cpu_ns() {
    timespec ts;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return ts.tv_sec * 1e9 + ts.tv_nsec;
}

void bm_stages(benchmark::State& state, Mode mode) {
    bench::FrameRunner runner(*g_scene, kSize, kSize);
    RenderStats st{};
    uint64_t ticks[4] = {0, 0, 0, 0}, marks = 0;
    double cpu_ns = 0;
    for (auto _ : state) {
        runner.clear();
        const double t0 = thread_cpu_ns();
        qr_bench_profile = QrBenchProfile{};
        qr_bench_profile.last = qr_bench_ticks();
        st = runner.render_only(shading_of(mode));
        qr_bench_mark(kStageFrame);  // close the last stage
        cpu_ns += thread_cpu_ns() - t0;
        for (int k = 0; k < 4; ++k) ticks[k] += qr_bench_profile.ticks[k];
        marks += qr_bench_profile.marks - 1;
        benchmark::DoNotOptimize(runner.color().data());
    }
    set_frame_counters(state, st);
    const double n = static_cast<double>(state.iterations());
    const double total = static_cast<double>(ticks[0] + ticks[1] + ticks[2] + ticks[3]);
    const char* names[4] = {"frame", "vertex", "setup", "pixel"};
    for (int k = 0; k < 4; ++k) {
        const double share = total > 0 ? ticks[k] / total : 0.0;
        state.counters[std::string(names[k]) + "_pct"] = benchmark::Counter(100.0 * share);
        state.counters[std::string(names[k]) + "_ns"] = benchmark::Counter(share * cpu_ns / n);
    }
    state.counters["marks"] = benchmark::Counter(static_cast<double>(marks) / n);
}
#endif

}  // namespace

int main(int argc, char** argv) {
    std::string scene = QR_DEFAULT_SCENE;
    // Our own flag first; the rest goes to Google Benchmark.
    int out = 1;
    for (int i = 1; i < argc; ++i) {
        if (std::strncmp(argv[i], "--scene=", 8) == 0) scene = argv[i] + 8;
        else if (std::strcmp(argv[i], "--scene") == 0 && i + 1 < argc) scene = argv[++i];
        else argv[out++] = argv[i];
    }
    argc = out;
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 2;
    try {
        g_scene = convert_scene(load_gltf_scene(scene));
    } catch (const std::exception& e) {
        std::fprintf(stderr, "qraster_bench: %s: %s\n", scene.c_str(), e.what());
        return 1;
    }
    benchmark::AddCustomContext("scene", scene);
    benchmark::AddCustomContext("size", std::to_string(kSize) + "x" + std::to_string(kSize) + " RGB565");
    benchmark::AddCustomContext("triangles", std::to_string(g_scene->fixed.triangle_count));
    for (Mode m : {Mode::diffuse, Mode::gouraud, Mode::phong})
        benchmark::RegisterBenchmark((std::string("frame/") + mode_name(m)).c_str(), bm_frame, m)->Unit(benchmark::kMicrosecond);
    benchmark::RegisterBenchmark("clear", bm_clear)->Unit(benchmark::kMicrosecond);
#ifdef QR_BENCH_STAGES
    for (Mode m : {Mode::diffuse, Mode::gouraud, Mode::phong})
        benchmark::RegisterBenchmark((std::string("stages/") + mode_name(m)).c_str(), bm_stages, m)->Unit(benchmark::kMicrosecond);
#endif
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}
