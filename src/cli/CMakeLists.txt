# The fleet command-line tool. One file per subcommand; main.cpp holds the table of them.

# The command-line pieces every Fleet program shares (options.h: CLI11 validators, the field and
# SMP options, the parse with Fleet's exit statuses), header-only, for fleet, fleet-mpi and
# fleet-host.
add_library(fleet_cli_options INTERFACE)
target_include_directories(fleet_cli_options INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fleet_cli_options INTERFACE CLI11::CLI11 fleet::interactive fleet::data_gen)

add_executable(fleet_cli
  main.cpp
  cmd_help.cpp
  cmd_version.cpp
  cmd_demo.cpp
)
# fleet gen, info and contour read and write volume files: fleet_io has them only with VTK and
# OpenVDB (main.cpp lists the commands by the same condition).
if(FLEET_HAVE_VTK AND FLEET_HAVE_OPENVDB)
  target_sources(fleet_cli PRIVATE cmd_gen.cpp cmd_info.cpp cmd_contour.cpp input_options.cpp
    label_maps.cpp cmd_slice.cpp
    contour_series.cpp info_series.cpp gen_series.cpp)
endif()
set_target_properties(fleet_cli PROPERTIES OUTPUT_NAME fleet)
# fleet demo generates its volume (fleet::data_gen) and writes PLY (fleet_io).
target_link_libraries(fleet_cli PRIVATE fleet_cli_options fleet::interactive fleet::data_gen fleet_io
  fleet_build_flags)
