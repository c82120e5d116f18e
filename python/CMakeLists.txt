# fleet._fleet, the Python module for numpy arrays (pybind11 from pybind11-dev), on the core and
# the interactive layer, not on VTK: `import fleet` then gives fleet.marching_cubes and
# fleet.contour. The package folder is ${CMAKE_BINARY_DIR}/python/fleet, shared with the VTK
# wrapping (wrapping/python), whose classes `import fleet` adds where they were built.
# pip builds this folder alone through setup.py (static libraries, FLEET_PYTHON_MODULE_DIR set).
set(FLEET_PYTHON_EXECUTABLE "/usr/bin/python3" CACHE FILEPATH
  "The Python whose vtkmodules (python3-vtk9) the wrapping is built for")
set(Python3_EXECUTABLE "${FLEET_PYTHON_EXECUTABLE}")
find_package(Python3 QUIET COMPONENTS Interpreter Development.Module)
fleet_require(Python3_Development.Module_FOUND "Python 3 headers" python3-dev FLEET_ENABLE_NUMPY)
find_package(pybind11 2.6 CONFIG QUIET)
fleet_require(pybind11_FOUND "pybind11" pybind11-dev FLEET_ENABLE_NUMPY)
execute_process(COMMAND "${Python3_EXECUTABLE}" -c "import numpy"
  RESULT_VARIABLE fleet_numpy_rc OUTPUT_QUIET ERROR_QUIET)
if(fleet_numpy_rc EQUAL 0)
  set(fleet_numpy_found TRUE)
else()
  set(fleet_numpy_found FALSE)
endif()
fleet_require(fleet_numpy_found "numpy for ${Python3_EXECUTABLE}" python3-numpy FLEET_ENABLE_NUMPY)

set(FLEET_PYTHON_MODULE_DIR "${CMAKE_BINARY_DIR}/python/fleet" CACHE PATH
  "Where the build puts the package fleet (the module and its Python files)")
# As the VTK wrapping's (wrapping/python): Debian's Python looks in <prefix>/lib/python3/dist-packages.
set(FLEET_PYTHON_INSTALL_DIR "lib/python3/dist-packages" CACHE PATH
  "Where cmake --install puts the package fleet (relative to the prefix)")

pybind11_add_module(fleet_numpy MODULE src/module.cpp src/extract.cpp src/labels.cpp
  src/cut_and_pick.cpp)
set_target_properties(fleet_numpy PROPERTIES
  OUTPUT_NAME _fleet
  LIBRARY_OUTPUT_DIRECTORY "${FLEET_PYTHON_MODULE_DIR}"
  CXX_VISIBILITY_PRESET hidden)
target_link_libraries(fleet_numpy PRIVATE fleet::core fleet::interactive fleet_build_flags)
# pybind11's headers trip the house's strict warnings; they are a system library here.
target_include_directories(fleet_numpy SYSTEM PRIVATE ${pybind11_INCLUDE_DIRS})
# Installed next to the libraries it links, when they are shared.
file(RELATIVE_PATH fleet_module_to_lib "/${FLEET_PYTHON_INSTALL_DIR}/fleet" "/${CMAKE_INSTALL_LIBDIR}")
set_target_properties(fleet_numpy PROPERTIES INSTALL_RPATH "$ORIGIN/${fleet_module_to_lib}")

# The package's Python files, copied next to the module at build time.
set(fleet_python_files fleet/_api.py fleet/_mesh.py)
set(fleet_python_outputs "${FLEET_PYTHON_MODULE_DIR}/__init__.py")
configure_file(fleet/__init__.py "${FLEET_PYTHON_MODULE_DIR}/__init__.py" COPYONLY)
configure_file(fleet/_version.py.in "${FLEET_PYTHON_MODULE_DIR}/_version.py" @ONLY)
foreach(f IN LISTS fleet_python_files)
  get_filename_component(name ${f} NAME)
  add_custom_command(OUTPUT "${FLEET_PYTHON_MODULE_DIR}/${name}"
    COMMAND ${CMAKE_COMMAND} -E copy "${CMAKE_CURRENT_SOURCE_DIR}/${f}" "${FLEET_PYTHON_MODULE_DIR}/${name}"
    DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/${f}" VERBATIM)
  list(APPEND fleet_python_outputs "${FLEET_PYTHON_MODULE_DIR}/${name}")
endforeach()
add_custom_target(fleet_numpy_files ALL DEPENDS ${fleet_python_outputs})
add_dependencies(fleet_numpy fleet_numpy_files)

install(TARGETS fleet_numpy LIBRARY DESTINATION "${FLEET_PYTHON_INSTALL_DIR}/fleet")
install(FILES fleet/__init__.py ${fleet_python_files} "${FLEET_PYTHON_MODULE_DIR}/_version.py"
  DESTINATION "${FLEET_PYTHON_INSTALL_DIR}/fleet")

# pytest over tests/python_numpy against scikit-image and VTK (skipped where either is missing).
if(FLEET_BUILD_TESTS)
  add_test(NAME python.numpy
    COMMAND ${FLEET_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider
            ${PROJECT_SOURCE_DIR}/tests/python_numpy)
  set_tests_properties(python.numpy PROPERTIES
    ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python"
    TIMEOUT 600)
endif()
