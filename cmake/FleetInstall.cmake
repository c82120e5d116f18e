# Installs the layers (fleet::smp, fleet::core, fleet::interactive, fleet::distributed) and
# fleet::vtk when built, with an exported CMake config package: find_package(fleet) in another
# project provides the targets and finds their dependencies through find_dependency().
include(CMakePackageConfigHelpers)

set(FLEET_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/fleet)
set(_fleet_export_targets fleet_smp fleet_core fleet_interactive fleet_distributed)
if(TARGET fleet_vtk)
  list(APPEND _fleet_export_targets fleet_vtk)
endif()

install(TARGETS ${_fleet_export_targets} EXPORT fleetTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY include/fleet DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
if(TARGET fleet_cli)
  install(TARGETS fleet_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  install(TARGETS fleet_cli_commands LIBRARY DESTINATION ${FLEET_COMMAND_MODULE_INSTALL_DIR})
  if(TARGET fleet_io_vtk)
    install(TARGETS fleet_io_vtk LIBRARY DESTINATION ${FLEET_COMMAND_MODULE_INSTALL_DIR})
  endif()
  if(TARGET fleet_io_vdb)
    install(TARGETS fleet_io_vdb LIBRARY DESTINATION ${FLEET_COMMAND_MODULE_INSTALL_DIR})
  endif()
endif()
install(EXPORT fleetTargets NAMESPACE fleet:: DESTINATION ${FLEET_INSTALL_CMAKEDIR})

configure_package_config_file(cmake/fleetConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/fleetConfig.cmake
  INSTALL_DESTINATION ${FLEET_INSTALL_CMAKEDIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/fleetConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/fleetConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/fleetConfigVersion.cmake
  DESTINATION ${FLEET_INSTALL_CMAKEDIR})
