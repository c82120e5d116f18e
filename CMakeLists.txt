cmake_minimum_required(VERSION 3.25)
project(fleet VERSION 0.1.0 LANGUAGES C CXX
  DESCRIPTION "Parallel Flying Edges isosurface extraction")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

include(GNUInstallDirs)
# Installed executables find the installed libraries next to them.
set(CMAKE_INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
include(CMakeDependentOption)
list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")

string(COMPARE EQUAL "${CMAKE_SOURCE_DIR}" "${PROJECT_SOURCE_DIR}" FLEET_TOP_LEVEL)
option(BUILD_SHARED_LIBS "Build Fleet's libraries (fleet::smp, fleet::core, ...) as shared libraries" ON)
option(FLEET_ENABLE_OPENMP "Build the OpenMP SMP backend (GCC's libgomp)" ON)
option(FLEET_ENABLE_TBB "Build the oneTBB SMP backend (libtbb-dev)" ON)
option(FLEET_ENABLE_VTK "Build the VTK filters (libvtk9-dev)" ON)
option(FLEET_ENABLE_RENDER "Build the external renderer and fleet-host (VTK rendering, GLFW)" ON)
option(FLEET_ENABLE_OPENVDB "Build the OpenVDB comparison (libopenvdb-dev)" ON)
option(FLEET_ENABLE_PYTHON "Build the Python wrapping of the VTK filters (python3-vtk9, python3-dev)" ON)
option(FLEET_ENABLE_NUMPY "Build the Python module for numpy arrays, fleet.marching_cubes and fleet.contour (pybind11-dev, python3-numpy)" ON)
option(FLEET_ENABLE_MPI "Build fleet-mpi, the MPI-distributed extraction (libopenmpi-dev, openmpi-bin)" ON)
option(FLEET_ENABLE_PARAVIEW "Build the ParaView plugin (paraview-dev, with --no-install-recommends)" ON)
option(FLEET_INSTALL "Generate Fleet's install rules (off when Fleet is a part of another project)" ON)
option(FLEET_BUILD_TESTS "Build the test suite" ${FLEET_TOP_LEVEL})
option(FLEET_BUILD_BENCHMARKS "Build the benchmarks" ${FLEET_TOP_LEVEL})
set(FLEET_SANITIZER "" CACHE STRING
  "Sanitizer build: '' | address (address+undefined) | thread | fuzzer (clang: libFuzzer targets)")
set_property(CACHE FLEET_SANITIZER PROPERTY STRINGS "" address thread fuzzer)

include(FleetDependencies)
include(FleetWarnings)

add_subdirectory(src)
add_subdirectory(data_gen)

if(FLEET_HAVE_RENDER)
  add_subdirectory(apps/fleet-host)
endif()
# The Python wrapping loads into an uninstrumented interpreter: not in the sanitizer builds.
set(FLEET_HAVE_PYTHON 0)
if(FLEET_ENABLE_PYTHON AND FLEET_HAVE_VTK AND NOT FLEET_SANITIZER)
  add_subdirectory(wrapping/python)
endif()

# The ParaView plugin: a project of its own over this build's core (cmake/FleetParaView.cmake).
set(FLEET_HAVE_PARAVIEW 0)
if(FLEET_PARAVIEW_DIR)
  include(FleetParaView)
endif()

if(FLEET_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
# The numpy module (python/), after the tests so that it can register its pytest run; like the
# VTK wrapping, not in the sanitizer builds.
if(FLEET_ENABLE_NUMPY AND NOT FLEET_SANITIZER)
  add_subdirectory(python)
endif()
if(FLEET_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
# Fuzz targets: replayed over their corpus by the test suite, fuzzed by scripts/fuzz.sh. Not in
# the TSan build: the replays parse files on one thread (the release, ASan and fuzz builds run
# them).
if((FLEET_BUILD_TESTS AND NOT FLEET_SANITIZER STREQUAL "thread") OR FLEET_SANITIZER STREQUAL "fuzzer")
  add_subdirectory(fuzz)
endif()

if(FLEET_INSTALL)
  include(FleetInstall)
endif()
