# Bare-metal firmware for the QEMU boards and the Pico (cross builds only:
# presets mps2-m3, mps2-m0, lm3s, microbit and pico; see docs/firmware.md).
#   mps2-an385   renders every mode and pose at 240x240 RGB565 and writes the
#                framebuffers to the host over semihosting, with instruction counts
#   lm3s6965evb  renders phong at 128x64 GRAY4 and shows it on the SSD0323 OLED
#   microbit     16 KB of RAM: every mode and pose at 240x240 RGB565 in strips,
#                each sent as MIPI DCS window + RAMWR bytes (a capture over semihosting)
#   rp2040-pico  renders every mode at 240x240 RGB565 in strips and sends them to
#                the ST7789 by SPI1 + DMA, under rp2040js (tools/pico/run.mjs)

set(QR_BOARD "mps2-an385" CACHE STRING "Board: mps2-an385, lm3s6965evb, microbit or rp2040-pico")
set_property(CACHE QR_BOARD PROPERTY STRINGS mps2-an385 lm3s6965evb microbit rp2040-pico)
include(${CMAKE_CURRENT_SOURCE_DIR}/cmake/board_defaults.cmake)  # the defaults below, with their reasons
set(QR_STRIP_ROWS ${QR_DEFAULT_STRIP_ROWS} CACHE STRING "Rows per strip of the strip firmware (qraster_mps2_strips, _tiny, _microbit, qraster_microbit)")
set(QR_MICROBIT_CACHE_SLOTS ${QR_DEFAULT_MICROBIT_CACHE_SLOTS} CACHE STRING "Vertex records of the direct-mapped cache of qraster_microbit and qraster_mps2_microbit")
set(QR_MICROBIT_CLUSTER_TRIANGLES ${QR_DEFAULT_MICROBIT_CLUSTER_TRIANGLES} CACHE STRING "Triangles per cluster of the scene of qraster_microbit and qraster_mps2_microbit (scene_to_c --cluster-triangles)")
set(QR_HOST_BUILD_DIR "${PROJECT_SOURCE_DIR}/build/host" CACHE PATH
    "Host build (preset host) whose tools/scene_to_c and host/qraster the firmware build and tests use")
set(QR_FIRMWARE_SCENE "${PROJECT_SOURCE_DIR}/assets/bunny.gltf" CACHE FILEPATH "Scene the firmware renders")
set(QR_FIRMWARE_POSES "0,0,0;0,30,0;0,-45,10" CACHE STRING
    "mps2: poses of the mesh (rotate X,Y,Z degrees), ;-separated; pose 0 is the benchmark's")
set(QR_OLED_POSE "0,30,0" CACHE STRING "lm3s: pose of the mesh shown on the OLED (rotate X,Y,Z degrees)")
set(QR_OLED_STRIP_ROWS ${QR_DEFAULT_OLED_STRIP_ROWS} CACHE STRING "lm3s: rows per strip (one strip renders while the SSI0 interrupt sends the other)")
set(QR_OLED_CACHE_SLOTS ${QR_DEFAULT_OLED_CACHE_SLOTS} CACHE STRING "lm3s: vertex records of the direct-mapped cache")
set(QR_PICO_STRIP_ROWS ${QR_DEFAULT_PICO_STRIP_ROWS} CACHE STRING "pico: rows per strip (each strip renders while DMA sends the previous one)")
set(QR_PICO_POSES "${QR_FIRMWARE_POSES};0,3,0;0,6,0" CACHE STRING
  "pico: the poses (the firmware's, then two small turntable steps from pose 0: poses 3 and 4 of its frame list)")
set(QR_PICO_MAX_CYCLES 2000000000 CACHE STRING "pico: the harness's cycle budget for a whole run (16 s at 125 MHz)")
find_program(QR_QEMU_ARM qemu-system-arm)
if(NOT QR_QEMU_ARM)
  set(QR_QEMU_ARM qemu-system-arm)  # the tests then fail, saying it is missing
endif()
find_program(QR_ARM_SIZE arm-none-eabi-size REQUIRED)
find_program(QR_PYTHON3 python3 REQUIRED)

set(QR_SCENE_TO_C "${QR_HOST_BUILD_DIR}/tools/scene_to_c")
set(QR_HOST_QRASTER "${QR_HOST_BUILD_DIR}/host/qraster")
foreach(tool IN ITEMS ${QR_SCENE_TO_C} ${QR_HOST_QRASTER})
  if(NOT EXISTS "${tool}")
    # (The leading space keeps CMake from re-wrapping the one-line message.)
    message(FATAL_ERROR " ${tool} not found: build the host preset first (cmake --preset host && cmake --build --preset host)")
  endif()
endforeach()

# The host tools must see the core configured as the firmware is (the sweep
# switches change the scene data and the arithmetic): same QR_EXTRA_DEFINES.
file(STRINGS "${QR_HOST_BUILD_DIR}/CMakeCache.txt" host_defines REGEX "^QR_EXTRA_DEFINES:")
string(REGEX REPLACE "^QR_EXTRA_DEFINES:[A-Z]*=" "" host_defines "${host_defines}")
string(REPLACE "\\;" ";" host_defines "${host_defines}")  # the cache escapes the list separator
if(NOT "${host_defines}" STREQUAL "${QR_EXTRA_DEFINES}")
  message(FATAL_ERROR " QR_EXTRA_DEFINES differ: host build '${host_defines}', firmware '${QR_EXTRA_DEFINES}': the frames would not match")
endif()

# --- Shared board code -------------------------------------------------------
set(QR_BOARD_FLAGS -Wall -Wextra -Wdouble-promotion -Wfloat-conversion)
set(QR_COMMON ${CMAKE_CURRENT_SOURCE_DIR}/common)
add_library(qr_board_common STATIC common/startup.c common/profile.cpp common/count_loop.S common/cxx_support.cpp
  common/semihost.cpp)
target_include_directories(qr_board_common PUBLIC ${QR_COMMON})
target_compile_options(qr_board_common PRIVATE ${QR_BOARD_FLAGS})

# The core's profiling hook: QR_PROFILE(stage) -> qr_profile_mark(stage),
# inlined from common/profile.h (force-included into the pipeline). A
# function-like macro: CMake's COMPILE_DEFINITIONS drops those, so it goes in
# as a -D option. What the pipeline was before is kept for qr_pipeline_noprof.
foreach(fmt IN LISTS QR_PIPELINE_FORMATS)
  string(TOLOWER ${fmt} lower)
  set(pipe qraster_pipeline_${lower})
  get_target_property(QR_NOPROF_SRCS_${fmt} ${pipe} SOURCES)
  get_target_property(QR_NOPROF_DEFS_${fmt} ${pipe} COMPILE_DEFINITIONS)
  get_target_property(QR_NOPROF_OPTS_${fmt} ${pipe} COMPILE_OPTIONS)
  get_target_property(QR_NOPROF_DIR_${fmt} ${pipe} SOURCE_DIR)
  target_compile_options(${pipe} PRIVATE "-DQR_PROFILE(stage)=qr_profile_mark(stage)" -include ${QR_COMMON}/profile.h)
endforeach()
# qraster_pipeline_<format>_noprof: the same pipeline without the marks, to
# measure what they cost.
function(qr_pipeline_noprof fmt)
  string(TOLOWER ${fmt} lower)
  set(srcs ${QR_NOPROF_SRCS_${fmt}})
  list(TRANSFORM srcs PREPEND "${QR_NOPROF_DIR_${fmt}}/")
  add_library(qraster_pipeline_${lower}_noprof STATIC ${srcs})
  target_compile_definitions(qraster_pipeline_${lower}_noprof PRIVATE ${QR_NOPROF_DEFS_${fmt}})
  target_compile_options(qraster_pipeline_${lower}_noprof PRIVATE ${QR_NOPROF_OPTS_${fmt}})
  target_link_libraries(qraster_pipeline_${lower}_noprof PUBLIC qraster_core)
endfunction()

# The scene as const data, generated by the host tool:
#   qr_scene_data(OUT_STEM WxH POSE... [CACHE_SLOTS N] [CLUSTER_TRIANGLES N])
# CACHE_SLOTS adds kCacheSlots and kCacheWorkspaceBytes (scene_to_c --cache-slots);
# CLUSTER_TRIANGLES sets scene_to_c --cluster-triangles.
file(GLOB QR_SCENE_BUFFERS "${PROJECT_SOURCE_DIR}/assets/*.bin")
# qr_scene_data_of(STEM SCENE SIZE POSES... [CACHE_SLOTS N]): SCENE as const
# data in STEM.cpp/.h; qr_scene_data: the same for the firmware's scene
# (QR_FIRMWARE_SCENE).
function(qr_scene_data_of out_stem scene size)
  cmake_parse_arguments(PARSE_ARGV 3 arg "" "CACHE_SLOTS;CLUSTER_TRIANGLES" "")
  set(poses "")
  foreach(p IN LISTS arg_UNPARSED_ARGUMENTS)
    list(APPEND poses --pose ${p})
  endforeach()
  if(arg_CACHE_SLOTS)
    list(APPEND poses --cache-slots ${arg_CACHE_SLOTS})
  endif()
  if(arg_CLUSTER_TRIANGLES)
    list(APPEND poses --cluster-triangles ${arg_CLUSTER_TRIANGLES})
  endif()
  add_custom_command(
    OUTPUT ${out_stem}.cpp ${out_stem}.h
    COMMAND ${QR_SCENE_TO_C} ${scene} -o ${out_stem}.cpp --size ${size} ${poses}
    DEPENDS ${QR_SCENE_TO_C} ${scene} ${QR_SCENE_BUFFERS}
    COMMENT "scene_to_c: ${scene} at ${size} -> ${out_stem}.cpp"
    VERBATIM)
  # One producer for every ELF that compiles the files (qr_firmware depends on
  # it): with the Makefile generator, ELFs built in parallel would otherwise
  # each run the command and race on the same outputs.
  get_filename_component(dir ${out_stem} DIRECTORY)
  get_filename_component(dir ${dir} NAME)
  add_custom_target(qr_${dir}_data DEPENDS ${out_stem}.cpp ${out_stem}.h)
endfunction()
function(qr_scene_data out_stem size)
  qr_scene_data_of(${out_stem} ${QR_FIRMWARE_SCENE} ${size} ${ARGN})
endfunction()

# qr_check_strip_rows(VAR SIZE RAM CHIP LABEL BYTES_PER_PIXEL): VAR's value (a
# strip height) must be a whole number of rows that divides the frame's rows,
# and its strips (LABEL, BYTES_PER_PIXEL: colour strips + depth, per pixel)
# must fit CHIP's RAM: else a configure error naming the value.
function(qr_check_strip_rows var size ram chip label bytes_per_pixel)
  set(rows "${${var}}")
  string(REPLACE "x" ";" wh ${size})
  list(GET wh 0 w)
  list(GET wh 1 h)
  if(NOT rows MATCHES "^[0-9]+$" OR rows EQUAL 0 OR rows GREATER h)
    message(FATAL_ERROR " ${var}=${rows}: expected a whole number of rows in 1..${h}")
  endif()
  math(EXPR rest "${h} % ${rows}")
  if(NOT rest EQUAL 0)
    set(divisors "")
    foreach(d RANGE 1 ${h})
      math(EXPR r "${h} % ${d}")
      if(r EQUAL 0)
        list(APPEND divisors ${d})
      endif()
    endforeach()
    string(REPLACE ";" " " divisors "${divisors}")
    message(FATAL_ERROR " ${var}=${rows}: does not divide the ${h} rows of the ${size} frame (it divides by ${divisors})")
  endif()
  math(EXPR strip_bytes "${w} * ${rows} * ${bytes_per_pixel}")
  if(strip_bytes GREATER ram)
    math(EXPR over "${strip_bytes} - ${ram}")
    message(FATAL_ERROR " ${var}=${rows}: ${label} of ${w}x${rows} take ${strip_bytes} B, ${over} B more than the ${chip} ${ram} B of RAM")
  endif()
endfunction()

# Every final ELF: check the symbols (no float, heap or exceptions) and print the size.
set(QR_CHECK_ELF ${CMAKE_CURRENT_SOURCE_DIR}/cmake/check_elf.cmake)
set(QR_FIRMWARE_ELFS "")
function(qr_firmware name ldscript)
  add_executable(${name} ${ARGN})
  set_target_properties(${name} PROPERTIES SUFFIX ".elf" LINK_DEPENDS "${ldscript};${QR_COMMON}/sections.ld")
  target_compile_options(${name} PRIVATE ${QR_BOARD_FLAGS})
  # The board code sees the framebuffer format the pipeline was built for.
  target_compile_definitions(${name} PRIVATE QR_MCU_CPU_NAME="${QR_MCU_CPU}" QR_PIXEL_FORMAT=QR_FMT_${QR_PIPELINE_FORMATS})
  target_link_libraries(${name} PRIVATE qr_board_common)
  target_link_options(${name} PRIVATE -T${ldscript} -L${QR_COMMON} -Wl,-Map=$<TARGET_FILE:${name}>.map)
  foreach(src ${ARGN})  # generated scene data: built once, by its own target (qr_scene_data_of)
    if(src MATCHES "/([^/]+)/scene_data\\.cpp$")
      add_dependencies(${name} qr_${CMAKE_MATCH_1}_data)
    endif()
  endforeach()
  add_custom_command(TARGET ${name} POST_BUILD
    COMMAND ${CMAKE_COMMAND} -DNM=${CMAKE_NM} -DSIZE=${QR_ARM_SIZE} -DELF=$<TARGET_FILE:${name}> -P ${QR_CHECK_ELF}
    VERBATIM)
  set(QR_FIRMWARE_ELFS ${QR_FIRMWARE_ELFS} ${name} PARENT_SCOPE)
endfunction()

set(QR_TEST_DIR ${CMAKE_BINARY_DIR}/firmware-tests)
set(QR_TIMEOUT 50)  # seconds, per QEMU run (each test's CTest timeout is 60)

if(QR_BOARD STREQUAL "mps2-an385")
  # --- MPS2 AN385: frames over semihosting ------------------------------------
  if(NOT QR_PIPELINE_FORMATS STREQUAL "RGB565")
    message(FATAL_ERROR "mps2-an385 renders RGB565: set QR_PIPELINE_FORMATS=RGB565 (got '${QR_PIPELINE_FORMATS}')")
  endif()
  set(gen ${CMAKE_CURRENT_BINARY_DIR}/mps2_scene/scene_data)
  file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/mps2_scene)
  qr_scene_data(${gen} 240x240 ${QR_FIRMWARE_POSES})
  qr_pipeline_noprof(RGB565)
  set(ld ${CMAKE_CURRENT_SOURCE_DIR}/mps2-an385/mps2-an385.ld)
  set(mps2_src mps2-an385/main.cpp ${gen}.cpp)
  qr_firmware(qraster_mps2 ${ld} ${mps2_src})
  qr_firmware(qraster_mps2_noprof ${ld} ${mps2_src})
  # The strip variants (issue 11), without marks: strips of QR_STRIP_ROWS rows
  # with a record per vertex (_strips) or a cache of 64 records (_tiny, the
  # 16 KB devices' workspace).
  qr_firmware(qraster_mps2_strips ${ld} ${mps2_src})
  qr_firmware(qraster_mps2_tiny ${ld} ${mps2_src})
  # The micro:bit's strips, cache (QR_MICROBIT_CACHE_SLOTS) and scene
  # (QR_MICROBIT_CLUSTER_TRIANGLES), for its cost on M3 and M0.
  set(mb_gen ${CMAKE_CURRENT_BINARY_DIR}/mps2_microbit_scene/scene_data)
  file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/mps2_microbit_scene)
  qr_scene_data(${mb_gen} 240x240 ${QR_FIRMWARE_POSES} CLUSTER_TRIANGLES ${QR_MICROBIT_CLUSTER_TRIANGLES})
  qr_firmware(qraster_mps2_microbit ${ld} mps2-an385/main.cpp ${mb_gen}.cpp)
  target_include_directories(qraster_mps2_microbit PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/mps2_microbit_scene)
  set(QR_MPS2_ELFS qraster_mps2 qraster_mps2_noprof qraster_mps2_strips qraster_mps2_tiny qraster_mps2_microbit)
  foreach(t ${QR_MPS2_ELFS})
    target_include_directories(${t} PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/mps2_scene mps2-an385)
  endforeach()
  target_link_libraries(qraster_mps2 PRIVATE qraster_pipeline_rgb565 qraster_shaders)
  foreach(t qraster_mps2_noprof qraster_mps2_strips qraster_mps2_tiny qraster_mps2_microbit)
    target_link_libraries(${t} PRIVATE qraster_pipeline_rgb565_noprof qraster_shaders)
    target_compile_definitions(${t} PRIVATE QR_FIRMWARE_NOPROF)
  endforeach()
  target_compile_definitions(qraster_mps2_strips PRIVATE QR_STRIP_ROWS=${QR_STRIP_ROWS})
  target_compile_definitions(qraster_mps2_tiny PRIVATE QR_STRIP_ROWS=${QR_STRIP_ROWS} QR_STRIP_CACHE_SLOTS=64)
  target_compile_definitions(qraster_mps2_microbit PRIVATE QR_STRIP_ROWS=${QR_STRIP_ROWS} QR_STRIP_CACHE_SLOTS=${QR_MICROBIT_CACHE_SLOTS})

  # A scene of two objects (issue 12): the bunny on a floor, each in its own frame.
  set(QR_OBJECTS_SCENE "${PROJECT_SOURCE_DIR}/assets/bunny_floor.gltf")
  set(floor_gen ${CMAKE_CURRENT_BINARY_DIR}/mps2_floor_scene/scene_data)
  file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/mps2_floor_scene)
  qr_scene_data_of(${floor_gen} ${QR_OBJECTS_SCENE} 240x240 ${QR_FIRMWARE_POSES})
  qr_firmware(qraster_mps2_floor ${ld} mps2-an385/main.cpp ${floor_gen}.cpp)
  target_include_directories(qraster_mps2_floor PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/mps2_floor_scene mps2-an385)
  target_link_libraries(qraster_mps2_floor PRIVATE qraster_pipeline_rgb565_noprof qraster_shaders)
  target_compile_definitions(qraster_mps2_floor PRIVATE QR_FIRMWARE_NOPROF)

  # (a) Each frame of each ELF byte-identical to the host simulator's.
  string(REPLACE "cortex-" "" cpu ${QR_MCU_CPU})
  foreach(t ${QR_MPS2_ELFS} qraster_mps2_floor)
    set(scene ${QR_FIRMWARE_SCENE})
    if(t STREQUAL "qraster_mps2_floor")
      set(scene ${QR_OBJECTS_SCENE})
    endif()
    add_test(NAME firmware.mps2.${cpu}.${t}.dumps
      COMMAND ${PROJECT_SOURCE_DIR}/tools/compare_dumps.sh --qemu ${QR_QEMU_ARM} --elf $<TARGET_FILE:${t}>
              --host-qraster ${QR_HOST_QRASTER} --scene ${scene} --poses "${QR_FIRMWARE_POSES}"
              --work ${QR_TEST_DIR}/${t} --timeout ${QR_TIMEOUT} --expect-instructions-per-tick 40.000)
  endforeach()
  # Device tests of the core's internals (for the RGB565 build, the one its
  # assembly is made for): an ELF, run under QEMU, passes when its one line
  # matches. (A macro: qr_firmware adds the ELF to
  # QR_FIRMWARE_ELFS for its symbol check in the scope it is called from.)
  if(QR_PIPELINE_FORMATS STREQUAL "RGB565")
    macro(qr_mps2_core_test target source test regex)
      qr_firmware(${target} ${ld} ${source})
      target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR}/firmware/src)
      target_link_libraries(${target} PRIVATE qraster_core)
      add_test(NAME ${test}
        COMMAND ${QR_QEMU_ARM} -M mps2-an385 -nographic -monitor none -semihosting-config enable=on,target=native
                -kernel $<TARGET_FILE:${target}>)
      set_tests_properties(${test} PROPERTIES TIMEOUT 60 LABELS firmware PASS_REGULAR_EXPRESSION "${regex}")
    endmacro()
    # (b) The assembly span walker (firmware/src/walk_thumb.h, the M0's and
    # the M3's) against the C++ walker and the full test, on random small
    # triangles.
    qr_mps2_core_test(qraster_mps2_walk_test mps2-an385/walk_test.cpp firmware.mps2.${cpu}.walk "walk: [0-9]+ triangles [(][0-9]+ whole, [0-9]+ with vertex rows, [0-9]+ clipped[)], [0-9]+ spans. halves in/in [0-9]+, in/out [0-9]+, out/in [0-9]+, out/out [0-9]+, one row [0-9]+, more [0-9]+: all equal")
  endif()
  # (c) The M0's assembly span loops (firmware/src/span_armv6m.h: the levels',
  # the Phong mode's unit diffuse one) against the C++ they replace, on random
  # spans that reach every clamp, on the device.
  if(QR_MCU_CPU STREQUAL "cortex-m0" AND QR_PIPELINE_FORMATS STREQUAL "RGB565")
    qr_mps2_core_test(qraster_mps2_span_test mps2-an385/span_test.cpp firmware.mps2.${cpu}.level_span
      "level_spans: 1500 triangles, [0-9]+ spans, [0-9]+ pixels, [0-9]+ hidden. shaded below 0 [0-9/]+, above 255 [0-9/]+: all equal\nunit_diffuse_spans: 1500 triangles, [0-9]+ spans, [0-9]+ pixels, [0-9]+ hidden, [0-9]+ lit. shaded below 0 [0-9/]+, above 255 [0-9/]+: all equal")
  endif()
elseif(QR_BOARD STREQUAL "lm3s6965evb")
  # --- EK-LM3S6965: the OLED --------------------------------------------------
  if(NOT QR_PIPELINE_FORMATS STREQUAL "GRAY4")
    message(FATAL_ERROR "lm3s6965evb renders GRAY4: set QR_PIPELINE_FORMATS=GRAY4 (got '${QR_PIPELINE_FORMATS}')")
  endif()
  if(NOT QR_MCU_CPU STREQUAL "cortex-m3")
    message(FATAL_ERROR "lm3s6965evb is a Cortex-M3: set QR_MCU_CPU=cortex-m3")
  endif()
  # Two colour strips (a byte a pixel) and a depth strip (2 bytes) in the 64 KB.
  qr_check_strip_rows(QR_OLED_STRIP_ROWS 128x64 65536 "LM3S6965's" "two colour strips and a depth strip" 4)
  set(gen ${CMAKE_CURRENT_BINARY_DIR}/lm3s_scene/scene_data)
  file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/lm3s_scene)
  qr_scene_data(${gen} 128x64 ${QR_OLED_POSE} CACHE_SLOTS ${QR_OLED_CACHE_SLOTS})
  qr_firmware(qraster_lm3s ${CMAKE_CURRENT_SOURCE_DIR}/lm3s6965evb/lm3s6965evb.ld
    lm3s6965evb/main.cpp lm3s6965evb/pl022_transport.cpp lm3s6965evb/uart.cpp
    ${PROJECT_SOURCE_DIR}/firmware/display/ssd0323.cpp ${gen}.cpp)
  target_include_directories(qraster_lm3s PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/lm3s_scene lm3s6965evb)
  target_compile_definitions(qraster_lm3s PRIVATE QR_OLED_STRIP_ROWS=${QR_OLED_STRIP_ROWS})
  target_link_libraries(qraster_lm3s PRIVATE qraster_pipeline_gray4 qraster_shaders)

  # (b) The OLED as QEMU shows it (screendump, MAGNIFY 4 undone) against the
  # host simulator's GRAY4 frame of the same pose, level for level.
  add_test(NAME firmware.lm3s.oled
    COMMAND ${QR_PYTHON3} ${PROJECT_SOURCE_DIR}/tools/oled_check.py --qemu ${QR_QEMU_ARM} --elf $<TARGET_FILE:qraster_lm3s>
            --host-qraster ${QR_HOST_QRASTER} --scene ${QR_FIRMWARE_SCENE} --pose ${QR_OLED_POSE}
            --strip-rows ${QR_OLED_STRIP_ROWS} --work ${QR_TEST_DIR}/oled --timeout ${QR_TIMEOUT})
  # (e) A strip height that does not divide the 64 rows: configure error naming it.
  add_test(NAME firmware.lm3s.strip_rows_rejected
    COMMAND ${CMAKE_COMMAND} "-DCMD=${CMAKE_COMMAND};-S;${PROJECT_SOURCE_DIR};-B;${QR_TEST_DIR}/bad_oled_rows;--preset;lm3s;-DQR_OLED_STRIP_ROWS=12"
            "-DEXPECT=QR_OLED_STRIP_ROWS=12: does not divide the 64 rows" -DWORKDIR=${QR_TEST_DIR}/bad_oled_rows
            -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/expect_failure.cmake)
elseif(QR_BOARD STREQUAL "microbit")
  # --- BBC micro:bit (nRF51822, 16 KB RAM): strips sent as a panel receives them --
  # The stack's measured high-water mark is 5,132 B (report.txt's
  # stack_used), nearly all of it the core's triangle, draw and traverse
  # frames (phong's); 5,648 B, what the 16 KB leave beside the 10,736 B of
  # bss with the clusters of 8 triangles, leave it 516 B.
  set(QR_MICROBIT_STACK_BYTES 5648 CACHE STRING "microbit: bytes of the 16 KB of RAM reserved for the stack")
  set(QR_MICROBIT_SIZE 240x240)
  set(QR_MICROBIT_RAM 16384)
  if(NOT QR_PIPELINE_FORMATS STREQUAL "RGB565")
    message(FATAL_ERROR "microbit renders RGB565: set QR_PIPELINE_FORMATS=RGB565 (got '${QR_PIPELINE_FORMATS}')")
  endif()
  if(NOT QR_MCU_CPU STREQUAL "cortex-m0")
    message(FATAL_ERROR "microbit is a Cortex-M0 (nRF51822): set QR_MCU_CPU=cortex-m0 (got '${QR_MCU_CPU}')")
  endif()
  # The strip height: a whole number that divides the frame's rows, with a
  # colour and a depth strip (2 + 2 bytes a pixel) inside the RAM.
  qr_check_strip_rows(QR_STRIP_ROWS ${QR_MICROBIT_SIZE} ${QR_MICROBIT_RAM} "micro:bit's" "a colour and a depth strip" 4)
  if(NOT QR_MICROBIT_STACK_BYTES MATCHES "^[0-9]+$" OR QR_MICROBIT_STACK_BYTES LESS 512)
    message(FATAL_ERROR " QR_MICROBIT_STACK_BYTES=${QR_MICROBIT_STACK_BYTES}: expected a whole number of bytes, at least 512")
  endif()

  set(gen ${CMAKE_CURRENT_BINARY_DIR}/microbit_scene/scene_data)
  file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/microbit_scene)
  qr_scene_data(${gen} ${QR_MICROBIT_SIZE} ${QR_FIRMWARE_POSES} CACHE_SLOTS ${QR_MICROBIT_CACHE_SLOTS}
                CLUSTER_TRIANGLES ${QR_MICROBIT_CLUSTER_TRIANGLES})
  qr_pipeline_noprof(RGB565)
  set(ld ${CMAKE_CURRENT_SOURCE_DIR}/microbit/microbit.ld)
  # Over budget (data + bss + the reserved stack > 16 KB: a larger scene, cache
  # or strip) the link fails: "region `RAM' overflowed by N bytes".
  qr_firmware(qraster_microbit ${ld} microbit/main.cpp microbit/capture_out.cpp ${gen}.cpp)
  target_include_directories(qraster_microbit PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/microbit_scene microbit)
  target_compile_definitions(qraster_microbit PRIVATE QR_STRIP_ROWS=${QR_STRIP_ROWS} QR_FIRMWARE_NOPROF)
  target_link_options(qraster_microbit PRIVATE -Wl,--defsym=qr_stack_bytes=${QR_MICROBIT_STACK_BYTES})
  target_link_libraries(qraster_microbit PRIVATE qraster_pipeline_rgb565_noprof qraster_shaders qraster_display)

  # (d) The panel's bytes decoded (tools/panel_decode) byte-identical to the
  # host simulator's frame of each mode and pose; RAM <= 16 KB.
  add_test(NAME firmware.microbit.captures
    COMMAND ${PROJECT_SOURCE_DIR}/tools/compare_dumps.sh --qemu ${QR_QEMU_ARM} --machine microbit --elf $<TARGET_FILE:qraster_microbit>
            --host-qraster ${QR_HOST_QRASTER} --panel-decode ${QR_HOST_BUILD_DIR}/tools/panel_decode
            --scene ${QR_FIRMWARE_SCENE} --poses "${QR_FIRMWARE_POSES}" --ram-budget ${QR_MICROBIT_RAM}
            --work ${QR_TEST_DIR}/microbit --timeout ${QR_TIMEOUT} --expect-instructions-per-tick 62.500)

  # (e) Bad input. A strip height that does not divide the frame: configure error naming it.
  add_test(NAME firmware.microbit.strip_rows_rejected
    COMMAND ${CMAKE_COMMAND} "-DCMD=${CMAKE_COMMAND};-S;${PROJECT_SOURCE_DIR};-B;${QR_TEST_DIR}/bad_rows;--preset;microbit;-DQR_STRIP_ROWS=7"
            "-DEXPECT=QR_STRIP_ROWS=7: does not divide the 240 rows" -DWORKDIR=${QR_TEST_DIR}/bad_rows
            -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/expect_failure.cmake)
  # A scene whose workspace exceeds the RAM budget (here: a record for every
  # vertex, as scene_to_c sizes it): the link fails with the bytes over.
  set(big ${CMAKE_CURRENT_BINARY_DIR}/microbit_big_scene/scene_data)
  file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/microbit_big_scene)
  qr_scene_data(${big} ${QR_MICROBIT_SIZE} ${QR_FIRMWARE_POSES} CACHE_SLOTS 1839)
  qr_firmware(qraster_microbit_over_budget ${ld} microbit/main.cpp microbit/capture_out.cpp ${big}.cpp)
  list(REMOVE_ITEM QR_FIRMWARE_ELFS qraster_microbit_over_budget)  # never links: no symbol test
  set_target_properties(qraster_microbit_over_budget PROPERTIES EXCLUDE_FROM_ALL ON)
  target_include_directories(qraster_microbit_over_budget PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/microbit_big_scene microbit)
  target_compile_definitions(qraster_microbit_over_budget PRIVATE QR_STRIP_ROWS=${QR_STRIP_ROWS} QR_FIRMWARE_NOPROF)
  target_link_options(qraster_microbit_over_budget PRIVATE -Wl,--defsym=qr_stack_bytes=${QR_MICROBIT_STACK_BYTES})
  target_link_libraries(qraster_microbit_over_budget PRIVATE qraster_pipeline_rgb565_noprof qraster_shaders qraster_display)
  add_test(NAME firmware.microbit.over_budget_rejected
    COMMAND ${CMAKE_COMMAND} "-DCMD=${CMAKE_COMMAND};--build;${CMAKE_BINARY_DIR};--target;qraster_microbit_over_budget"
            "-DEXPECT=region .RAM. overflowed by [0-9]+ bytes" -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/expect_failure.cmake)
  set_tests_properties(firmware.microbit.over_budget_rejected PROPERTIES RESOURCE_LOCK qr_build_tree)
elseif(QR_BOARD STREQUAL "rp2040-pico")
  # --- Raspberry Pi Pico + Pico-LCD-1.3: ST7789 over SPI1 + DMA, under rp2040js -
  if(NOT QR_PIPELINE_FORMATS STREQUAL "RGB565")
    message(FATAL_ERROR "rp2040-pico renders RGB565: set QR_PIPELINE_FORMATS=RGB565 (got '${QR_PIPELINE_FORMATS}')")
  endif()
  if(NOT QR_MCU_CPU STREQUAL "cortex-m0plus")
    message(FATAL_ERROR "rp2040-pico is a Cortex-M0+: set QR_MCU_CPU=cortex-m0plus")
  endif()
  find_program(QR_NODE node)
  if(NOT QR_NODE)
    set(QR_NODE node)  # the tests then fail, saying it is missing
  endif()
  set(gen ${CMAKE_CURRENT_BINARY_DIR}/pico_scene/scene_data)
  file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/pico_scene)
  qr_scene_data(${gen} 240x240 ${QR_PICO_POSES})
  qr_pipeline_noprof(RGB565)
  set(ld ${CMAKE_CURRENT_SOURCE_DIR}/rp2040-pico/rp2040-pico.ld)
  # boot2 (rp2040-pico/boot2.S), padded to 252 bytes + the boot ROM's CRC-32 by tools/pico/uf2.py.
  set(boot2_dir ${CMAKE_CURRENT_BINARY_DIR}/pico_boot2)
  file(MAKE_DIRECTORY ${boot2_dir})
  add_custom_command(
    OUTPUT ${boot2_dir}/boot2_crc.S
    COMMAND ${CMAKE_C_COMPILER} -mcpu=cortex-m0plus -mthumb -c ${CMAKE_CURRENT_SOURCE_DIR}/rp2040-pico/boot2.S -o ${boot2_dir}/boot2.o
    COMMAND ${QR_PYTHON3} ${PROJECT_SOURCE_DIR}/tools/pico/uf2.py boot2 ${boot2_dir}/boot2.o -o ${boot2_dir}/boot2_crc.S
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/rp2040-pico/boot2.S ${PROJECT_SOURCE_DIR}/tools/pico/uf2.py
    COMMENT "boot2: rp2040-pico/boot2.S + CRC-32 -> boot2_crc.S"
    VERBATIM)
  add_custom_target(qr_pico_boot2 DEPENDS ${boot2_dir}/boot2_crc.S)  # one producer for both ELFs
  # One ELF per update mode (QR_PICO_UPDATE): qraster_pico sends full frames
  # (and is the UF2), _spans and _rect only what changed since the previous
  # frame (qraster/display/partial.h), each with the same frame list. Full
  # updates draw the pixels on the second core (main.cpp, QR_PICO_CORES);
  # the partial ones' previous frame leaves no room for its ring and stack;
  # qraster_pico_1core is the full updates on one core, for comparison.
  set(QR_PICO_ELFS qraster_pico qraster_pico_spans qraster_pico_rect qraster_pico_1core)
  set(QR_PICO_UPDATES 0 1 2 0)
  set(QR_PICO_CORE_COUNTS 2 1 1 1)
  foreach(i RANGE 3)
    list(GET QR_PICO_ELFS ${i} t)
    list(GET QR_PICO_UPDATES ${i} update)
    list(GET QR_PICO_CORE_COUNTS ${i} cores)
    qr_firmware(${t} ${ld} ${boot2_dir}/boot2_crc.S rp2040-pico/main.cpp rp2040-pico/pico_spi.cpp
      rp2040-pico/core1.cpp rp2040-pico/pico_board.cpp
      ${PROJECT_SOURCE_DIR}/firmware/display/mipi_dcs.cpp ${PROJECT_SOURCE_DIR}/firmware/display/panels.cpp
      ${PROJECT_SOURCE_DIR}/firmware/display/partial.cpp ${gen}.cpp)
    target_include_directories(${t} PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/pico_scene rp2040-pico)
    target_compile_definitions(${t} PRIVATE QR_STRIP_ROWS=${QR_PICO_STRIP_ROWS} QR_PICO_UPDATE=${update} QR_PICO_CORES=${cores})
    target_link_libraries(${t} PRIVATE qraster_pipeline_rgb565_noprof qraster_shaders)
    add_dependencies(${t} qr_pico_boot2)
  endforeach()
  # A firmware that faults at once: the harness must name it, the PC and the cycle.
  qr_firmware(qraster_pico_fault ${ld} ${boot2_dir}/boot2_crc.S rp2040-pico/fault.cpp)
  add_dependencies(qraster_pico_fault qr_pico_boot2)
  # Core 1 (rp2040-pico/core1.h): a device test of both cores, and core 1
  # going wrong after its launch (an undefined instruction; an access to the
  # PPB; its entry returning while core 0 waits for it).
  qr_firmware(qraster_pico_core1_test ${ld} ${boot2_dir}/boot2_crc.S rp2040-pico/core1_test.cpp
    rp2040-pico/core1.cpp rp2040-pico/pico_board.cpp)
  qr_firmware(qraster_pico_core1_fault ${ld} ${boot2_dir}/boot2_crc.S rp2040-pico/core1_fault.cpp rp2040-pico/core1.cpp)
  qr_firmware(qraster_pico_core1_ppb ${ld} ${boot2_dir}/boot2_crc.S rp2040-pico/core1_fault.cpp rp2040-pico/core1.cpp)
  target_compile_definitions(qraster_pico_core1_ppb PRIVATE QR_CORE1_FAULT=1)
  qr_firmware(qraster_pico_core1_lockup ${ld} ${boot2_dir}/boot2_crc.S rp2040-pico/core1_fault.cpp rp2040-pico/core1.cpp)
  target_compile_definitions(qraster_pico_core1_lockup PRIVATE QR_CORE1_FAULT=2)
  foreach(t qraster_pico_core1_test qraster_pico_core1_fault qraster_pico_core1_ppb qraster_pico_core1_lockup)
    target_include_directories(${t} PRIVATE rp2040-pico)
    add_dependencies(${t} qr_pico_boot2)
  endforeach()
  # The image for a real Pico: copy qraster_pico.uf2 onto the RPI-RP2 drive.
  add_custom_command(TARGET qraster_pico POST_BUILD
    COMMAND ${QR_PYTHON3} ${PROJECT_SOURCE_DIR}/tools/pico/uf2.py elf $<TARGET_FILE:qraster_pico> -o ${CMAKE_CURRENT_BINARY_DIR}/qraster_pico.uf2
    VERBATIM)

  # (d) Every frame the panel received, decoded from the harness's capture,
  # byte-identical to the host simulator's frame of its mode and pose.
  # (expect_failure.sh makes a zero exit status a failure: the regular expressions alone ignore it.)
  set(pico_run ${PROJECT_SOURCE_DIR}/tools/pico/expect_failure.sh ${QR_NODE} ${PROJECT_SOURCE_DIR}/tools/pico/run.mjs)
  foreach(t ${QR_PICO_ELFS})
    string(REPLACE "qraster_pico" "firmware.pico.frames" test ${t})
    string(REPLACE "qraster_pico" "pico" dir ${t})
    add_test(NAME ${test}
      COMMAND ${PROJECT_SOURCE_DIR}/tools/pico/check_frames.sh --node ${QR_NODE} --elf $<TARGET_FILE:${t}>
              --host-qraster ${QR_HOST_QRASTER} --panel-decode ${QR_HOST_BUILD_DIR}/tools/panel_decode
              --scene ${QR_FIRMWARE_SCENE} --poses "${QR_PICO_POSES}" --work ${QR_TEST_DIR}/${dir}
              --max-cycles ${QR_PICO_MAX_CYCLES})
    # With two cores, core 1 must have drawn (its busy cycles, its stack).
    list(FIND QR_PICO_ELFS ${t} i)
    list(GET QR_PICO_CORE_COUNTS ${i} cores)
    if(cores EQUAL 2)
      set_tests_properties(${test} PROPERTIES PASS_REGULAR_EXPRESSION
        "cores=2 core1_stack_used=[0-9]+ of [0-9]+\ncore1 launched_cycle=[0-9]+ busy_cycles=[1-9][0-9]+ [^\n]*\ncheck_frames: all 18 frames")
    else()
      set_tests_properties(${test} PROPERTIES PASS_REGULAR_EXPRESSION "cores=1\ncheck_frames: all 18 frames")
    endif()
  endforeach()
  add_test(NAME firmware.pico.uf2
    COMMAND ${QR_PYTHON3} ${PROJECT_SOURCE_DIR}/tools/pico/uf2.py check ${CMAKE_CURRENT_BINARY_DIR}/qraster_pico.uf2 --elf $<TARGET_FILE:qraster_pico>)
  # (e) Bad firmware: a fault, and a run that sends no frame within its budget.
  add_test(NAME firmware.pico.fault_named
    COMMAND ${pico_run} $<TARGET_FILE:qraster_pico_fault> --capture ${QR_TEST_DIR}/pico_fault/capture.qrcap)
  set_tests_properties(firmware.pico.fault_named PROPERTIES FAIL_REGULAR_EXPRESSION "exited 0"
    PASS_REGULAR_EXPRESSION "qraster_pico_fault.elf: .*fault.* at PC 0x1[0-9a-f]+.* after [0-9]+ cycles")
  # (g) Both cores: core 1 launched, its checksum of half the buffer, the FIFOs
  # both ways; the line carries the cycles of the work on one core and on two
  # (the firmware requires 450..550 per mille and prints result=ok only if
  # every check passed; a harness error line, "/ELF: ...", fails the test).
  # The harness's frames 0 (one core) and 1 (two): core 1 asleep in frame 0,
  # busy 100000..199999 cycles in frame 1 (half the one-core work).
  add_test(NAME firmware.pico.core1
    COMMAND ${QR_NODE} ${PROJECT_SOURCE_DIR}/tools/pico/run.mjs $<TARGET_FILE:qraster_pico_core1_test> --no-panel
            --report ${QR_TEST_DIR}/pico_core1/report.txt --uart ${QR_TEST_DIR}/pico_core1/uart.txt)
  set_tests_properties(firmware.pico.core1 PROPERTIES FAIL_REGULAR_EXPRESSION "/qraster_pico_core1_test\\.elf: "
    PASS_REGULAR_EXPRESSION "core1 launched_cycle=[0-9]+ busy_cycles=[0-9]+ .*qraster-pico core1-test cpu0=0 cpu1=1 words=16384 one_core_cycles=[0-9]+ two_core_cycles=[0-9]+ permille=(4[5-9][0-9]|5[0-4][0-9]|550) sums=ok echo=16/16 fifo_flags=ok result=ok\nframe 0 phase=one_core [^\n]* core1_busy_cycles=0\nframe 1 phase=two_cores [^\n]* core1_busy_cycles=1[0-9][0-9][0-9][0-9][0-9]\n")
  file(MAKE_DIRECTORY ${QR_TEST_DIR}/pico_core1)
  add_test(NAME firmware.pico.core1_fault_named
    COMMAND ${pico_run} $<TARGET_FILE:qraster_pico_core1_fault> --no-panel)
  set_tests_properties(firmware.pico.core1_fault_named PROPERTIES FAIL_REGULAR_EXPRESSION "exited 0"
    PASS_REGULAR_EXPRESSION "qraster_pico_core1_fault.elf: core 1 fault: UDF [^\n]* at PC 0x1[0-9a-f]+ [^\n]*core1_main[^\n]* after [0-9]+ cycles")
  add_test(NAME firmware.pico.core1_ppb_named
    COMMAND ${pico_run} $<TARGET_FILE:qraster_pico_core1_ppb> --no-panel)
  set_tests_properties(firmware.pico.core1_ppb_named PROPERTIES FAIL_REGULAR_EXPRESSION "exited 0"
    PASS_REGULAR_EXPRESSION "qraster_pico_core1_ppb.elf: core 1 fault: access to 0xe000e018 in the PPB [^\n]* at PC 0x1[0-9a-f]+ [^\n]* after [0-9]+ cycles")
  add_test(NAME firmware.pico.core1_lockup_named
    COMMAND ${pico_run} $<TARGET_FILE:qraster_pico_core1_lockup> --no-panel)
  set_tests_properties(firmware.pico.core1_lockup_named PROPERTIES FAIL_REGULAR_EXPRESSION "exited 0"
    PASS_REGULAR_EXPRESSION "qraster_pico_core1_lockup.elf: lockup: WFE with no interrupt or event that could wake it at PC 0x1[0-9a-f]+ [^\n]*fifo_pop_blocking[^\n]* after [0-9]+ cycles")
  add_test(NAME firmware.pico.budget_named
    COMMAND ${pico_run} $<TARGET_FILE:qraster_pico> --max-cycles 2000000 --capture ${QR_TEST_DIR}/pico_budget/capture.qrcap)
  set_tests_properties(firmware.pico.budget_named PROPERTIES FAIL_REGULAR_EXPRESSION "exited 0"
    PASS_REGULAR_EXPRESSION "qraster_pico.elf: no frame within 2000000 cycles .*PC 0x[0-9a-f]+")
else()
  message(FATAL_ERROR "QR_BOARD='${QR_BOARD}': expected mps2-an385, lm3s6965evb, microbit or rp2040-pico")
endif()

# (f) Scene limits: scene_to_c runs in the host build, whose core draws up to
# 255 objects in 1024 frames; a board's core holds 8 and 16 (config.h:
# QR_MAX_OBJECTS, QR_MAX_FRAMES). A scene beyond the board's fails to compile
# with one line naming the scene and the limit; one at the limits compiles.
# Generated scenes of squares (tools/scenes/squares.py COUNT DEPTH).
function(qr_limits_scene name count depth)
  set(dir ${CMAKE_CURRENT_BINARY_DIR}/limits_${name})
  file(MAKE_DIRECTORY ${dir})
  add_custom_command(OUTPUT ${dir}/${name}.gltf
    COMMAND ${QR_PYTHON3} ${PROJECT_SOURCE_DIR}/tools/scenes/squares.py ${dir}/${name}.gltf ${count} ${depth}
    DEPENDS ${PROJECT_SOURCE_DIR}/tools/scenes/squares.py
    COMMENT "squares.py: ${count} squares, depth ${depth} -> ${name}.gltf" VERBATIM)
  qr_scene_data_of(${dir}/scene_data ${dir}/${name}.gltf 64x64 0,0,0)
  add_library(qr_limits_${name} OBJECT ${dir}/scene_data.cpp)
  target_include_directories(qr_limits_${name} PRIVATE ${dir})
  target_link_libraries(qr_limits_${name} PRIVATE qraster_core)
  set_target_properties(qr_limits_${name} PROPERTIES EXCLUDE_FROM_ALL ON)
endfunction()
qr_limits_scene(objects_over 9 0)  # 9 objects, 12 frames
qr_limits_scene(frames_over 8 1)   # 8 objects, 19 frames
qr_limits_scene(at_limits 8 0)     # 8 objects, 11 frames
set(expect_failure ${CMAKE_CURRENT_SOURCE_DIR}/cmake/expect_failure.cmake)
add_test(NAME firmware.scene_objects_over_limit_rejected
  COMMAND ${CMAKE_COMMAND} "-DCMD=${CMAKE_COMMAND};--build;${CMAKE_BINARY_DIR};--target;qr_limits_objects_over"
          "-DEXPECT=objects_over.gltf: 9 objects, more than this build's core draws \\(QR_MAX_OBJECTS in qraster/config.h\\)"
          -DERROR_LINES=1 -P ${expect_failure})
add_test(NAME firmware.scene_frames_over_limit_rejected
  COMMAND ${CMAKE_COMMAND} "-DCMD=${CMAKE_COMMAND};--build;${CMAKE_BINARY_DIR};--target;qr_limits_frames_over"
          "-DEXPECT=frames_over.gltf: 19 frames, more than this build's core holds \\(QR_MAX_FRAMES in qraster/config.h\\)"
          -DERROR_LINES=1 -P ${expect_failure})
add_test(NAME firmware.scene_at_limits_compiles
  COMMAND ${CMAKE_COMMAND} --build ${CMAKE_BINARY_DIR} --target qr_limits_at_limits)
# (Each builds in this build tree: one at a time.)
set_tests_properties(firmware.scene_objects_over_limit_rejected firmware.scene_frames_over_limit_rejected
  firmware.scene_at_limits_compiles PROPERTIES RESOURCE_LOCK qr_build_tree)

# (c) The symbol check on every ELF, and on a canary that must fail it.
foreach(t IN LISTS QR_FIRMWARE_ELFS)
  add_test(NAME firmware.${t}.symbols
    COMMAND ${CMAKE_COMMAND} -DNM=${CMAKE_NM} -DSIZE=${QR_ARM_SIZE} -DELF=$<TARGET_FILE:${t}> -P ${QR_CHECK_ELF})
endforeach()
add_library(qr_symcheck_canary STATIC cmake/symcheck_canary.cpp)
add_test(NAME firmware.symbols_canary_rejected
  COMMAND ${CMAKE_COMMAND} -DNM=${CMAKE_NM} -DELF=$<TARGET_FILE:qr_symcheck_canary> -DEXPECT_REJECT=ON -P ${QR_CHECK_ELF})

get_property(tests DIRECTORY PROPERTY TESTS)
set_tests_properties(${tests} PROPERTIES LABELS firmware TIMEOUT 60)
if(QR_BOARD STREQUAL "rp2040-pico")
  set_tests_properties(firmware.pico.frames firmware.pico.frames_spans firmware.pico.frames_rect PROPERTIES TIMEOUT 300)
endif()
