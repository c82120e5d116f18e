# fleet_io: mesh and volume files for the fleet command. Mesh writing needs the core only;
# volume writing (fleet gen) uses VTK's and OpenVDB's own writers.
add_library(fleet_io STATIC mesh_writer.cpp)
target_include_directories(fleet_io PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(fleet_io PUBLIC fleet::core PRIVATE fleet_build_flags)
if(FLEET_HAVE_VTK AND FLEET_HAVE_OPENVDB)
  target_sources(fleet_io PRIVATE volume_writer.cpp)
  target_link_libraries(fleet_io PRIVATE VTK::IOXML VTK::IOImage VTK::CommonDataModel
    OpenVDB::openvdb)
  target_compile_definitions(fleet_io PUBLIC FLEET_HAVE_VOLUME_WRITERS=1)
endif()
