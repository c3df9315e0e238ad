cmake_minimum_required(VERSION 3.22)
project(surfcast VERSION 0.1.0 LANGUAGES CXX)

# Release by default: the CPU stage and the CPU renderer are benchmarked.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

include(CMakeDependentOption)
option(SURFCAST_BUILD_TESTS "Build the test suite" ON)
# Building in parts: with SURFCAST_WITH_GL=OFF, core, the CPU renderer, the CLI and their tests
# build with none of the GL, EGL, OSMesa, GLFW or ImGui packages installed.
option(SURFCAST_WITH_GL "The GPU renderer (GL, headless EGL)" ON)
cmake_dependent_option(SURFCAST_WITH_VIEWER "The interactive viewer (GLFW, Dear ImGui)" ON "SURFCAST_WITH_GL" OFF)
cmake_dependent_option(SURFCAST_WITH_OSMESA "OSMesa as the headless fallback (headers only; loaded with dlopen)" ON
  "SURFCAST_WITH_GL" OFF)
option(SURFCAST_WERROR "Treat compiler warnings as errors (CI)" OFF)
option(SURFCAST_SANITIZE "Build everything with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(SURFCAST_FUZZ "Build the libFuzzer targets (clang only)" OFF)
# The Python package's module (src/python; pip install . builds it through scikit-build-core,
# pyproject.toml): the same libraries as the command, built position-independent.
cmake_dependent_option(SURFCAST_PYTHON "The Python module surfcast._surfcast (pybind11)" OFF "SURFCAST_WITH_GL" OFF)
# Position-independent everywhere, not only for the module: the command's build and pip's build
# then compile the libraries with the same flags, and ccache serves pip's from the command's
# (scripts/test-python after ctest). Debian's compiler makes PIE executables anyway.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

if(SURFCAST_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(SURFCAST_FUZZ)
  # Coverage instrumentation everywhere; the fuzzer main only in the fuzz targets.
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

if(EMSCRIPTEN)
  # The web build (scripts/web): core, the renderers and src/web compiled to WebAssembly by
  # Debian's emscripten, with the header-only libraries from their Debian packages.
  include(cmake/web.cmake)
else()
  find_package(Threads REQUIRED)
  find_package(ZLIB REQUIRED)
  find_package(glm REQUIRED)
  find_package(CLI11 REQUIRED)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(TOMLPP REQUIRED IMPORTED_TARGET tomlplusplus)
endif()

# The warnings of every target of ours (src, tests, fuzz targets): one interface target.
add_library(surfcast_warnings INTERFACE)
target_compile_options(surfcast_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion
  $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict> $<$<BOOL:${SURFCAST_WERROR}>:-Werror>)
function(surfcast_warnings target)
  target_link_libraries(${target} PRIVATE surfcast_warnings)
endfunction()

# The installed layout, relative to the prefix; the executable finds its plugin and data from
# its own path (../lib/surfcast, ../share/surfcast), so an installed tree can be moved.
set(SURFCAST_INSTALL_BINDIR bin)
set(SURFCAST_INSTALL_PLUGINDIR lib/surfcast)
set(SURFCAST_INSTALL_SHAREDIR share/surfcast)
set(SURFCAST_INSTALL_DOCDIR share/doc/surfcast)
set(SURFCAST_INSTALL_PLUGINDIR_FROM_BIN ../${SURFCAST_INSTALL_PLUGINDIR})
set(SURFCAST_INSTALL_SHAREDIR_FROM_BIN ../${SURFCAST_INSTALL_SHAREDIR})
# In the build tree the executable finds the data through this link to the source tree.
file(MAKE_DIRECTORY ${PROJECT_BINARY_DIR}/share)
file(CREATE_LINK ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/share/surfcast SYMBOLIC)
# What `surfcast --version -v` reports.
set(SURFCAST_BUILD_OPTIONS "GL=${SURFCAST_WITH_GL} VIEWER=${SURFCAST_WITH_VIEWER} OSMESA=${SURFCAST_WITH_OSMESA} ${CMAKE_BUILD_TYPE}")

add_subdirectory(src)
if(EMSCRIPTEN)
  return()
endif()

if(SURFCAST_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SURFCAST_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

if(SKBUILD)
  # pip install .: the wheel holds the package (src/python/CMakeLists.txt), not the command.
  return()
endif()
include(cmake/install.cmake)
