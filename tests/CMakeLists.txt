find_package(GTest REQUIRED)
include(GoogleTest)

# qr_test(NAME SOURCES...): one GoogleTest executable registered with CTest.
function(qr_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE qraster_host GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE QR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)
endfunction()

# One line per test program; append, do not reorder.
qr_test(test_gltf_scene test_gltf_scene.cpp)
qr_test(test_reference test_reference.cpp)
qr_test(test_fixmath test_fixmath.cpp)
qr_test(test_frame test_frame.cpp)
qr_test(test_raster test_raster.cpp)
qr_test(test_modes test_modes.cpp)
qr_test(test_strips test_strips.cpp)
qr_test(test_pixel_queue test_pixel_queue.cpp)
find_package(Threads REQUIRED)
target_link_libraries(test_pixel_queue PRIVATE Threads::Threads)
qr_test(test_panel_partial test_panel_partial.cpp)
target_link_libraries(test_panel_partial PRIVATE qraster_panel_capture)
qr_test(test_panel_spidev test_panel_spidev.cpp)
target_link_libraries(test_panel_spidev PRIVATE qraster_panel_linux)
qr_test(test_panel_gpiod test_panel_gpiod.cpp)
target_link_libraries(test_panel_gpiod PRIVATE qraster_panel_linux)
qr_test(test_panel_decode test_panel_decode.cpp)
target_link_libraries(test_panel_decode PRIVATE qraster_panel_capture qraster_panel_embedded)
target_compile_definitions(test_panel_decode PRIVATE QR_PANEL_PROGRAM="$<TARGET_FILE:qraster-panel>"
                           QR_PANEL_DECODE="$<TARGET_FILE:panel_decode>")
add_dependencies(test_panel_decode qraster-panel panel_decode)
qr_test(test_hard_cases test_hard_cases.cpp)
qr_test(test_shaders test_shaders.cpp)
add_test(NAME core_integer_only COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} -P ${PROJECT_SOURCE_DIR}/cmake/check_integer_only.cmake)
qr_test(test_bad_input test_bad_input.cpp)
qr_test(test_cli test_cli.cpp)
target_compile_definitions(test_cli PRIVATE QR_CLI_PATH="$<TARGET_FILE:qraster>")
add_dependencies(test_cli qraster)
qr_test(test_fuzz_regress test_fuzz_regress.cpp fuzz/fuzz_scene.cpp fuzz/fuzz_raster.cpp fuzz/fuzz_raster_rgb565.cpp fuzz/fuzz_raster_rgb888.cpp fuzz/fuzz_raster_gray4.cpp)
target_include_directories(test_fuzz_regress PRIVATE fuzz)
target_compile_definitions(test_fuzz_regress PRIVATE QR_FUZZ_NO_ENTRY)
# The animated PNG (issue 13), decoded by the test (zlib, through qraster_host) and compared with render.
qr_test(test_animate test_animate.cpp)
target_compile_definitions(test_animate PRIVATE QR_CLI_PATH="$<TARGET_FILE:qraster>"
                           QR_DEFAULT_SCENE="${PROJECT_SOURCE_DIR}/assets/bunny.gltf")
add_dependencies(test_animate qraster)
# The view window under Xvfb, driven by xdotool, read back by xwd (tools/setup.sh
# installs them). A missing program is passed by name: the test then fails.
foreach(tool Xvfb xdotool xwd)
  string(TOUPPER ${tool} var)
  find_program(QR_${var}_PATH ${tool})
  if(NOT QR_${var}_PATH)
    set(QR_${var}_PATH ${tool})
  endif()
endforeach()
find_package(X11 REQUIRED)
qr_test(test_view test_view.cpp x11_close.cpp)
target_link_libraries(test_view PRIVATE X11::X11)  # the window manager's close message
target_compile_definitions(test_view PRIVATE QR_CLI_PATH="$<TARGET_FILE:qraster>"
                           QR_DEFAULT_SCENE="${PROJECT_SOURCE_DIR}/assets/bunny.gltf"
                           QR_XVFB="${QR_XVFB_PATH}" QR_XDOTOOL="${QR_XDOTOOL_PATH}" QR_XWD="${QR_XWD_PATH}")
add_dependencies(test_view qraster)
qr_test(test_resources test_resources.cpp)
target_compile_definitions(test_resources PRIVATE QR_CLI_PATH="$<TARGET_FILE:qraster>" QR_SCENE_TO_C_PATH="$<TARGET_FILE:scene_to_c>")
add_dependencies(test_resources qraster scene_to_c)
# qraster-panel's bus thread and timed bus (issue 11).
qr_test(test_panel_bus test_panel_bus.cpp)
target_link_libraries(test_panel_bus PRIVATE qraster_panel_linux)
# tools/scene_to_c's output for the default scene, compiled into the host test that compares it with convert_scene.
set(QR_TEST_SCENE_C ${CMAKE_CURRENT_BINARY_DIR}/scene_to_c_out)
file(MAKE_DIRECTORY ${QR_TEST_SCENE_C})
add_custom_command(OUTPUT ${QR_TEST_SCENE_C}/scene_data.cpp ${QR_TEST_SCENE_C}/scene_data.h
  COMMAND scene_to_c ${PROJECT_SOURCE_DIR}/assets/bunny.gltf -o ${QR_TEST_SCENE_C}/scene_data.cpp --size 240x240 --pose 0,0,0
  DEPENDS scene_to_c ${PROJECT_SOURCE_DIR}/assets/bunny.gltf
  COMMENT "scene_to_c: the default scene for test_scene_to_c" VERBATIM)
qr_test(test_scene_to_c test_scene_to_c.cpp ${QR_TEST_SCENE_C}/scene_data.cpp)
target_include_directories(test_scene_to_c PRIVATE ${QR_TEST_SCENE_C})
qr_test(test_objects test_objects.cpp)
target_compile_definitions(test_objects PRIVATE QR_CLI_PATH="$<TARGET_FILE:qraster>")
add_dependencies(test_objects qraster)
# assets/bunny_floor.gltf and floor.bin are what tools/scenes/bunny_floor.py makes of bunny.gltf.
add_test(NAME assets.bunny_floor_is_generated
  COMMAND sh -c "d=$(mktemp -d) && cp '${PROJECT_SOURCE_DIR}/assets/bunny.gltf' \"$d\" && python3 '${PROJECT_SOURCE_DIR}/tools/scenes/bunny_floor.py' \"$d\" >/dev/null && cmp \"$d/bunny_floor.gltf\" '${PROJECT_SOURCE_DIR}/assets/bunny_floor.gltf' && cmp \"$d/floor.bin\" '${PROJECT_SOURCE_DIR}/assets/floor.bin'; r=$?; rm -rf \"$d\"; exit $r")
set_tests_properties(assets.bunny_floor_is_generated PROPERTIES LABELS unit)
# docs/turntable.png (the README's animation) is what `qraster animate` makes of the default scene with the core as built:
# a change to the core's images regenerates it with the command below (as the golden hashes).
add_test(NAME docs.turntable_is_generated
  COMMAND sh -c "d=$(mktemp -d) && '$<TARGET_FILE:qraster>' animate --size 120x120 --frames 36 --out \"$d/t.png\" >/dev/null && cmp \"$d/t.png\" '${PROJECT_SOURCE_DIR}/docs/turntable.png'; r=$?; rm -rf \"$d\"; [ $r -eq 0 ] || echo 'docs/turntable.png differs: build/host/host/qraster animate --size 120x120 --frames 36 --out docs/turntable.png'; exit $r")
set_tests_properties(docs.turntable_is_generated PROPERTIES LABELS unit)
