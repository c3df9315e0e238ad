# The page's WebAssembly module (scripts/web builds it with emcmake into build-web/): the same
# core, CPU stage, certified float and CPU repair as the command, the GPU renderer on WebGL2
# (GLSL ES 3.00: shaders/target/es.glsl), and the gallery's scene files in its file system.
add_executable(surfcast_web web_module.cpp web_gallery.cpp ${PROJECT_SOURCE_DIR}/src/app/scene_compile.cpp
  ${PROJECT_SOURCE_DIR}/src/app/viewer/orbit_camera.cpp)
target_link_libraries(surfcast_web PRIVATE surfcast_render_gpu)
target_include_directories(surfcast_web PRIVATE ${PROJECT_SOURCE_DIR}/src)
surfcast_warnings(surfcast_web)
# -sMINIFY_HTML=0 is not needed (no .html output); MODULARIZE: the page makes the module when it
# is ready; ALLOW_MEMORY_GROWTH: a 512² frame's buffers grow the heap past its start.
target_link_options(surfcast_web PRIVATE
  -sMIN_WEBGL_VERSION=2 -sMAX_WEBGL_VERSION=2 -sALLOW_MEMORY_GROWTH=1 -sMODULARIZE=1 -sEXPORT_NAME=createSurfcast
  -sEXPORTED_RUNTIME_METHODS=ccall,cwrap,UTF8ToString,HEAPU8 -sENVIRONMENT=web
  "--embed-file=${PROJECT_SOURCE_DIR}/assets/surfaces@/gallery")
set_target_properties(surfcast_web PROPERTIES OUTPUT_NAME surfcast RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
# The page's static files beside the module.
foreach(f index.html page.js page.css)
  configure_file(${PROJECT_SOURCE_DIR}/src/web/page/${f} ${PROJECT_BINARY_DIR}/${f} COPYONLY)
endforeach()
# The gallery's thumbnails: the viewer's (screenshots/gallery, scripts/screenshots makes them).
add_custom_command(TARGET surfcast_web POST_BUILD
  COMMAND ${CMAKE_COMMAND} -E copy_directory ${PROJECT_SOURCE_DIR}/screenshots/gallery ${PROJECT_BINARY_DIR}/thumbnails)
