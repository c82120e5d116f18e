# fleet_io: mesh and volume files for the fleet command. Mesh writing needs the core only, but
# for .vtp and .vtk (VTK's writers); volume reading and writing use VTK's and OpenVDB's own I/O.
add_library(fleet_io STATIC mesh_writer.cpp)
target_include_directories(fleet_io PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(fleet_io PUBLIC fleet::core PRIVATE fleet_build_flags)
if(FLEET_HAVE_VTK AND FLEET_HAVE_OPENVDB)
  # Volume readers (fleet info, fleet contour) and writers (fleet gen); the VTK mesh formats.
  target_sources(fleet_io PRIVATE volume_writer.cpp volume_reader.cpp vdb_check.cpp)
  # zlib: the NIfTI header check reads .nii.gz headers itself.
  find_package(ZLIB REQUIRED)
  target_link_libraries(fleet_io PRIVATE fleet::vtk VTK::IOXML VTK::IOImage VTK::IOLegacy
    VTK::CommonDataModel VTK::DICOMParser OpenVDB::openvdb ZLIB::ZLIB)
  target_compile_definitions(fleet_io PUBLIC FLEET_HAVE_VOLUME_WRITERS=1 FLEET_HAVE_VOLUME_READERS=1)
endif()
if(FLEET_HAVE_VTK)
  target_sources(fleet_io PRIVATE mesh_writer_vtk.cpp)
  target_link_libraries(fleet_io PRIVATE VTK::IOXML VTK::IOLegacy VTK::CommonDataModel)
  target_compile_definitions(fleet_io PRIVATE FLEET_HAVE_VTK_MESH_WRITERS=1)
endif()
