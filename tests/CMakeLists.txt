# The test suite. Labels (ctest -L LABEL): unit (core and the CPU renderer, no GL), gl (the GPU
# renderer on a real headless context: EGL/llvmpipe in CI), golden (reference images), cli
# (the surfcast command), viewer (windows under Xvfb), install (the installed tree, the .deb).
# A GL-free build (SURFCAST_WITH_GL=OFF) has the unit and cli tests and the install test.
find_package(GTest REQUIRED)

# surfcast_test(NAME LABEL COMMAND...): add_test with its label.
function(surfcast_test name label)
  add_test(NAME ${name} COMMAND ${ARGN})
  set_tests_properties(${name} PROPERTIES LABELS ${label})
endfunction()

# A gtest executable of ours: warnings, includes, gtest_main.
function(surfcast_gtest target)
  add_executable(${target} ${ARGN})
  target_link_libraries(${target} PRIVATE GTest::gtest GTest::gtest_main)
  target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${target} PRIVATE SURFCAST_ASSETS="${PROJECT_SOURCE_DIR}/assets"
    SURFCAST_TESTS="${CMAKE_CURRENT_SOURCE_DIR}")
  surfcast_warnings(${target})
endfunction()

# Unit tests of core (no GL) and the CPU renderer.
surfcast_gtest(surfcast_unit_tests
  expr_test.cpp
  tape_test.cpp
  bernstein_test.cpp
  root_finder_test.cpp
  certified_root_test.cpp
  frustum_test.cpp
  clip_outline_test.cpp
  normal_bound_test.cpp
  frustum_form_test.cpp
  tile_ranges_test.cpp
  column_bands_test.cpp
  scene_test.cpp
  image_compare_test.cpp
  jsurf_test.cpp
  surf_script_test.cpp
  singular_points_test.cpp
  renderer_choice_test.cpp
  batch_root_test.cpp
  frame_plan_test.cpp
  ${PROJECT_SOURCE_DIR}/src/app/renderer_choice.cpp
)
target_link_libraries(surfcast_unit_tests PRIVATE surfcast_render_cpu)
gtest_discover_tests(surfcast_unit_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)

# The frustum-form CPU renderer against an independent per-ray oracle on the whole gallery.
surfcast_gtest(surfcast_agreement_tests agreement_test.cpp support/ray_oracle.cpp)
target_link_libraries(surfcast_agreement_tests PRIVATE surfcast_render_cpu)
surfcast_test(cpu_renderer_agrees_with_oracle unit surfcast_agreement_tests)

# PNG (libpng) and the OpenImageIO plugin, each checked against the other.
surfcast_gtest(surfcast_image_tests image_codec_test.cpp)
target_link_libraries(surfcast_image_tests PRIVATE surfcast_io ZLIB::ZLIB)
surfcast_test(image_codecs unit surfcast_image_tests)
set_tests_properties(image_codecs PROPERTIES ENVIRONMENT "SURFCAST_PLUGIN_DIR=${PROJECT_BINARY_DIR}")

# The command line: exit codes, messages, output files.
surfcast_test(cli cli bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh $<TARGET_FILE:surfcast>)
# Hostile input: output paths, standard output, untrusted names, unknown names, messages.
surfcast_test(hostile_input cli bash ${CMAKE_CURRENT_SOURCE_DIR}/hostile_test.sh $<TARGET_FILE:surfcast>)
# surf scripts against surf-alggeo, and Singular's plot() through src/compat/surf (both peers
# installed by scripts/test).
surfcast_test(surf_scripts cli bash ${CMAKE_CURRENT_SOURCE_DIR}/surf_test.sh $<TARGET_FILE:surfcast>
              ${PROJECT_SOURCE_DIR}/src/compat)
# surfcast singular against Singular's exact solutions of the Jacobian ideal, and the record
# surfaces' counts.
surfcast_test(singular_points_against_Singular cli bash ${CMAKE_CURRENT_SOURCE_DIR}/singular_check.sh $<TARGET_FILE:surfcast>)

# cmake --install into a prefix that is then moved; DESTDIR; the .deb (cpack).
surfcast_test(install_and_move install bash ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${PROJECT_BINARY_DIR})

# Every degree 1..40 against the certified oracle (exact rational rays, real roots isolated on
# FLINT's exact integers: Debian's libflint-dev): the CPU renderer always, the GPU renderer
# where GL is built, with and without fp64.
find_path(FLINT_INCLUDE_DIR flint/fmpz_poly.h REQUIRED)
find_library(FLINT_LIBRARY flint REQUIRED)
find_library(GMP_LIBRARY gmp REQUIRED)
surfcast_gtest(surfcast_degree_tests degree_oracle_test.cpp ray_polynomial_test.cpp triple_double_test.cpp
  support/exact_oracle.cpp)
target_include_directories(surfcast_degree_tests PRIVATE ${FLINT_INCLUDE_DIR})
target_link_libraries(surfcast_degree_tests PRIVATE surfcast_render_cpu ${FLINT_LIBRARY} ${GMP_LIBRARY})

# Zoomed in 10^2..10^8 onto nodes and a cusp, against the same oracle with the rays' exact ends.
surfcast_gtest(surfcast_deep_zoom_tests deep_zoom_test.cpp support/exact_oracle.cpp)
target_include_directories(surfcast_deep_zoom_tests PRIVATE ${FLINT_INCLUDE_DIR})
target_link_libraries(surfcast_deep_zoom_tests PRIVATE surfcast_render_cpu ${FLINT_LIBRARY} ${GMP_LIBRARY})

# All crossings and compositing against closed forms and the all-roots oracle.
surfcast_gtest(surfcast_layers_tests layers_test.cpp support/exact_oracle.cpp)
target_include_directories(surfcast_layers_tests PRIVATE ${FLINT_INCLUDE_DIR})
target_link_libraries(surfcast_layers_tests PRIVATE surfcast_render_cpu ${FLINT_LIBRARY} ${GMP_LIBRARY})

if(NOT SURFCAST_WITH_GL)
  surfcast_test(degrees_against_exact_oracle unit surfcast_degree_tests)
  surfcast_test(deep_zoom_against_exact_oracle unit surfcast_deep_zoom_tests)
  surfcast_test(layers_against_closed_forms_and_oracle unit surfcast_layers_tests)
  return()
endif()

target_link_libraries(surfcast_layers_tests PRIVATE surfcast_render_gpu surfcast_platform)
target_compile_definitions(surfcast_layers_tests PRIVATE SURFCAST_TEST_GPU=1)
surfcast_test(layers_against_closed_forms_and_oracle gl surfcast_layers_tests)
# Without fp64 the compositing is certified in float (composite.frag's banded columns): the
# exact oracle's crossings too.
surfcast_test(layers_without_fp64 gl surfcast_layers_tests --gtest_filter=Layers.*)
set_tests_properties(layers_without_fp64 PROPERTIES ENVIRONMENT "MESA_EXTENSION_OVERRIDE=-GL_ARB_gpu_shader_fp64")

target_link_libraries(surfcast_degree_tests PRIVATE surfcast_render_gpu surfcast_platform)
target_compile_definitions(surfcast_degree_tests PRIVATE SURFCAST_TEST_GPU=1)
surfcast_test(degrees_against_exact_oracle gl surfcast_degree_tests)
surfcast_test(degrees_against_exact_oracle_without_fp64 gl surfcast_degree_tests --gtest_filter=DegreeOracle.*)
set_tests_properties(degrees_against_exact_oracle_without_fp64 PROPERTIES ENVIRONMENT "MESA_EXTENSION_OVERRIDE=-GL_ARB_gpu_shader_fp64")

target_link_libraries(surfcast_deep_zoom_tests PRIVATE surfcast_render_gpu surfcast_platform)
target_compile_definitions(surfcast_deep_zoom_tests PRIVATE SURFCAST_TEST_GPU=1)
surfcast_test(deep_zoom_against_exact_oracle gl surfcast_deep_zoom_tests)
surfcast_test(deep_zoom_against_exact_oracle_without_fp64 gl surfcast_deep_zoom_tests)
set_tests_properties(deep_zoom_against_exact_oracle_without_fp64 PROPERTIES ENVIRONMENT "MESA_EXTENSION_OVERRIDE=-GL_ARB_gpu_shader_fp64")
# The same on OpenGL ES 3.0 (SURFCAST_GL=egl-es), WebGL2's API: the web page's GLSL ES programs
# and its texel arrays in 2D textures (shaders/target/es.glsl), natively on llvmpipe.
surfcast_test(deep_zoom_against_exact_oracle_on_gles gl surfcast_deep_zoom_tests)
set_tests_properties(deep_zoom_against_exact_oracle_on_gles PROPERTIES ENVIRONMENT "SURFCAST_GL=egl-es")
surfcast_test(layers_on_gles gl surfcast_layers_tests --gtest_filter=Layers.*:-Layers.AllCrossings*)
set_tests_properties(layers_on_gles PROPERTIES ENVIRONMENT "SURFCAST_GL=egl-es")

# The certified GLSL finder's decisions against the exact roots of what it is given (FLINT).
surfcast_gtest(surfcast_certified_probe_tests certified_probe_test.cpp support/exact_oracle.cpp)
target_include_directories(surfcast_certified_probe_tests PRIVATE ${FLINT_INCLUDE_DIR})
target_link_libraries(surfcast_certified_probe_tests PRIVATE surfcast_render_gpu surfcast_platform ${FLINT_LIBRARY}
                      ${GMP_LIBRARY})
surfcast_test(certified_glsl_finder_against_exact_roots gl surfcast_certified_probe_tests)

# GL: the GPU renderer through a real headless context (EGL/llvmpipe in CI).
surfcast_gtest(surfcast_gpu_tests gpu_agreement_test.cpp gpu_shader_test.cpp gpu_twin_test.cpp analytic_test.cpp normal_test.cpp
  loop_unroll_test.cpp)
target_link_libraries(surfcast_gpu_tests PRIVATE surfcast_render_gpu surfcast_platform)
gtest_discover_tests(surfcast_gpu_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS gl)
# The gallery agreement again on a GL without fp64 (llvmpipe then offers GL 3.3).
surfcast_test(GpuAgreement.GalleryWithoutFp64 gl surfcast_gpu_tests
              --gtest_filter=GpuAgreement.GpuMatchesCpuOnTheGallery:GpuAgreement.AutoCertifiesInFloatWhereFloatDecidesTheRays)
set_tests_properties(GpuAgreement.GalleryWithoutFp64 PROPERTIES ENVIRONMENT "MESA_EXTENSION_OVERRIDE=-GL_ARB_gpu_shader_fp64")
surfcast_test(GpuAgreement.GalleryOnGles gl surfcast_gpu_tests
              --gtest_filter=GpuAgreement.GpuMatchesCpuOnTheGallery:GpuAgreement.AutoCertifiesInFloatWhereFloatDecidesTheRays)
set_tests_properties(GpuAgreement.GalleryOnGles PROPERTIES ENVIRONMENT "SURFCAST_GL=egl-es")
surfcast_test(Normals.GalleryWithoutFp64 gl surfcast_gpu_tests --gtest_filter=Normals.*)
set_tests_properties(Normals.GalleryWithoutFp64 PROPERTIES ENVIRONMENT "MESA_EXTENSION_OVERRIDE=-GL_ARB_gpu_shader_fp64")

# Reference images (tests/golden/*.png); scripts/update-references regenerates them.
surfcast_gtest(surfcast_golden_tests golden_test.cpp)
target_link_libraries(surfcast_golden_tests PRIVATE surfcast_render_gpu surfcast_platform surfcast_io)
target_compile_definitions(surfcast_golden_tests PRIVATE SURFCAST_TEST_OUTPUT="${CMAKE_CURRENT_BINARY_DIR}")
surfcast_test(reference_images golden surfcast_golden_tests)

if(NOT SURFCAST_WITH_VIEWER)
  return()
endif()
# The viewer's scene actions on a bare state: no window, no GL.
surfcast_gtest(surfcast_viewer_actions_tests viewer_actions_test.cpp)
target_link_libraries(surfcast_viewer_actions_tests PRIVATE surfcast_app)
target_include_directories(surfcast_viewer_actions_tests PRIVATE ${PROJECT_SOURCE_DIR}/src)
gtest_discover_tests(surfcast_viewer_actions_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)

# The GLFW window backend under Xvfb (Debian's xvfb-run, installed by scripts/bootstrap.sh).
surfcast_gtest(surfcast_window_tests glfw_window_test.cpp)
target_link_libraries(surfcast_window_tests PRIVATE surfcast_render_gpu surfcast_platform)
surfcast_test(glfw_window_under_xvfb viewer xvfb-run -a -s "-screen 0 1280x1024x24" $<TARGET_FILE:surfcast_window_tests>)
# The viewer in a real window under Xvfb, driven by a script.
surfcast_test(viewer_under_xvfb viewer bash ${CMAKE_CURRENT_SOURCE_DIR}/viewer_test.sh $<TARGET_FILE:surfcast>)
# The wheel toward the surface under the cursor, 10^-7 of the clip radius into a node and back.
surfcast_test(viewer_zoom_under_xvfb viewer bash ${CMAKE_CURRENT_SOURCE_DIR}/viewer_zoom_test.sh $<TARGET_FILE:surfcast>)
# Every bad input the viewer can receive: shown, survived, the last good surface kept.
surfcast_test(viewer_bad_input_under_xvfb viewer bash ${CMAKE_CURRENT_SOURCE_DIR}/viewer_bad_input_test.sh $<TARGET_FILE:surfcast>)
# The viewer's singular points: the toggle, the marks, the count following a parameter.
surfcast_test(viewer_singular_points_under_xvfb viewer bash ${CMAKE_CURRENT_SOURCE_DIR}/viewer_singular_test.sh
              $<TARGET_FILE:surfcast>)
# Singular's surfer() through src/compat/surfer: the viewer on its .jsurf without an extension.
surfcast_test(singular_surfer_under_xvfb viewer bash ${CMAKE_CURRENT_SOURCE_DIR}/surfer_test.sh $<TARGET_FILE:surfcast>
              ${PROJECT_SOURCE_DIR}/src/compat)
