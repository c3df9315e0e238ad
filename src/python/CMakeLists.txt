# surfcast._surfcast, the Python package's C++ module, and the package around it: the wheel's
# surfcast/ holds __init__.py, _errors.py, the module and the gallery's scene files (found
# through SURFCAST_ASSETS, which __init__.py sets to its assets/).
find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 CONFIG REQUIRED)
pybind11_add_module(_surfcast MODULE module.cpp)
target_link_libraries(_surfcast PRIVATE surfcast_app)
surfcast_warnings(_surfcast)
# In the build tree the module lands beside the package's Python files, so that
# PYTHONPATH=build/python works without an install (tests).
set(package ${PROJECT_BINARY_DIR}/python/surfcast)
set_target_properties(_surfcast PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${package})
foreach(f __init__.py _errors.py)
  configure_file(${CMAKE_CURRENT_SOURCE_DIR}/surfcast/${f} ${package}/${f} COPYONLY)
endforeach()
install(TARGETS _surfcast LIBRARY DESTINATION surfcast)
install(FILES surfcast/__init__.py surfcast/_errors.py DESTINATION surfcast)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/assets/surfaces DESTINATION surfcast/assets)
