# The ParaView plugin (paraview/), built when ParaView's development files are found. ParaView
# brings its own VTK, whose targets cannot share this project with Debian's VTK, so the plugin is
# a project of its own, configured and built as a step of this build: it compiles the VTK layer
# against ParaView's VTK and takes the core from this build (the package written below), so the
# core is built once. `cmake --install` installs it with the rest.
#
# Sets FLEET_HAVE_PARAVIEW, FLEET_PARAVIEW_BUILD_DIR (the plugin project's build tree) and
# FLEET_PARAVIEW_PLUGIN (the plugin library there).
include(ExternalProject)

# The core as a package for the plugin project: fleet::smp, fleet::core and fleet::interactive
# from this build tree (no VTK: the plugin's VTK is ParaView's).
set(_fleet_core_pkg "${CMAKE_BINARY_DIR}/paraview-core")
export(TARGETS fleet_smp fleet_core fleet_interactive NAMESPACE fleet::
  FILE "${_fleet_core_pkg}/fleetCoreTargets.cmake")
file(WRITE "${_fleet_core_pkg}/fleetCoreConfig.cmake"
  "# Fleet's core layers from the build tree ${CMAKE_BINARY_DIR}, for the ParaView plugin.\n"
  "include(CMakeFindDependencyMacro)\n"
  "find_dependency(Threads)\n"
  "include(\"\${CMAKE_CURRENT_LIST_DIR}/fleetCoreTargets.cmake\")\n")

set(FLEET_PARAVIEW_BUILD_DIR "${CMAKE_BINARY_DIR}/paraview")
ExternalProject_Add(fleet_paraview
  SOURCE_DIR "${PROJECT_SOURCE_DIR}/paraview"
  BINARY_DIR "${FLEET_PARAVIEW_BUILD_DIR}"
  CMAKE_ARGS
    "-DParaView_DIR=${FLEET_PARAVIEW_DIR}"
    "-DfleetCore_DIR=${_fleet_core_pkg}"
    "-DCMAKE_BUILD_TYPE=${CMAKE_BUILD_TYPE}"
    "-DCMAKE_CXX_COMPILER=${CMAKE_CXX_COMPILER}"
    "-DCMAKE_C_COMPILER=${CMAKE_C_COMPILER}"
    "-DCMAKE_INSTALL_PREFIX=${CMAKE_INSTALL_PREFIX}"
  # The sub-build decides itself what is out of date (its sources are this tree's).
  BUILD_ALWAYS ON
  INSTALL_COMMAND ""
  DEPENDS fleet_smp fleet_core fleet_interactive
  USES_TERMINAL_BUILD ON)
set(FLEET_PARAVIEW_PLUGIN
  "${FLEET_PARAVIEW_BUILD_DIR}/${CMAKE_INSTALL_LIBDIR}/paraview-${FLEET_PARAVIEW_VERSION}/plugins/FleetFilters/FleetFilters.so")

install(CODE "
  execute_process(COMMAND \"${CMAKE_COMMAND}\" --install \"${FLEET_PARAVIEW_BUILD_DIR}\"
                          --prefix \"\${CMAKE_INSTALL_PREFIX}\" RESULT_VARIABLE fleet_pv_rc)
  if(NOT fleet_pv_rc EQUAL 0)
    message(FATAL_ERROR \"installing Fleet's ParaView plugin failed\")
  endif()")
set(FLEET_HAVE_PARAVIEW 1)
