# The vertex/fragment programs, header-only C++ (the seed's VP/FP pairs).
add_library(qraster_shaders INTERFACE)
target_include_directories(qraster_shaders INTERFACE ${PROJECT_SOURCE_DIR})
target_link_libraries(qraster_shaders INTERFACE qraster_core)
