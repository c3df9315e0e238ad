find_package(GTest REQUIRED)

# Unit tests of core (no GL) and the CPU renderer.
add_executable(surfcast_unit_tests
  expr_test.cpp
  tape_test.cpp
  bernstein_test.cpp
  root_finder_test.cpp
  certified_root_test.cpp
  frustum_test.cpp
  clip_outline_test.cpp
  frustum_form_test.cpp
  scene_test.cpp
  image_compare_test.cpp
  jsurf_test.cpp
)
target_link_libraries(surfcast_unit_tests PRIVATE surfcast_render_cpu GTest::gtest GTest::gtest_main)
target_compile_definitions(surfcast_unit_tests PRIVATE SURFCAST_ASSETS="${PROJECT_SOURCE_DIR}/assets"
  SURFCAST_TESTS="${CMAKE_CURRENT_SOURCE_DIR}")
gtest_discover_tests(surfcast_unit_tests DISCOVERY_TIMEOUT 60)

# The frustum-form CPU renderer against an independent per-ray oracle on the whole gallery.
add_executable(surfcast_agreement_tests agreement_test.cpp support/ray_oracle.cpp)
target_link_libraries(surfcast_agreement_tests PRIVATE surfcast_render_cpu GTest::gtest GTest::gtest_main)
target_compile_definitions(surfcast_agreement_tests PRIVATE SURFCAST_ASSETS="${PROJECT_SOURCE_DIR}/assets")
add_test(NAME cpu_renderer_agrees_with_oracle COMMAND surfcast_agreement_tests)

# The command line: exit codes, messages, output files.
add_test(NAME cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh $<TARGET_FILE:surfcast>)
target_include_directories(surfcast_unit_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(surfcast_agreement_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})

# GL: the GPU renderer through a real headless context (EGL/llvmpipe in CI).
add_executable(surfcast_gpu_tests gpu_agreement_test.cpp gpu_shader_test.cpp analytic_test.cpp)
target_link_libraries(surfcast_gpu_tests PRIVATE surfcast_render_gpu surfcast_platform GTest::gtest GTest::gtest_main)
target_include_directories(surfcast_gpu_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(surfcast_gpu_tests PRIVATE SURFCAST_ASSETS="${PROJECT_SOURCE_DIR}/assets")
gtest_discover_tests(surfcast_gpu_tests DISCOVERY_TIMEOUT 60)
# The gallery agreement again on a GL without fp64 (llvmpipe then offers GL 3.3).
add_test(NAME GpuAgreement.GalleryWithoutFp64 COMMAND surfcast_gpu_tests --gtest_filter=GpuAgreement.GpuMatchesCpuOnTheGallery)
set_tests_properties(GpuAgreement.GalleryWithoutFp64 PROPERTIES ENVIRONMENT "MESA_EXTENSION_OVERRIDE=-GL_ARB_gpu_shader_fp64")

# The GLFW window backend under Xvfb (Debian's xvfb-run, installed by scripts/bootstrap.sh).
add_executable(surfcast_window_tests glfw_window_test.cpp)
target_link_libraries(surfcast_window_tests PRIVATE surfcast_render_gpu surfcast_platform GTest::gtest GTest::gtest_main)
add_test(NAME glfw_window_under_xvfb COMMAND xvfb-run -a -s "-screen 0 1280x1024x24" $<TARGET_FILE:surfcast_window_tests>)

# Reference images (tests/golden/*.png); scripts/update-references regenerates them.
add_executable(surfcast_golden_tests golden_test.cpp)
target_link_libraries(surfcast_golden_tests PRIVATE surfcast_app GTest::gtest GTest::gtest_main)
target_include_directories(surfcast_golden_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/src)
target_compile_definitions(surfcast_golden_tests PRIVATE SURFCAST_ASSETS="${PROJECT_SOURCE_DIR}/assets"
  SURFCAST_TESTS="${CMAKE_CURRENT_SOURCE_DIR}" SURFCAST_TEST_OUTPUT="${CMAKE_CURRENT_BINARY_DIR}")
add_test(NAME reference_images COMMAND surfcast_golden_tests)

# PNG (libpng) and the OpenImageIO plugin, each checked against the other.
add_executable(surfcast_image_tests image_codec_test.cpp)
target_link_libraries(surfcast_image_tests PRIVATE surfcast_app GTest::gtest GTest::gtest_main)
target_compile_definitions(surfcast_image_tests PRIVATE SURFCAST_TESTS="${CMAKE_CURRENT_SOURCE_DIR}")
add_test(NAME image_codecs COMMAND surfcast_image_tests)
set_tests_properties(image_codecs PROPERTIES ENVIRONMENT "SURFCAST_PLUGIN_DIR=${PROJECT_BINARY_DIR}")

# The viewer in a real window under Xvfb, driven by a script.
add_test(NAME viewer_under_xvfb COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/viewer_test.sh $<TARGET_FILE:surfcast>)
# Every bad input the viewer can receive: shown, survived, the last good surface kept.
add_test(NAME viewer_bad_input_under_xvfb COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/viewer_bad_input_test.sh $<TARGET_FILE:surfcast>)

# Every degree 1..40, both renderers against the certified oracle (exact rational rays, real
# roots isolated on FLINT's exact integers: Debian's libflint-dev), with and without fp64.
find_path(FLINT_INCLUDE_DIR flint/fmpz_poly.h REQUIRED)
find_library(FLINT_LIBRARY flint REQUIRED)
find_library(GMP_LIBRARY gmp REQUIRED)
add_executable(surfcast_degree_tests degree_oracle_test.cpp support/exact_oracle.cpp)
target_include_directories(surfcast_degree_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${FLINT_INCLUDE_DIR})
target_link_libraries(surfcast_degree_tests PRIVATE surfcast_render_gpu surfcast_platform ${FLINT_LIBRARY} ${GMP_LIBRARY}
  GTest::gtest GTest::gtest_main)
add_test(NAME degrees_against_exact_oracle COMMAND surfcast_degree_tests)
add_test(NAME degrees_against_exact_oracle_without_fp64 COMMAND surfcast_degree_tests --gtest_filter=DegreeOracle.*)
set_tests_properties(degrees_against_exact_oracle_without_fp64 PROPERTIES ENVIRONMENT "MESA_EXTENSION_OVERRIDE=-GL_ARB_gpu_shader_fp64")
