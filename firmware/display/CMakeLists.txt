# The panel layer: MIPI DCS, the panel table, partial updates. Device code
# (integer-only, no heap, no exceptions), shared with the bare-metal boards.
add_library(qraster_display STATIC mipi_dcs.cpp panels.cpp partial.cpp)
target_include_directories(qraster_display PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/../include)
target_compile_options(qraster_display PRIVATE ${QR_CORE_FLAGS})
