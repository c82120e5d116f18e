# Volume writers, read back with VTK's and OpenVDB's own readers.
if(TARGET fleet_io AND FLEET_HAVE_OPENVDB)
  fleet_add_test(test_volume_writer SOURCES test_volume_writer.cpp
    LIBS fleet_io fleet::data_gen VTK::IOXML VTK::IOImage OpenVDB::openvdb nlohmann_json::nlohmann_json)
endif()
# Volume readers: files from VTK's own writers, OpenVDB, hand-written NRRD and raw, and Fleet's
# writers read back; every bad input gives a fleet::error.
if(TARGET fleet_io AND FLEET_HAVE_OPENVDB AND FLEET_HAVE_VTK)
  fleet_add_test(test_volume_reader SOURCES test_volume_reader.cpp
    ${PROJECT_SOURCE_DIR}/tests/support/dicom_slice.cpp
    LIBS fleet_io fleet::data_gen VTK::IOXML VTK::IOImage VTK::IOLegacy OpenVDB::openvdb)
  target_include_directories(test_volume_reader PRIVATE ${PROJECT_SOURCE_DIR}/tests)
endif()
# Mesh writers, read back with VTK's readers (glTF with nlohmann-json and VTK's base64).
if(TARGET fleet_io AND FLEET_HAVE_VTK)
  fleet_add_test(test_mesh_writer SOURCES test_mesh_writer.cpp
    LIBS fleet_io fleet::data_gen VTK::IOCore VTK::IOXML VTK::IOLegacy VTK::IOGeometry VTK::IOPLY
    nlohmann_json::nlohmann_json)
endif()
