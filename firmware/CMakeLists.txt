# The integer core: what runs on the device. No float, no heap, no exceptions.
set(QR_CORE_FLAGS -Wall -Wextra -Wdouble-promotion -Wfloat-conversion $<$<COMPILE_LANGUAGE:CXX>:-fno-exceptions -fno-rtti>)

# The pixel stage on a second core (config.h: QR_PIXEL_QUEUE, its measured
# reason): on for the RP2040, whose second core draws, and the host.
if(NOT QR_BARE_METAL OR QR_BOARD STREQUAL "rp2040-pico")
  set(qr_pixel_queue_default ON)
else()
  set(qr_pixel_queue_default OFF)
endif()
option(QR_PIXEL_QUEUE "render_rows can hand the pixel stage to a second core (PixelQueue)" ${qr_pixel_queue_default})

# Format-independent math: fixed point, frames, clipping.
add_library(qraster_core STATIC src/fixmath.cpp src/frame.cpp src/clip.cpp src/vertex.cpp src/setup.cpp src/workspace.cpp src/frame_state.cpp
            src/pixel_queue.cpp)
target_include_directories(qraster_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include ${PROJECT_SOURCE_DIR})
target_include_directories(qraster_core PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_options(qraster_core PRIVATE ${QR_CORE_FLAGS})
if(QR_EXTRA_DEFINES)
  target_compile_definitions(qraster_core PUBLIC ${QR_EXTRA_DEFINES})
endif()
# Scene limits (config.h: QR_MAX_OBJECTS, QR_MAX_FRAMES): the boards keep the
# small defaults, every other build (host tools, tests, fuzzers, Linux panel
# programs) draws scenes of up to 255 objects. Not a QR_EXTRA_DEFINES sweep
# switch: the limits change no arithmetic, only which scenes are accepted.
if(NOT QR_BARE_METAL)
  target_compile_definitions(qraster_core PUBLIC QR_LARGE_SCENES=1)
endif()

# The pipeline, once per framebuffer format (QR_PIXEL_FORMAT at compile time;
# each format lives in its own inline namespace, so the host links all three).
if(NOT DEFINED QR_PIPELINE_FORMATS)
  set(QR_PIPELINE_FORMATS RGB565 RGB888 GRAY4)
endif()
foreach(fmt IN LISTS QR_PIPELINE_FORMATS)
  string(TOLOWER ${fmt} lower)
  add_library(qraster_pipeline_${lower} STATIC src/pipeline.cpp)
  target_compile_definitions(qraster_pipeline_${lower} PRIVATE QR_PIXEL_FORMAT=QR_FMT_${fmt} QR_PIXEL_QUEUE=$<BOOL:${QR_PIXEL_QUEUE}>)
  target_compile_options(qraster_pipeline_${lower} PRIVATE ${QR_CORE_FLAGS})
  target_link_libraries(qraster_pipeline_${lower} PUBLIC qraster_core)
endforeach()
add_subdirectory(display)
