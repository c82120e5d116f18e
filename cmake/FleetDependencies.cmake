# Finds Fleet's dependencies. A missing one stops configure with the Debian package that provides
# it, unless its FLEET_ENABLE_* option is turned off.

function(fleet_require found what package option)
  if(NOT ${found})
    message(FATAL_ERROR
      "Fleet: ${what} was not found. Install it with\n"
      "    sudo apt-get install ${package}\n"
      "or configure with -D${option}=OFF.")
  endif()
endfunction()

set(FLEET_HAVE_OPENMP 0)
if(FLEET_ENABLE_OPENMP)
  find_package(OpenMP COMPONENTS CXX)
  fleet_require(OpenMP_CXX_FOUND "OpenMP for C++" "libgomp1 (part of g++)" FLEET_ENABLE_OPENMP)
  set(FLEET_HAVE_OPENMP 1)
endif()

set(FLEET_HAVE_TBB 0)
if(FLEET_ENABLE_TBB)
  find_package(TBB CONFIG QUIET)
  fleet_require(TBB_FOUND "oneTBB" libtbb-dev FLEET_ENABLE_TBB)
  set(FLEET_HAVE_TBB 1)
endif()

set(FLEET_VTK_COMPONENTS
  CommonCore CommonDataModel CommonExecutionModel FiltersCore FiltersGeneral ImagingCore
  IOImage IOXML IOLegacy IOGeometry FiltersModeling RenderingCore)
set(FLEET_HAVE_VTK 0)
if(FLEET_ENABLE_VTK)
  find_package(VTK 9.1 QUIET COMPONENTS ${FLEET_VTK_COMPONENTS})
  fleet_require(VTK_FOUND "VTK 9.1" libvtk9-dev FLEET_ENABLE_VTK)
  set(FLEET_HAVE_VTK 1)
endif()

# The external renderer and fleet-host: VTK's OpenGL rendering, GLFW for the host's window and
# context, GLEW (which VTK itself uses) for the host's OpenGL entry points.
set(FLEET_HAVE_RENDER 0)
if(FLEET_ENABLE_RENDER AND FLEET_HAVE_VTK)
  find_package(VTK 9.1 QUIET COMPONENTS RenderingCore RenderingOpenGL2 IOImage IOXML)
  fleet_require(VTK_RenderingOpenGL2_FOUND "VTK's OpenGL rendering" libvtk9-dev FLEET_ENABLE_RENDER)
  find_package(glfw3 3.3 CONFIG QUIET)
  fleet_require(glfw3_FOUND "GLFW 3" libglfw3-dev FLEET_ENABLE_RENDER)
  find_package(GLEW QUIET)
  fleet_require(GLEW_FOUND "GLEW" libglew-dev FLEET_ENABLE_RENDER)
  find_package(OpenGL QUIET COMPONENTS OpenGL)
  fleet_require(OpenGL_OpenGL_FOUND "OpenGL (libglvnd)" libgl-dev FLEET_ENABLE_RENDER)
  set(FLEET_HAVE_RENDER 1)
endif()

set(FLEET_HAVE_OPENVDB 0)
if(FLEET_ENABLE_OPENVDB)
  list(APPEND CMAKE_MODULE_PATH "/usr/lib/x86_64-linux-gnu/cmake/OpenVDB" "/usr/lib/cmake/OpenVDB")
  find_package(OpenVDB QUIET)
  fleet_require(OpenVDB_FOUND "OpenVDB" "libopenvdb-dev libboost-iostreams-dev" FLEET_ENABLE_OPENVDB)
  set(FLEET_HAVE_OPENVDB 1)
endif()

# MPI (OpenMPI from Debian) for fleet-mpi, the distributed extraction. Not in the sanitizer
# builds: OpenMPI's own allocations and threads are not instrumented.
set(FLEET_HAVE_MPI 0)
if(FLEET_ENABLE_MPI AND FLEET_HAVE_VTK AND FLEET_HAVE_OPENVDB AND NOT FLEET_SANITIZER)
  find_package(MPI QUIET COMPONENTS CXX)
  fleet_require(MPI_CXX_FOUND "MPI (OpenMPI)" "libopenmpi-dev openmpi-bin" FLEET_ENABLE_MPI)
  # The MPI tests write a .pvti with VTK's parallel XML writer.
  find_package(VTK 9.1 QUIET COMPONENTS IOParallelXML)
  set(FLEET_HAVE_MPI 1)
endif()

# ParaView's development files for the plugin (paraview/). Only located here, never loaded: its
# VTK would clash with Debian's in this project (cmake/FleetParaView.cmake builds the plugin as
# a project of its own). Not in the sanitizer builds: the plugin loads into an uninstrumented
# ParaView.
set(FLEET_PARAVIEW_DIR "")
if(FLEET_ENABLE_PARAVIEW AND NOT FLEET_SANITIZER)
  find_path(FLEET_PARAVIEW_CONFIG_DIR paraview-config.cmake
    PATH_SUFFIXES lib/${CMAKE_LIBRARY_ARCHITECTURE}/cmake/paraview-5.11 lib/cmake/paraview-5.11
    HINTS "${ParaView_DIR}"
    DOC "The folder of ParaView 5.11's paraview-config.cmake")
  if(FLEET_PARAVIEW_CONFIG_DIR)
    set(FLEET_PARAVIEW_DIR "${FLEET_PARAVIEW_CONFIG_DIR}")
    set(FLEET_PARAVIEW_VERSION 5.11)
  endif()
  fleet_require(FLEET_PARAVIEW_DIR "ParaView 5.11's development files"
    "--no-install-recommends paraview-dev" FLEET_ENABLE_PARAVIEW)
endif()

if(FLEET_BUILD_TESTS)
  find_package(GTest QUIET)
  fleet_require(GTest_FOUND "GoogleTest" "googletest libgtest-dev" FLEET_BUILD_TESTS)
endif()
if(FLEET_BUILD_BENCHMARKS)
  find_package(benchmark QUIET)
  fleet_require(benchmark_FOUND "Google Benchmark" libbenchmark-dev FLEET_BUILD_BENCHMARKS)
endif()

# Header-only libraries for what libraries do: JSON (the raw sidecar, glTF) and command lines
# (every Fleet program parses its arguments with CLI11). Both are required.
find_package(nlohmann_json 3 CONFIG QUIET)
if(NOT nlohmann_json_FOUND)
  message(FATAL_ERROR "Fleet: nlohmann-json was not found. Install it with\n    sudo apt-get install nlohmann-json3-dev")
endif()
find_package(CLI11 2 CONFIG QUIET)
if(NOT CLI11_FOUND)
  message(FATAL_ERROR "Fleet: CLI11 was not found. Install it with\n    sudo apt-get install libcli11-dev")
endif()
