# The fleet command-line tool. One file per subcommand; main.cpp holds the table of them.

# The command-line pieces every Fleet program shares (options.h: CLI11 validators, the field and
# SMP options, the parse with Fleet's exit statuses), header-only, for fleet, fleet-mpi and
# fleet-host.
add_library(fleet_cli_options INTERFACE)
target_include_directories(fleet_cli_options INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fleet_cli_options INTERFACE CLI11::CLI11 fleet::interactive fleet::data_gen)

# The subcommands, in a module the fleet executable loads only for a command that needs it
# (command_module.h): loading VTK takes tens of milliseconds that `fleet --version` does not pay.
add_library(fleet_cli_commands MODULE
  command_module.cpp
  cmd_help.cpp
  cmd_version.cpp
  cmd_demo.cpp
  print_version.cpp
)
# fleet gen, info and contour read and write volume files: fleet_io has them only with VTK and
# OpenVDB (command_module.cpp lists the commands by the same condition).
if(FLEET_HAVE_VTK AND FLEET_HAVE_OPENVDB)
  target_sources(fleet_cli_commands PRIVATE cmd_gen.cpp cmd_info.cpp cmd_contour.cpp
    input_options.cpp label_maps.cpp cmd_slice.cpp
    contour_series.cpp info_series.cpp gen_series.cpp)
endif()
# Beside the executable in the build tree, where the launcher looks first.
set_target_properties(fleet_cli_commands PROPERTIES OUTPUT_NAME fleet_commands PREFIX ""
  LIBRARY_OUTPUT_DIRECTORY ${FLEET_COMMAND_MODULE_BUILD_DIR}
  INSTALL_RPATH "$ORIGIN/..")
# fleet demo generates its volume (fleet::data_gen) and writes PLY. fleet_io_base, not fleet_io:
# the formats read and written through VTK come from the module fleet_io_vtk.so, loaded for a
# file that needs them (src/io/vtk_module.h).
target_link_libraries(fleet_cli_commands PRIVATE fleet_cli_options fleet::interactive
  fleet::data_gen fleet_io_base fleet_build_flags)

# The fleet executable: the version in place, the rest through the module. It links the core and
# the SMP layer only.
file(RELATIVE_PATH fleet_command_module_dir ${CMAKE_INSTALL_FULL_BINDIR}
  ${CMAKE_INSTALL_PREFIX}/${FLEET_COMMAND_MODULE_INSTALL_DIR})
add_executable(fleet_cli launcher.cpp print_version.cpp)
set_target_properties(fleet_cli PROPERTIES OUTPUT_NAME fleet)
target_compile_definitions(fleet_cli PRIVATE
  FLEET_COMMAND_MODULE_DIR="${fleet_command_module_dir}")
target_link_libraries(fleet_cli PRIVATE fleet::core fleet::smp ${CMAKE_DL_LIBS} fleet_build_flags)
# Building fleet builds what it loads.
add_dependencies(fleet_cli fleet_cli_commands)
foreach(module IN ITEMS fleet_io_vdb fleet_io_vtk)
  if(TARGET ${module})
    add_dependencies(fleet_cli ${module})
  endif()
endforeach()
