# Libraries, each a folder and a layer (STYLE.md): core (GL-free maths of the method: formula
# language, frustum form, root finder, shading, scenes) <- render (request/result types) <-
# render_cpu (the CPU reference renderer) and render_gpu (GLSL passes) <- app (the surfcast
# command). gl: GL entry points, RAII objects, programs. platform: headless EGL and OSMesa
# contexts, GLFW windows. io: image files and atomic writes, beside the layers (app and tests).
add_library(surfcast_core STATIC
  core/expr/parser.cpp
  core/expr/polynomial.cpp
  core/expr/expand.cpp
  core/expr/tape.cpp
  core/bernstein.cpp
  core/camera.cpp
  core/frustum.cpp
  core/normal_bound.cpp
  core/clip_outline.cpp
  core/frustum_form.cpp
  core/triple_products.cpp
  core/tile_ranges.cpp
  core/column_bands.cpp core/band_columns.cpp
  core/clip_intervals.cpp
  core/deep_bands.cpp
  core/ray_polynomial.cpp
  core/pick.cpp
  core/shading.cpp
  core/scene.cpp
  core/scene_parameters.cpp
  core/image_compare.cpp
  core/jsurf.cpp
  core/dither.cpp
  core/surf_look.cpp
  core/surf_script.cpp
  core/surf_tokens.cpp
  core/plane_curve.cpp
  core/singular_points.cpp
  core/singular_scene.cpp
  core/singular_marks.cpp
  core/singular_numerics.cpp
  core/singular_tensor.cpp
)
target_include_directories(surfcast_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# Its loops have an AVX2 clone beside the portable one (column_bands.cpp, band_columns.cpp, clip_intervals.cpp,
# triple_products.cpp): no contraction into
# FMA, so that both give the same doubles; sqrt without errno and branches of the clip intervals
# as selects (no traps), so that those run over lanes too. None of it changes a result.
set_source_files_properties(core/column_bands.cpp core/band_columns.cpp core/clip_intervals.cpp core/deep_bands.cpp
  core/triple_products.cpp PROPERTIES COMPILE_OPTIONS "-ffp-contract=off;-fno-math-errno;-fno-trapping-math")
target_link_libraries(surfcast_core PUBLIC glm::glm PRIVATE PkgConfig::TOMLPP)
surfcast_warnings(surfcast_core)

add_library(surfcast_render STATIC render/render_types.cpp render/memory_estimate.cpp render/certified_frame_plan.cpp)
target_link_libraries(surfcast_render PUBLIC surfcast_core)
surfcast_warnings(surfcast_render)

# The lockstep finder (render/cpu/batch_root.h) over Highway's headers, every target it can
# build (its scalar emulation among them, for the tests), dispatched by hand: not linked with
# libhwy.so (its static initialisation costs every process: batch_dispatch.cpp); no contraction into
# fused multiply-adds, so that each target's lanes compute the scalar finder's answers bit for
# bit.
find_path(HWY_INCLUDE_DIR hwy/highway.h REQUIRED)
add_library(surfcast_render_cpu STATIC render/cpu/cpu_renderer.cpp render/cpu/cpu_trace.cpp render/cpu/cpu_layers.cpp
  render/cpu/batch_root.cpp render/cpu/batch_contract.cpp render/cpu/batch_dispatch.cpp)
target_link_libraries(surfcast_render_cpu PUBLIC surfcast_render Threads::Threads)
target_include_directories(surfcast_render_cpu PRIVATE ${HWY_INCLUDE_DIR})
target_compile_options(surfcast_render_cpu PRIVATE -ffp-contract=off)
# The same targets in each of the three files: all that this compiler attains, but AVX3_DL, which
# adds nothing for doubles (the hand-written dispatch knows AVX3, AVX2, SSE4, SSSE3 and the
# fallback).
set_source_files_properties(render/cpu/batch_root.cpp render/cpu/batch_contract.cpp render/cpu/batch_dispatch.cpp
  PROPERTIES COMPILE_DEFINITIONS "HWY_COMPILE_ALL_ATTAINABLE;HWY_DISABLED_TARGETS=HWY_AVX3_DL")
surfcast_warnings(surfcast_render_cpu)

if(SURFCAST_WITH_GL)
  # gl: GL entry points, RAII objects, programs from the embedded shader files.
  set(SURFCAST_SHADER_FILES
    fullscreen.vert outline.vert column.frag root.frag marks.frag shade.frag probe.frag certified_probe.frag composite.frag nearest.frag
    target/core.glsl target/es.glsl lib/precision.glsl lib/contract.glsl
    lib/bernstein.glsl lib/root_finder.glsl lib/certified_root.glsl lib/frustum.glsl lib/normal_bound.glsl
    lib/shading.glsl lib/band_halves.glsl)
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

  add_library(surfcast_render_gpu STATIC render/gpu/gpu_renderer.cpp render/gpu/gpu_upload.cpp render/gpu/gpu_uniforms.cpp
    render/gpu/gpu_readback.cpp render/gpu/gpu_composite.cpp render/gpu/gpu_nearest.cpp
    render/gpu/passes.cpp)
  # render_cpu: the certified path redoes the rays the shaders cannot decide on the CPU.
  target_link_libraries(surfcast_render_gpu PUBLIC surfcast_render surfcast_render_cpu surfcast_gl)
  surfcast_warnings(surfcast_render_gpu)
endif()

if(EMSCRIPTEN)
  # The web build: the page's module on the libraries above (src/web/CMakeLists.txt).
  add_subdirectory(web)
  return()
endif()

# io: PNG through libpng here; every other image format through OpenImageIO in the plugin
# libsurfcast_oiio.so, loaded on first use (why: io/image_codec.h).
pkg_check_modules(PNG REQUIRED IMPORTED_TARGET libpng)
# ZLIB (top level): png_idat.cpp deflates the image data itself, in parts on threads.
add_library(surfcast_io STATIC io/atomic_file.cpp io/bilevel_io.cpp io/image_io.cpp io/png_codec.cpp io/png_idat.cpp)
target_link_libraries(surfcast_io PUBLIC surfcast_core PRIVATE PkgConfig::PNG ZLIB::ZLIB Threads::Threads ${CMAKE_DL_LIBS})
target_compile_definitions(surfcast_io PRIVATE SURFCAST_PLUGIN_RELDIR="${SURFCAST_INSTALL_PLUGINDIR_FROM_BIN}")
surfcast_warnings(surfcast_io)
# Debian 12's OpenImageIOConfig.cmake points at OpenCV and PyImath files that its -dev
# package does not pull in; its pkg-config file is self-contained.
pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO)
add_library(surfcast_oiio MODULE io/oiio_codec.cpp)
target_include_directories(surfcast_oiio PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(surfcast_oiio PRIVATE PkgConfig::OIIO)
set_target_properties(surfcast_oiio PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
surfcast_warnings(surfcast_oiio)
add_dependencies(surfcast_io surfcast_oiio) # whatever writes images may write EXR

set(app_sources
  app/cli.cpp
  app/memory_limit.cpp
  app/gallery.cpp
  app/scene_options.cpp
  app/scene_compile.cpp
  app/render_command.cpp
  app/bench_command.cpp
  app/bench_singular.cpp
  app/list_command.cpp
  app/export_command.cpp
  app/singular_command.cpp
  app/singular_progress.cpp
  app/surf_command.cpp
  app/surf_cuts.cpp
  app/surf_output.cpp
  app/diff_command.cpp
  app/render_session.cpp
  app/renderer_choice.cpp
  app/frame_sequence.cpp
  app/view_command.cpp
  app/viewer/orbit_camera.cpp
)
set(app_libraries surfcast_render_cpu surfcast_io CLI11::CLI11)

if(SURFCAST_WITH_GL)
  # platform: headless EGL, OSMesa (and GLFW for the viewer). Used by app and tests only.
  pkg_check_modules(EGL REQUIRED IMPORTED_TARGET egl)
  add_library(surfcast_platform STATIC platform/context.cpp platform/egl_context.cpp)
  target_link_libraries(surfcast_platform PUBLIC surfcast_gl PRIVATE PkgConfig::EGL ${CMAKE_DL_LIBS})
  if(SURFCAST_WITH_OSMESA)
    # OSMesa: its headers only; the library is loaded with dlopen when the fallback is used.
    pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
    target_sources(surfcast_platform PRIVATE platform/osmesa_context.cpp)
    target_include_directories(surfcast_platform PRIVATE ${OSMESA_INCLUDE_DIRS})
  else()
    target_sources(surfcast_platform PRIVATE platform/without_osmesa.cpp)
  endif()
  if(SURFCAST_WITH_VIEWER)
    pkg_check_modules(GLFW REQUIRED IMPORTED_TARGET glfw3)
    target_sources(surfcast_platform PRIVATE platform/glfw_context.cpp)
    target_link_libraries(surfcast_platform PRIVATE PkgConfig::GLFW)
  endif()
  surfcast_warnings(surfcast_platform)

  list(APPEND app_sources app/gpu_session.cpp app/bench_gpu.cpp)
  list(APPEND app_libraries surfcast_render_gpu surfcast_platform)
else()
  list(APPEND app_sources app/without_gl.cpp)
endif()

if(SURFCAST_WITH_VIEWER)
  # Dear ImGui (Debian's libimgui-dev, with its GLFW and OpenGL 3 backends) for the viewer's
  # panel: a well-kept immediate-mode UI instead of hand-drawn widgets.
  pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)
  list(APPEND app_sources app/viewer/viewer.cpp app/viewer/viewer_actions.cpp app/viewer/viewer_panel.cpp
    app/viewer/viewer_script.cpp app/viewer/viewer_singular.cpp)
  list(APPEND app_libraries PkgConfig::IMGUI PkgConfig::GLFW ${CMAKE_DL_LIBS})
else()
  list(APPEND app_sources app/without_viewer.cpp)
endif()

add_library(surfcast_app STATIC ${app_sources})
target_link_libraries(surfcast_app PUBLIC ${app_libraries})
# The gallery is found relative to the executable (app/gallery.cpp): SHAREDIR_FROM_BIN in an
# install, the source tree's assets/ only from the build tree (SURFCAST_BUILD_TREE).
target_compile_definitions(surfcast_app PRIVATE SURFCAST_VERSION="${PROJECT_VERSION}"
  SURFCAST_SHAREDIR_FROM_BIN="${SURFCAST_INSTALL_SHAREDIR_FROM_BIN}" SURFCAST_BUILD_OPTIONS="${SURFCAST_BUILD_OPTIONS}")
surfcast_warnings(surfcast_app)

add_executable(surfcast app/main.cpp)
target_link_libraries(surfcast PRIVATE surfcast_app)
set_target_properties(surfcast PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

# bench/coverage_iou: coverage masks of two images compared (bench/jsurf-compare).
add_executable(coverage_iou ${PROJECT_SOURCE_DIR}/bench/coverage_iou.cpp)
target_link_libraries(coverage_iou PRIVATE surfcast_io)
set_target_properties(coverage_iou PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
surfcast_warnings(coverage_iou)

if(SURFCAST_PYTHON)
  add_subdirectory(python)
endif()
