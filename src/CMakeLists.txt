# core: GL-free maths of the method (formula language, frustum form, root finder, shading,
# scenes). render/cpu: the CPU reference renderer. app: the surfcast command.
add_library(surfcast_core STATIC
  core/expr/parser.cpp
  core/expr/polynomial.cpp
  core/expr/expand.cpp
  core/expr/tape.cpp
  core/bernstein.cpp
  core/camera.cpp
  core/frustum.cpp
  core/frustum_form.cpp
  core/shading.cpp
  core/scene.cpp
)
target_include_directories(surfcast_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(surfcast_core PUBLIC glm::glm PRIVATE PkgConfig::TOMLPP)
surfcast_warnings(surfcast_core)

add_library(surfcast_render_cpu STATIC render/cpu/cpu_renderer.cpp)
target_link_libraries(surfcast_render_cpu PUBLIC surfcast_core Threads::Threads)
surfcast_warnings(surfcast_render_cpu)

add_library(surfcast_app STATIC
  app/cli.cpp
  app/gallery.cpp
  app/image_io.cpp
  app/scene_options.cpp
  app/render_command.cpp
  app/bench_command.cpp
  app/list_command.cpp
)
target_link_libraries(surfcast_app PUBLIC surfcast_render_cpu CLI11::CLI11)
target_compile_definitions(surfcast_app PRIVATE SURFCAST_SOURCE_ASSETS="${PROJECT_SOURCE_DIR}/assets")
# Debian 12's OpenImageIOConfig.cmake points at OpenCV and PyImath files that its -dev
# package does not pull in; its pkg-config file is self-contained.
pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO)
target_link_libraries(surfcast_app PRIVATE PkgConfig::OIIO)
surfcast_warnings(surfcast_app)

add_executable(surfcast app/main.cpp)
target_link_libraries(surfcast PRIVATE surfcast_app)
set_target_properties(surfcast PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
