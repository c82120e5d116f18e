# fleet-mpi: the extraction over MPI ranks (OpenMPI). fleet_mpi holds the collective run, so that
# the MPI tests drive the same code as the executable.
add_library(fleet_mpi STATIC mpi_run.cpp)
target_include_directories(fleet_mpi PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(fleet_mpi PUBLIC fleet::distributed fleet::data_gen fleet_io MPI::MPI_CXX
  PRIVATE fleet_build_flags)
if(COMMAND fleet_give_vdb_io)
  fleet_give_vdb_io(fleet_mpi)
endif()

add_executable(fleet_mpi_cli main.cpp ${PROJECT_SOURCE_DIR}/src/cli/input_options.cpp)
set_target_properties(fleet_mpi_cli PROPERTIES OUTPUT_NAME fleet-mpi)
target_link_libraries(fleet_mpi_cli PRIVATE fleet_mpi fleet_cli_options nlohmann_json::nlohmann_json fleet_build_flags)
