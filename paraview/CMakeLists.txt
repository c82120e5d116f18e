# Fleet's ParaView plugin: Fleet's VTK filters in ParaView's Filters menu.
#
# A project of its own, because ParaView brings its own VTK (9.2 in Debian's ParaView 5.11)
# whose targets share their names with Debian's VTK 9.1 that the rest of Fleet builds against:
# the two cannot meet in one CMake project. What it builds is the VTK layer (src/vtk, the same
# sources as fleet::vtk) against ParaView's VTK, and the plugin around it; the core comes from
#  - Fleet's own build, when fleetCore_DIR names its build tree's core package (the top-level
#    build passes it: cmake/FleetParaView.cmake), so that the core is built once; or
#  - these sources, when there is no such package: `cmake -S paraview -B build/paraview` with
#    ParaView's development files alone (paraview-dev) builds the core too, with no Debian VTK.
cmake_minimum_required(VERSION 3.25)
project(FleetParaView VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
include(GNUInstallDirs)
get_filename_component(FLEET_SOURCE_ROOT "${CMAKE_CURRENT_SOURCE_DIR}/.." ABSOLUTE)

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(FleetParaViewPackageGaps)
include(FleetParaViewPython)
find_path(FLEET_PARAVIEW_CONFIG_DIR paraview-config.cmake
  PATH_SUFFIXES lib/${CMAKE_LIBRARY_ARCHITECTURE}/cmake/paraview-5.11 lib/cmake/paraview-5.11
  HINTS "${ParaView_DIR}")
if(FLEET_PARAVIEW_CONFIG_DIR)
  fleet_paraview_fill_package_gaps("${FLEET_PARAVIEW_CONFIG_DIR}")
  set(ParaView_DIR "${FLEET_PARAVIEW_CONFIG_DIR}" CACHE PATH "ParaView's CMake package" FORCE)
endif()
find_package(ParaView 5.11 QUIET COMPONENTS RemotingCore RemotingServerManager)
if(NOT ParaView_FOUND)
  message(FATAL_ERROR "Fleet's ParaView plugin: ParaView's development files were not found. "
    "Install them with\n    sudo apt-get install --no-install-recommends paraview-dev\n"
    "(never python3-paraview: it removes python3-vtk9 and libvtk9-dev), or set ParaView_DIR.")
endif()
message(STATUS "Fleet's ParaView plugin: ParaView ${ParaView_VERSION} (its VTK ${VTK_VERSION})")
fleet_paraview_python(FLEET_PARAVIEW_PYTHON)
fleet_paraview_use_unpacked_hierarchies("${FLEET_PARAVIEW_PYTHON}")

find_package(fleetCore CONFIG QUIET)
if(fleetCore_FOUND)
  message(STATUS "Fleet's ParaView plugin: the core from ${fleetCore_DIR}")
else()
  # The core from source, static (inside the plugin's module library), with no adapter: none of
  # Debian's VTK, OpenVDB, Python or MPI is looked for.
  message(STATUS "Fleet's ParaView plugin: no fleetCore package; building the core from ${FLEET_SOURCE_ROOT}")
  foreach(option FLEET_ENABLE_VTK FLEET_ENABLE_RENDER FLEET_ENABLE_OPENVDB FLEET_ENABLE_PYTHON
                 FLEET_ENABLE_NUMPY FLEET_ENABLE_MPI FLEET_ENABLE_PARAVIEW FLEET_BUILD_TESTS
                 FLEET_BUILD_BENCHMARKS FLEET_INSTALL BUILD_SHARED_LIBS)
    set(${option} OFF CACHE BOOL "" FORCE)
  endforeach()
  add_subdirectory("${FLEET_SOURCE_ROOT}" fleet EXCLUDE_FROM_ALL)
endif()

# Installed as ParaView's own plugins are: <prefix>/lib/paraview-5.11/plugins/FleetFilters/.
# The module's library goes to <prefix>/lib, beside Fleet's core libraries.
set(CMAKE_INSTALL_RPATH "$ORIGIN:$ORIGIN/../../..")

# ParaView loads plugins as shared libraries (the core above may be static).
set(BUILD_SHARED_LIBS ON)
paraview_plugin_scan(
  PLUGIN_FILES "${CMAKE_CURRENT_SOURCE_DIR}/plugin/paraview.plugin"
  PROVIDES_PLUGINS fleet_plugins
  ENABLE_BY_DEFAULT ON)
paraview_plugin_build(
  PLUGINS ${fleet_plugins}
  RUNTIME_DESTINATION "${CMAKE_INSTALL_BINDIR}"
  LIBRARY_DESTINATION "${CMAKE_INSTALL_LIBDIR}"
  LIBRARY_SUBDIRECTORY "paraview-${ParaView_VERSION_MAJOR}.${ParaView_VERSION_MINOR}/plugins"
  PLUGINS_FILE_NAME "fleet.paraview.plugins.xml"
  # A plugin, not a library to build against: no headers.
  INSTALL_HEADERS OFF
  AUTOLOAD ${fleet_plugins})
