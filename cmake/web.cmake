# The web build's dependencies (scripts/web runs emcmake cmake): GLM, toml++ and Highway are
# header-only, so their Debian packages serve here too, but not through /usr/include, whose
# glibc headers break emscripten's own: each gets a folder of its own in the build, holding a
# link to its headers alone (../shared/WEB.md). Khronos' glcorearb.h likewise, for gl/gl_api.h's
# prototypes and enums (WebGL2 takes the same entry points). Threads::Threads is empty: the
# one-thread module starts no pool (std::thread::hardware_concurrency() is 1 there), and the
# threads module (SURFCAST_WEB_THREADS, below) is built with -pthread throughout.
set(SURFCAST_WEB_INCLUDE ${PROJECT_BINARY_DIR}/web-include)
file(MAKE_DIRECTORY ${SURFCAST_WEB_INCLUDE}/GL)
foreach(link glm toml++ hwy GL/glcorearb.h)
  if(NOT EXISTS /usr/include/${link})
    message(FATAL_ERROR "/usr/include/${link} is missing: scripts/web installs libglm-dev, libtomlplusplus-dev, "
                        "libhwy-dev and libgl-dev")
  endif()
  file(CREATE_LINK /usr/include/${link} ${SURFCAST_WEB_INCLUDE}/${link} SYMBOLIC)
endforeach()

add_library(glm::glm INTERFACE IMPORTED)
target_include_directories(glm::glm SYSTEM INTERFACE ${SURFCAST_WEB_INCLUDE})
add_library(PkgConfig::TOMLPP INTERFACE IMPORTED)
target_include_directories(PkgConfig::TOMLPP SYSTEM INTERFACE ${SURFCAST_WEB_INCLUDE})
target_compile_definitions(PkgConfig::TOMLPP INTERFACE TOML_HEADER_ONLY=1)
add_library(Threads::Threads INTERFACE IMPORTED)
set(HWY_INCLUDE_DIR ${SURFCAST_WEB_INCLUDE})
include_directories(SYSTEM ${SURFCAST_WEB_INCLUDE}) # GL/glcorearb.h for gl/
# libc++ 13 throws nothing unless asked (a throw aborts): every error of the core is an exception.
add_compile_options(-fexceptions)
add_link_options(-fexceptions)

# SURFCAST_WEB_THREADS: the module for pages a server isolates (Cross-Origin-Opener-Policy and
# -Embedder-Policy, so that the browser grants SharedArrayBuffer): every library built with
# -pthread, the certified start and the repair on the cores (navigator.hardwareConcurrency
# workers, started with the module: a worker started later needs the event loop, which a join
# on the page's thread would never give back). scripts/web builds it apart
# (build-web-objects/threads) into the same site; the page picks by crossOriginIsolated.
option(SURFCAST_WEB_THREADS "The web module on threads (needs a cross-origin isolated page)" OFF)
if(SURFCAST_WEB_THREADS)
  add_compile_options(-pthread)
  add_link_options(-pthread -sPTHREAD_POOL_SIZE=navigator.hardwareConcurrency)
endif()
