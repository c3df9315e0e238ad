# cmake --install (DESTDIR works) and a Debian package (cpack -G DEB). The layout under the
# prefix: bin/surfcast, lib/surfcast/libsurfcast_oiio.so, lib/surfcast/compat/{surf,surfer,
# surf-alggeo,singularsurf_jupyter} (the commands Singular's plot(), surfer() and plot_jupyter()
# run, src/compat), share/surfcast/{assets,screenshots},
# share/doc/surfcast/{README.md,surfcast-help.txt,docs/{usage,errors,python}.md}. Shaders are embedded in the executable.
install(TARGETS surfcast RUNTIME DESTINATION ${SURFCAST_INSTALL_BINDIR})
install(TARGETS surfcast_oiio LIBRARY DESTINATION ${SURFCAST_INSTALL_PLUGINDIR})
install(PROGRAMS ${PROJECT_SOURCE_DIR}/src/compat/surf ${PROJECT_SOURCE_DIR}/src/compat/surfer
                 ${PROJECT_SOURCE_DIR}/src/compat/surf-alggeo ${PROJECT_SOURCE_DIR}/src/compat/singularsurf_jupyter
        DESTINATION ${SURFCAST_INSTALL_PLUGINDIR}/compat)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/assets DESTINATION ${SURFCAST_INSTALL_SHAREDIR})
# The viewer's gallery thumbnails.
install(DIRECTORY ${PROJECT_SOURCE_DIR}/screenshots/gallery DESTINATION ${SURFCAST_INSTALL_SHAREDIR}/screenshots)
install(FILES ${PROJECT_SOURCE_DIR}/README.md DESTINATION ${SURFCAST_INSTALL_DOCDIR})
# The user's documents the README links to, at the same relative paths.
install(FILES ${PROJECT_SOURCE_DIR}/docs/usage.md ${PROJECT_SOURCE_DIR}/docs/errors.md ${PROJECT_SOURCE_DIR}/docs/python.md
        DESTINATION ${SURFCAST_INSTALL_DOCDIR}/docs)

# The --help of surfcast and of every command, as one text file (the manual).
set(help_file ${PROJECT_BINARY_DIR}/surfcast-help.txt)
add_custom_command(
  OUTPUT ${help_file}
  COMMAND ${CMAKE_COMMAND} -DSURFCAST=$<TARGET_FILE:surfcast> -DOUTPUT=${help_file}
          -P ${PROJECT_SOURCE_DIR}/cmake/write_help.cmake
  DEPENDS surfcast ${PROJECT_SOURCE_DIR}/cmake/write_help.cmake
  COMMENT "Writing surfcast-help.txt"
  VERBATIM)
add_custom_target(surfcast_help ALL DEPENDS ${help_file})
install(FILES ${help_file} DESTINATION ${SURFCAST_INSTALL_DOCDIR})

set(CPACK_PACKAGE_NAME surfcast)
set(CPACK_PACKAGE_VENDOR "Surfcast")
set(CPACK_PACKAGE_CONTACT "Surfcast <surfcast@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "Ray-casting real algebraic surfaces with the frustum form")
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_GENERATOR DEB)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
# The libraries linked (libpng, libEGL, libGLdispatch, OpenImageIO for the plugin, ...) come from
# dpkg-shlibdeps; what is loaded at run time with dlopen or through glvnd it cannot see: Mesa's
# EGL vendor and drivers (llvmpipe where there is no GPU), and OSMesa for the fallback.
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
if(SURFCAST_WITH_GL)
  set(CPACK_DEBIAN_PACKAGE_DEPENDS "libegl-mesa0, libgl1-mesa-dri")
  if(SURFCAST_WITH_OSMESA)
    set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "libosmesa6")
  endif()
endif()
include(CPack)
