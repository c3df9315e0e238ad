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
  core/clip_outline.cpp
  core/frustum_form.cpp
  core/shading.cpp
  core/scene.cpp
  core/image_compare.cpp
  core/jsurf.cpp
)
target_include_directories(surfcast_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(surfcast_core PUBLIC glm::glm PRIVATE PkgConfig::TOMLPP)
surfcast_warnings(surfcast_core)

add_library(surfcast_render_cpu STATIC render/render_types.cpp render/cpu/cpu_renderer.cpp)
target_link_libraries(surfcast_render_cpu PUBLIC surfcast_core Threads::Threads)
surfcast_warnings(surfcast_render_cpu)

# gl: GL entry points, RAII objects, programs from the embedded shader files.
set(SURFCAST_SHADER_FILES
  fullscreen.vert outline.vert column.frag root.frag marks.frag shade.frag lib/precision.glsl lib/contract.glsl
  lib/bernstein.glsl lib/root_finder.glsl lib/certified_root.glsl lib/frustum.glsl
  lib/shading.glsl)
set(shader_paths "")
foreach(f IN LISTS SURFCAST_SHADER_FILES)
  list(APPEND shader_paths "${PROJECT_SOURCE_DIR}/shaders/${f}")
endforeach()
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/shader_files_embedded.cpp
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${CMAKE_CURRENT_BINARY_DIR}/shader_files_embedded.cpp
          -DROOT=${PROJECT_SOURCE_DIR}/shaders "-DFILES=${SURFCAST_SHADER_FILES}"
          -P ${PROJECT_SOURCE_DIR}/cmake/embed_shaders.cmake
  DEPENDS ${shader_paths} ${PROJECT_SOURCE_DIR}/cmake/embed_shaders.cmake
  COMMENT "Embedding shaders"
  VERBATIM)
add_library(surfcast_gl STATIC gl/gl_api.cpp gl/objects.cpp gl/program.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/shader_files_embedded.cpp)
target_include_directories(surfcast_gl PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
surfcast_warnings(surfcast_gl)

add_library(surfcast_render_gpu STATIC render/gpu/gpu_renderer.cpp)
target_link_libraries(surfcast_render_gpu PUBLIC surfcast_render_cpu surfcast_gl)
surfcast_warnings(surfcast_render_gpu)

# platform: headless EGL, OSMesa (and GLFW for the viewer). Used by app and tests only.
pkg_check_modules(EGL REQUIRED IMPORTED_TARGET egl)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(GLFW REQUIRED IMPORTED_TARGET glfw3)
add_library(surfcast_platform STATIC platform/context.cpp platform/egl_context.cpp platform/osmesa_context.cpp
  platform/glfw_context.cpp)
# OSMesa: its headers only; the library is loaded with dlopen when the fallback is used.
target_include_directories(surfcast_platform PRIVATE ${OSMESA_INCLUDE_DIRS})
target_link_libraries(surfcast_platform PUBLIC surfcast_gl PRIVATE PkgConfig::EGL PkgConfig::GLFW ${CMAKE_DL_LIBS})
surfcast_warnings(surfcast_platform)

add_library(surfcast_app STATIC
  app/cli.cpp
  app/gallery.cpp
  app/atomic_file.cpp
  app/image_io.cpp
  app/png_codec.cpp
  app/scene_options.cpp
  app/render_command.cpp
  app/bench_command.cpp
  app/list_command.cpp
  app/export_command.cpp
  app/diff_command.cpp
  app/render_session.cpp
  app/frame_sequence.cpp
  app/view_command.cpp
  app/viewer/orbit_camera.cpp
  app/viewer/viewer.cpp
  app/viewer/viewer_panel.cpp
  app/viewer/viewer_script.cpp
)
target_link_libraries(surfcast_app PUBLIC surfcast_render_gpu surfcast_platform CLI11::CLI11)
target_compile_definitions(surfcast_app PRIVATE SURFCAST_SOURCE_ASSETS="${PROJECT_SOURCE_DIR}/assets"
  SURFCAST_VERSION="${PROJECT_VERSION}")
# PNG through libpng in the executable; every other image format through OpenImageIO in the
# plugin libsurfcast_oiio.so, loaded on first use (why: app/image_codec.h).
pkg_check_modules(PNG REQUIRED IMPORTED_TARGET libpng)
target_link_libraries(surfcast_app PRIVATE PkgConfig::PNG)
# Debian 12's OpenImageIOConfig.cmake points at OpenCV and PyImath files that its -dev
# package does not pull in; its pkg-config file is self-contained.
pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO)
add_library(surfcast_oiio MODULE app/oiio_codec.cpp)
target_include_directories(surfcast_oiio PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(surfcast_oiio PRIVATE PkgConfig::OIIO)
set_target_properties(surfcast_oiio PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
surfcast_warnings(surfcast_oiio)
# Dear ImGui (Debian's libimgui-dev, with its GLFW and OpenGL 3 backends) for the viewer's
# panel: a well-kept immediate-mode UI instead of hand-drawn widgets.
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)
target_link_libraries(surfcast_app PRIVATE PkgConfig::IMGUI PkgConfig::GLFW ${CMAKE_DL_LIBS})
surfcast_warnings(surfcast_app)

add_executable(surfcast app/main.cpp)
target_link_libraries(surfcast PRIVATE surfcast_app)
set_target_properties(surfcast PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
add_dependencies(surfcast surfcast_oiio)
add_dependencies(surfcast_app surfcast_oiio) # the tests that link the app write EXR too
