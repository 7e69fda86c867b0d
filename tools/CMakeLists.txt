# Host tools.

# scene_to_c: a glTF scene as const C++ data for the firmware (firmware/boards runs it).
add_executable(scene_to_c scene_to_c.cpp)
target_link_libraries(scene_to_c PRIVATE qraster_host)
target_compile_options(scene_to_c PRIVATE -Wall -Wextra)

# panel_decode: a qraster-panel capture replayed through the panel-controller model (docs/panel.md).
add_executable(panel_decode panel_decode.cpp)
target_link_libraries(panel_decode PRIVATE qraster_panel_capture qraster_host)
target_compile_options(panel_decode PRIVATE -Wall -Wextra)

# qraster_bench: host time per frame and per covered pixel of each mode on the
# default scene (Google Benchmark). Not a test: CTest only checks it runs.
find_package(benchmark REQUIRED)
add_executable(qraster_bench bench/qraster_bench.cpp)
target_link_libraries(qraster_bench PRIVATE qraster_host benchmark::benchmark)
target_include_directories(qraster_bench PRIVATE bench)
target_compile_definitions(qraster_bench PRIVATE QR_DEFAULT_SCENE="${PROJECT_SOURCE_DIR}/assets/bunny.gltf")
target_compile_options(qraster_bench PRIVATE -Wall -Wextra)
# Debian's Google Benchmark is 1.7: --benchmark_min_time takes seconds without the "s" suffix.
add_test(NAME bench_smoke COMMAND qraster_bench --benchmark_min_time=0.01)
set_tests_properties(bench_smoke PROPERTIES LABELS bench)

# qraster_bench_stages: the same plus a per-stage split, from its own copy of
# the RGB565 pipeline with the QR_PROFILE marks on (bench/host_profile.h). The
# program defines the pipeline's symbols itself, so the linker never takes
# qraster_pipeline_rgb565's from qraster_host.
get_target_property(qr_bench_pipe_srcs qraster_pipeline_rgb565 SOURCES)
get_target_property(qr_bench_pipe_dir qraster_pipeline_rgb565 SOURCE_DIR)
get_target_property(qr_bench_pipe_defs qraster_pipeline_rgb565 COMPILE_DEFINITIONS)
get_target_property(qr_bench_pipe_opts qraster_pipeline_rgb565 COMPILE_OPTIONS)
list(TRANSFORM qr_bench_pipe_srcs PREPEND "${qr_bench_pipe_dir}/")
add_library(qraster_bench_pipeline_profiled OBJECT ${qr_bench_pipe_srcs})
target_compile_definitions(qraster_bench_pipeline_profiled PRIVATE ${qr_bench_pipe_defs})
# (A function-like macro: COMPILE_DEFINITIONS drops those, so it goes in as -D.)
target_compile_options(qraster_bench_pipeline_profiled PRIVATE ${qr_bench_pipe_opts}
  "-DQR_PROFILE(stage)=qr_bench_mark(stage)" -include ${CMAKE_CURRENT_SOURCE_DIR}/bench/host_profile.h)
target_link_libraries(qraster_bench_pipeline_profiled PRIVATE qraster_core)
add_executable(qraster_bench_stages bench/qraster_bench.cpp $<TARGET_OBJECTS:qraster_bench_pipeline_profiled>)
target_link_libraries(qraster_bench_stages PRIVATE qraster_host benchmark::benchmark)
target_include_directories(qraster_bench_stages PRIVATE bench)
target_compile_definitions(qraster_bench_stages PRIVATE QR_BENCH_STAGES QR_DEFAULT_SCENE="${PROJECT_SOURCE_DIR}/assets/bunny.gltf")
target_compile_options(qraster_bench_stages PRIVATE -Wall -Wextra)
add_test(NAME bench_stages_smoke COMMAND qraster_bench_stages --benchmark_min_time=0.01)
set_tests_properties(bench_stages_smoke PROPERTIES LABELS bench)

# qraster_sweep_point: one point of the speed-against-error sweep (tools/report.sh
# builds it once per configuration, with QR_EXTRA_DEFINES): the default scene
# and ten more poses in each mode, one JSON line per mode.
add_executable(qraster_sweep_point report/sweep_point.cpp)
target_link_libraries(qraster_sweep_point PRIVATE qraster_host)
target_include_directories(qraster_sweep_point PRIVATE bench)
target_compile_definitions(qraster_sweep_point PRIVATE QR_DEFAULT_SCENE="${PROJECT_SOURCE_DIR}/assets/bunny.gltf")
target_compile_options(qraster_sweep_point PRIVATE -Wall -Wextra)

# ram_table: RAM per frame, whole frame against strips, per mode and panel size (docs/firmware.md).
add_executable(ram_table ram_table.cpp)
target_link_libraries(ram_table PRIVATE qraster_host)
# The boards' strip heights and caches, the same numbers their presets use.
include(${PROJECT_SOURCE_DIR}/firmware/boards/cmake/board_defaults.cmake)
target_compile_definitions(ram_table PRIVATE QR_DEFAULT_SCENE="${PROJECT_SOURCE_DIR}/assets/bunny.gltf"
  QR_DEFAULT_STRIP_ROWS=${QR_DEFAULT_STRIP_ROWS} QR_DEFAULT_MICROBIT_CACHE_SLOTS=${QR_DEFAULT_MICROBIT_CACHE_SLOTS}
  QR_DEFAULT_MICROBIT_CLUSTER_TRIANGLES=${QR_DEFAULT_MICROBIT_CLUSTER_TRIANGLES}
  QR_DEFAULT_OLED_STRIP_ROWS=${QR_DEFAULT_OLED_STRIP_ROWS} QR_DEFAULT_OLED_CACHE_SLOTS=${QR_DEFAULT_OLED_CACHE_SLOTS}
  QR_DEFAULT_PICO_STRIP_ROWS=${QR_DEFAULT_PICO_STRIP_ROWS})
target_compile_options(ram_table PRIVATE -Wall -Wextra)
