# fleet_io: mesh and volume files for the fleet command. On the core only.
add_library(fleet_io STATIC mesh_writer.cpp)
target_include_directories(fleet_io PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(fleet_io PUBLIC fleet::core PRIVATE fleet_build_flags)
