# Python wrapping of Fleet's VTK classes (vtkFleetFlyingEdges3D, vtkFleetFlyingEdges2D,
# vtkFleetLowResInteraction) for the VTK that Debian's python3-vtk9 is built from, with VTK's own
# wrapping tools (vtk_module_wrap_python): `from fleet import vtkFleetFlyingEdges2D`. In the build
# tree the package folder is ${CMAKE_BINARY_DIR}/python/fleet (put ${CMAKE_BINARY_DIR}/python on
# PYTHONPATH); cmake --install puts it into <prefix>/${FLEET_PYTHON_INSTALL_DIR}, which Debian's
# /usr/bin/python3 searches for the prefix /usr (add it to PYTHONPATH for another prefix).
#
# It must be the Python that python3-vtk9 is built for (Debian's /usr/bin/python3), not another
# interpreter first on PATH: its vtkmodules package is only on that one's path.
set(FLEET_PYTHON_EXECUTABLE "/usr/bin/python3" CACHE FILEPATH
  "The Python whose vtkmodules (python3-vtk9) the wrapping is built for")
set(Python3_EXECUTABLE "${FLEET_PYTHON_EXECUTABLE}")
# GLOBAL: VTK's imported targets were made at the top level (cmake/FleetDependencies.cmake), and
# the link interface of VTK::Python (Python3::Module) is resolved there.
find_package(Python3 QUIET COMPONENTS Interpreter Development.Module GLOBAL)
fleet_require(Python3_Development.Module_FOUND "Python 3 headers" python3-dev FLEET_ENABLE_PYTHON)
find_package(VTK 9.1 QUIET COMPONENTS WrappingPythonCore Python)
fleet_require(VTK_FOUND "VTK's Python wrapping tools" python3-vtk9 FLEET_ENABLE_PYTHON)
execute_process(COMMAND "${Python3_EXECUTABLE}" -c "import vtkmodules.vtkFiltersCore"
  RESULT_VARIABLE fleet_vtk_python_rc OUTPUT_QUIET ERROR_QUIET)
if(NOT fleet_vtk_python_rc EQUAL 0)
  set(fleet_vtk_python_found FALSE)
else()
  set(fleet_vtk_python_found TRUE)
endif()
fleet_require(fleet_vtk_python_found "VTK for ${Python3_EXECUTABLE} (vtkmodules)" python3-vtk9
  FLEET_ENABLE_PYTHON)

# The folder of the whole package fleet, shared with the numpy module (python/CMakeLists.txt),
# relative to the prefix: Debian's Python looks in <prefix>/lib/python3/dist-packages, whatever
# its minor version and the multiarch library folder.
set(FLEET_PYTHON_INSTALL_DIR "lib/python3/dist-packages" CACHE PATH
  "Where cmake --install puts the package fleet (relative to the prefix)")

vtk_module_scan(
  MODULE_FILES "${CMAKE_CURRENT_SOURCE_DIR}/module/vtk.module"
  REQUEST_MODULES Fleet::vtkFleetFilters
  PROVIDES_MODULES fleet_python_modules
  WANT_BY_DEFAULT ON
  ENABLE_TESTS OFF)
vtk_module_build(
  MODULES ${fleet_python_modules}
  INSTALL_HEADERS OFF
  PACKAGE FleetPython
  LIBRARY_DESTINATION "${CMAKE_INSTALL_LIBDIR}")
vtk_module_wrap_python(
  MODULES ${fleet_python_modules}
  TARGET Fleet::vtkFleetPython
  PYTHON_PACKAGE fleet
  MODULE_DESTINATION "${FLEET_PYTHON_INSTALL_DIR}"
  LIBRARY_DESTINATION "${CMAKE_INSTALL_LIBDIR}"
  BUILD_STATIC OFF
  INSTALL_HEADERS OFF)
# MODULE_DESTINATION gives the installed place (and the module's install rpath to the libraries);
# in the build tree the module joins the numpy module's package folder instead.
set(fleet_vtk_python_module vtkFleetFiltersPython)
set_property(TARGET ${fleet_vtk_python_module} PROPERTY
  LIBRARY_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/python/fleet")
foreach(config IN LISTS CMAKE_CONFIGURATION_TYPES)
  string(TOUPPER "${config}" config)
  set_property(TARGET ${fleet_vtk_python_module} PROPERTY
    "LIBRARY_OUTPUT_DIRECTORY_${config}" "${CMAKE_BINARY_DIR}/python/fleet")
endforeach()
# The package's __init__ and version, also where the numpy module is not built.
install(FILES ${PROJECT_SOURCE_DIR}/python/fleet/__init__.py "${CMAKE_BINARY_DIR}/python/fleet/_version.py"
  DESTINATION "${FLEET_PYTHON_INSTALL_DIR}/fleet" COMPONENT python)
# The package's __init__ is the numpy module's (python/fleet): it imports without VTK and loads
# these classes when asked for them.
configure_file(${PROJECT_SOURCE_DIR}/python/fleet/__init__.py "${CMAKE_BINARY_DIR}/python/fleet/__init__.py"
  COPYONLY)
configure_file(${PROJECT_SOURCE_DIR}/python/fleet/_version.py.in "${CMAKE_BINARY_DIR}/python/fleet/_version.py"
  @ONLY)
set(FLEET_PYTHON_PATH "${CMAKE_BINARY_DIR}/python" PARENT_SCOPE)
set(FLEET_HAVE_PYTHON 1 PARENT_SCOPE)
