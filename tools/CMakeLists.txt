# Host tools.

# scene_to_c: a glTF scene as const C++ data for the firmware (firmware/boards runs it).
add_executable(scene_to_c scene_to_c.cpp)
target_link_libraries(scene_to_c PRIVATE qraster_host)
target_compile_options(scene_to_c PRIVATE -Wall -Wextra)

# panel_decode: a qraster-panel capture replayed through the panel-controller model (docs/panel.md).
add_executable(panel_decode panel_decode.cpp)
target_link_libraries(panel_decode PRIVATE qraster_panel_capture qraster_host)
target_compile_options(panel_decode PRIVATE -Wall -Wextra)
