find_package(TinyGLTF REQUIRED)
find_package(PNG REQUIRED)
find_package(glm CONFIG REQUIRED)

# Host-side library: glTF loading, conversion to the fixed-point scene, the
# double-precision reference renderer, images and error metrics.
add_library(qraster_host STATIC
  scene.cpp
  gltf_scene.cpp
  convert.cpp
  pow_table_gen.cpp
  reference.cpp
  image.cpp
  metrics.cpp
  simulate.cpp
  simulate_rgb565.cpp
  simulate_rgb888.cpp
  simulate_gray4.cpp
)
target_include_directories(qraster_host PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(qraster_host PUBLIC qraster_core qraster_pipeline_rgb565 qraster_pipeline_rgb888 qraster_pipeline_gray4 qraster_shaders glm::glm PNG::PNG TinyGLTF::TinyGLTF)
target_compile_options(qraster_host PRIVATE -Wall -Wextra)

add_executable(qraster main.cpp)
target_link_libraries(qraster PRIVATE qraster_host)
target_compile_definitions(qraster PRIVATE QR_DEFAULT_SCENE="${PROJECT_SOURCE_DIR}/assets/bunny.gltf")
target_compile_options(qraster PRIVATE -Wall -Wextra)
