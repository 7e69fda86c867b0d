# libFuzzer targets: the fuzz preset (clang, QR_FUZZ=ON) compiles everything
# with -fsanitize=fuzzer-no-link,address,undefined; only these executables
# link libFuzzer (-fsanitize=fuzzer). tools/fuzz.sh builds and runs them on
# the seed corpora in corpus/<target>/. The same harnesses are replayed over
# the corpora and the crash reproducers by tests/test_fuzz_regress.cpp in the
# ordinary builds (QR_FUZZ_NO_ENTRY).
set(QR_FUZZ_RASTER_SOURCES fuzz_raster.cpp fuzz_raster_rgb565.cpp fuzz_raster_rgb888.cpp fuzz_raster_gray4.cpp)

add_executable(fuzz_scene fuzz_scene.cpp)
add_executable(fuzz_raster ${QR_FUZZ_RASTER_SOURCES})
foreach(t fuzz_scene fuzz_raster)
  target_link_libraries(${t} PRIVATE qraster_host)
  target_compile_options(${t} PRIVATE -Wall -Wextra)
  target_link_options(${t} PRIVATE -fsanitize=fuzzer)
endforeach()
