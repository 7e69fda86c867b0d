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
