# Volume writers, read back with VTK's and OpenVDB's own readers.
if(TARGET fleet_io AND FLEET_HAVE_OPENVDB)
  fleet_add_test(test_volume_writer SOURCES test_volume_writer.cpp
    LIBS fleet_io fleet::data_gen VTK::IOXML VTK::IOImage OpenVDB::openvdb)
endif()
