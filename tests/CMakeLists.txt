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
