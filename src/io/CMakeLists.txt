# fleet_io: mesh and volume files for the fleet command. Mesh writing needs the core only, but
# for .vtp, .vtk and .gltf (VTK's writers, VTK's base64); volume reading and writing use VTK's and
# OpenVDB's own I/O. JSON (the raw sidecar, glTF) is nlohmann-json's.
add_library(fleet_io STATIC mesh_writer.cpp)
# Consumers include the I/O headers as "io/volume_reader.h" and so on, and reach nothing else of
# src/: their include root holds one entry, io -> this folder.
set(fleet_io_include ${CMAKE_CURRENT_BINARY_DIR}/include)
file(MAKE_DIRECTORY ${fleet_io_include})
file(CREATE_LINK ${CMAKE_CURRENT_SOURCE_DIR} ${fleet_io_include}/io SYMBOLIC)
# Privately, src/: the core's internals the readers use (core/memory_limit.h, core/value_range.h,
# core/scalar_dispatch.h) and the VTK adapter's (vtk/image_view.h, vtk/vtk_types.h).
target_include_directories(fleet_io PUBLIC $<BUILD_INTERFACE:${fleet_io_include}>
  PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(fleet_io PUBLIC fleet::core PRIVATE nlohmann_json::nlohmann_json fleet_build_flags)
if(FLEET_HAVE_VTK AND FLEET_HAVE_OPENVDB)
  # Volume readers (fleet info, fleet contour): the table of formats, one file per format (beside
  # its fuzz target, fuzz/fuzz_read_<format>.cpp), and what they share.
  target_sources(fleet_io PRIVATE
    volume_reader.cpp reader_table.cpp reader_common.cpp vtk_capture.cpp vtk_image_volume.cpp
    raw_samples.cpp raw_sidecar.cpp vdb_loader.cpp
    read_vti.cpp read_vtk.cpp read_mha.cpp read_nrrd.cpp read_nifti.cpp read_dicom.cpp
    read_raw.cpp read_vdb.cpp
    # Series of volumes (series.h): one file per series format.
    series.cpp read_series_pvd.cpp read_series_pattern.cpp read_series_nifti.cpp read_series_raw.cpp
    # MetaImage and NRRD: their headers parsed and their samples read by Fleet itself.
    metaimage_header.cpp nrrd_header.cpp sample_data.cpp
    # Volume writers (fleet gen).
    volume_writer.cpp)
  # zlib: the NIfTI header check reads .nii.gz headers itself; MetaImage and NRRD samples are
  # inflated by Fleet.
  find_package(ZLIB REQUIRED)
  target_link_libraries(fleet_io PRIVATE fleet::vtk VTK::IOCore VTK::IOXML VTK::IOImage
    VTK::IOLegacy VTK::CommonDataModel VTK::DICOMParser ZLIB::ZLIB ${CMAKE_DL_LIBS})
  target_compile_definitions(fleet_io PUBLIC FLEET_HAVE_VOLUME_WRITERS=1 FLEET_HAVE_VOLUME_READERS=1)

  # OpenVDB's reading and writing (vdb_module.h), out of fleet_io: loading OpenVDB costs a program
  # tens of milliseconds at start. A program that links fleet_io_vdb_objects uses them directly;
  # the fleet command loads the module fleet_io_vdb.so, beside its own module, on first use.
  add_library(fleet_io_vdb_objects OBJECT
    vdb_module.cpp read_vdb_grid.cpp write_vdb.cpp vdb_check.cpp vdb_dense.cpp)
  target_include_directories(fleet_io_vdb_objects PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(fleet_io_vdb_objects PUBLIC fleet_io OpenVDB::openvdb
    PRIVATE fleet_build_flags)
  # A static library that reads volumes gives its programs the objects (linked into the archive,
  # the weak reference in vdb_loader.cpp would not pull them out of it).
  function(fleet_give_vdb_io target)
    target_sources(${target} INTERFACE $<TARGET_OBJECTS:fleet_io_vdb_objects>)
    target_link_libraries(${target} INTERFACE OpenVDB::openvdb)
  endfunction()
  add_library(fleet_io_vdb MODULE)
  target_link_libraries(fleet_io_vdb PRIVATE fleet_io_vdb_objects fleet_io fleet_build_flags)
  set_target_properties(fleet_io_vdb PROPERTIES OUTPUT_NAME fleet_io_vdb PREFIX ""
    LIBRARY_OUTPUT_DIRECTORY ${FLEET_COMMAND_MODULE_BUILD_DIR}
    INSTALL_RPATH "$ORIGIN/..")
endif()
if(FLEET_HAVE_VTK)
  target_sources(fleet_io PRIVATE mesh_writer_vtk.cpp)
  target_link_libraries(fleet_io PRIVATE VTK::IOCore VTK::IOXML VTK::IOLegacy VTK::CommonDataModel)
  target_compile_definitions(fleet_io PRIVATE FLEET_HAVE_VTK_MESH_WRITERS=1)
endif()
