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

option(SURFCAST_BUILD_TESTS "Build the test suite" ON)
option(SURFCAST_SANITIZE "Build everything with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(SURFCAST_FUZZ "Build the libFuzzer targets (clang only)" OFF)

if(SURFCAST_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(SURFCAST_FUZZ)
  # Coverage instrumentation everywhere; the fuzzer main only in the fuzz targets.
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

find_package(Threads REQUIRED)
find_package(glm REQUIRED)
find_package(CLI11 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(TOMLPP REQUIRED IMPORTED_TARGET tomlplusplus)

function(surfcast_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion
    $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>)
endfunction()

add_subdirectory(src)

if(SURFCAST_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SURFCAST_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
