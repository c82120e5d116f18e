# Volume writers, read back with VTK's and OpenVDB's own readers.
if(TARGET fleet_io AND FLEET_HAVE_OPENVDB)
  fleet_add_test(test_volume_writer SOURCES test_volume_writer.cpp
    LIBS fleet_io fleet_io_vdb_objects fleet::data_gen VTK::IOXML VTK::IOImage OpenVDB::openvdb nlohmann_json::nlohmann_json)
endif()
# Volume readers: files from VTK's own writers, OpenVDB, hand-written NRRD and raw, and Fleet's
# writers read back; every bad input gives a fleet::error.
if(TARGET fleet_io AND FLEET_HAVE_OPENVDB AND FLEET_HAVE_VTK)
  fleet_add_test(test_volume_reader SOURCES test_volume_reader.cpp
    ${PROJECT_SOURCE_DIR}/tests/support/dicom_slice.cpp
    LIBS fleet_io fleet_io_vdb_objects fleet::data_gen VTK::IOXML VTK::IOImage VTK::IOLegacy OpenVDB::openvdb)
  target_include_directories(test_volume_reader PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  find_package(ZLIB REQUIRED)  # the test writes gzip streams
  # MetaImage and NRRD, read by Fleet, against vtkMetaImageReader and vtkNrrdReader on valid
  # files; headers outside the grammar refused.
  fleet_add_test(test_header_readers SOURCES test_header_readers.cpp
    LIBS fleet_io fleet_io_vdb_objects VTK::IOImage VTK::CommonDataModel ZLIB::ZLIB)
  # read_options::memory_limit through every reader, and headers that claim more than it.
  fleet_add_test(test_read_memory_limit SOURCES test_read_memory_limit.cpp
    ${PROJECT_SOURCE_DIR}/tests/support/dicom_slice.cpp
    LIBS fleet_io fleet_io_vdb_objects fleet::data_gen VTK::IOLegacy VTK::CommonDataModel)
  target_include_directories(test_read_memory_limit PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(test_read_memory_limit PRIVATE FLEET_FUZZ_DIR="${PROJECT_SOURCE_DIR}/fuzz")
  # Every fuzz input of the single-file readers through read_volume and the VTK filter.
  fleet_add_test(test_hostile_doors SOURCES test_hostile_doors.cpp
    LIBS fleet_io fleet_io_vdb_objects fleet::vtk fleet::data_gen fleet_test_support VTK::CommonDataModel)
  target_compile_definitions(test_hostile_doors PRIVATE FLEET_FUZZ_DIR="${PROJECT_SOURCE_DIR}/fuzz")
endif()
# Mesh writers, read back with VTK's readers (glTF with nlohmann-json and VTK's base64).
if(TARGET fleet_io AND FLEET_HAVE_VTK)
  fleet_add_test(test_mesh_writer SOURCES test_mesh_writer.cpp
    LIBS fleet_io fleet::data_gen VTK::IOCore VTK::IOXML VTK::IOLegacy VTK::IOGeometry VTK::IOPLY
    nlohmann_json::nlohmann_json)
endif()
# Series of volumes (src/io/series.h): .pvd, patterns, 4D NIfTI and raw series read back against
# VTK's writers and readers; bad series refused naming the step.
if(TARGET fleet_io AND FLEET_HAVE_OPENVDB AND FLEET_HAVE_VTK)
  fleet_add_test(test_series SOURCES test_series.cpp LIBS fleet_io fleet_io_vdb_objects VTK::IOXML VTK::IOImage)
endif()
