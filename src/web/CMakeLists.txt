# The page's WebAssembly module (scripts/web builds it with emcmake): the same
# core, CPU stage, certified float and CPU repair as the command, the GPU renderer on WebGL2
# (GLSL ES 3.00: shaders/target/es.glsl), and the gallery's scene files in its file system.
add_executable(surfcast_web web_module.cpp ${PROJECT_SOURCE_DIR}/src/app/scene_compile.cpp
  ${PROJECT_SOURCE_DIR}/src/app/gallery.cpp ${PROJECT_SOURCE_DIR}/src/app/viewer/orbit_camera.cpp)
# app/gallery.cpp's install layout (unused here: SURFCAST_ASSETS points it at the embedded files).
target_compile_definitions(surfcast_web PRIVATE SURFCAST_SHAREDIR_FROM_BIN="${SURFCAST_INSTALL_SHAREDIR_FROM_BIN}")
target_link_libraries(surfcast_web PRIVATE surfcast_render_gpu)
# The site: the folder a static host serves (scripts/web: build-web/), apart from the build's
# own files.
set(SURFCAST_WEB_SITE ${PROJECT_BINARY_DIR}/site CACHE PATH "The web page's folder (the modules, the page, thumbnails)")
target_include_directories(surfcast_web PRIVATE ${PROJECT_SOURCE_DIR}/src)
surfcast_warnings(surfcast_web)
# -sMINIFY_HTML=0 is not needed (no .html output); MODULARIZE: the page makes the module when it
# is ready; ALLOW_MEMORY_GROWTH: a 512² frame's buffers grow the heap past its start.
target_link_options(surfcast_web PRIVATE
  -sMIN_WEBGL_VERSION=2 -sMAX_WEBGL_VERSION=2 -sALLOW_MEMORY_GROWTH=1 -sMODULARIZE=1 -sEXPORT_NAME=createSurfcast
  -sEXPORTED_RUNTIME_METHODS=ccall,cwrap,UTF8ToString,HEAPU8 $<$<NOT:$<BOOL:${SURFCAST_WEB_THREADS}>>:-sENVIRONMENT=web>
  "--embed-file=${PROJECT_SOURCE_DIR}/assets/surfaces@/assets/surfaces")
if(SURFCAST_WEB_THREADS)
  # The workers load the module too (emscripten's surfcast-threads.worker.js).
  target_link_options(surfcast_web PRIVATE -sENVIRONMENT=web,worker)
  set_target_properties(surfcast_web PROPERTIES OUTPUT_NAME surfcast-threads RUNTIME_OUTPUT_DIRECTORY ${SURFCAST_WEB_SITE})
  return() # the page's files come with the one-thread build
endif()
set_target_properties(surfcast_web PROPERTIES OUTPUT_NAME surfcast RUNTIME_OUTPUT_DIRECTORY ${SURFCAST_WEB_SITE})
# The page's static files beside the module.
foreach(f index.html page.js page.css)
  configure_file(${PROJECT_SOURCE_DIR}/src/web/page/${f} ${SURFCAST_WEB_SITE}/${f} COPYONLY)
endforeach()
# The gallery's thumbnails: the viewer's (screenshots/gallery, scripts/screenshots makes them).
add_custom_command(TARGET surfcast_web POST_BUILD
  COMMAND ${CMAKE_COMMAND} -E copy_directory ${PROJECT_SOURCE_DIR}/screenshots/gallery ${SURFCAST_WEB_SITE}/thumbnails)
