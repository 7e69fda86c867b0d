cmake_minimum_required(VERSION 3.25)
project(qraster VERSION 0.1.0 LANGUAGES C CXX ASM)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# Numeric configuration of the integer core (see firmware/include/qraster/config.h).
# Each is a compile-time switch; the speed-against-error sweep builds the same
# code with other values.
set(QR_PIXEL_FORMAT "RGB565" CACHE STRING "Framebuffer format: RGB565, RGB888 or GRAY4")
set(QR_EXTRA_DEFINES "" CACHE STRING "Extra -D switches for the core (sweep points), ;-separated")

option(QR_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
if(QR_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined -fno-sanitize-recover=all)
endif()

if(CMAKE_SYSTEM_NAME STREQUAL "Generic")
  # Bare-metal Cortex-M firmware (cmake/arm-none-eabi.cmake).
  set(QR_BARE_METAL ON)
else()
  set(QR_BARE_METAL OFF)
endif()

add_subdirectory(firmware)
add_subdirectory(shaders_cpp)

if(QR_BARE_METAL)
  # Boards, startup code and the QEMU tests of the cross builds (docs/firmware.md).
  enable_testing()
  add_subdirectory(firmware/boards)
endif()

if(NOT QR_BARE_METAL)
  enable_testing()
  # The fuzz preset (clang, libFuzzer, ASan + UBSan; tools/fuzz.sh): only the
  # host library and the fuzz targets of tests/fuzz, nothing after this.
  if(QR_FUZZ)
    add_subdirectory(host)
    add_subdirectory(tests/fuzz)
    return()
  endif()
  # QR_PANEL_ONLY (linux-armhf/linux-arm64 presets): cross builds of
  # qraster-panel and its tests only, without the host's glTF/PNG libraries.
  if(NOT QR_PANEL_ONLY)
    add_subdirectory(host)
    add_subdirectory(tools)
    add_subdirectory(tests)
  endif()
  add_subdirectory(firmware/boards/linux)
endif()
