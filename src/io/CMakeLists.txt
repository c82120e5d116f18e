# fleet_io: mesh and volume files for the fleet command and Fleet's programs, in two parts:
#   fleet_io_base: what needs no VTK (PLY, STL, OBJ, glb; raw, MetaImage and NRRD, read by Fleet
#     itself; series; the volume writers' raw and OpenVDB paths), and the loaders of the modules;
#   fleet_io: fleet_io_base and the formats read and written through VTK (vtk_module.h), linked
#     in whole (every program that links it uses them directly).
# The fleet command's module links fleet_io_base only and loads the VTK part (fleet_io_vtk.so)
# and the OpenVDB part (fleet_io_vdb.so) for a file that needs them. JSON (the raw sidecar, glTF)
# is nlohmann-json's.
add_library(fleet_io_base STATIC atomic_file.cpp mesh_writer.cpp)
# Consumers include the I/O headers as "io/volume_reader.h" and so on, and reach nothing else of
# src/: their include root holds one entry, io -> this folder.
set(fleet_io_include ${CMAKE_CURRENT_BINARY_DIR}/include)
file(MAKE_DIRECTORY ${fleet_io_include})
file(CREATE_LINK ${CMAKE_CURRENT_SOURCE_DIR} ${fleet_io_include}/io SYMBOLIC)
# Privately, src/: the core's internals the readers use (core/memory_limit.h, core/value_range.h,
# core/scalar_dispatch.h) and the VTK adapter's (vtk/image_view.h, vtk/vtk_types.h).
target_include_directories(fleet_io_base PUBLIC $<BUILD_INTERFACE:${fleet_io_include}>
  PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(fleet_io_base PUBLIC fleet::core
  PRIVATE nlohmann_json::nlohmann_json fleet_build_flags Threads::Threads ${CMAKE_DL_LIBS})
if(FLEET_HAVE_VTK)
  target_sources(fleet_io_base PRIVATE io_module.cpp vtk_loader.cpp)
  target_compile_definitions(fleet_io_base PRIVATE FLEET_HAVE_VTK_MESH_WRITERS=1)
  # The VTK part's objects, for fleet_io (a static library whose programs link every object: the
  # entry is asked for by name, which pulls the rest; a weak reference would not) and for the
  # module.
  # The VTK adapter's image view (vtk/image_view.h) is compiled in rather than linked from
  # fleet::vtk: that library brings VTK's filters and rendering core, a third of the module's
  # loading time, for two functions.
  add_library(fleet_io_vtk_objects OBJECT vtk_module.cpp mesh_writer_vtk.cpp
    ${PROJECT_SOURCE_DIR}/src/vtk/image_view.cxx)
  target_include_directories(fleet_io_vtk_objects PRIVATE ${PROJECT_SOURCE_DIR}/src)
  set(fleet_io_vtk_libraries fleet::core VTK::IOCore VTK::IOXML VTK::IOLegacy VTK::CommonDataModel
    VTK::CommonMath VTK::CommonCore)
  target_link_libraries(fleet_io_vtk_objects PUBLIC fleet_io_base ${fleet_io_vtk_libraries}
    PRIVATE fleet_build_flags)
  add_library(fleet_io STATIC $<TARGET_OBJECTS:fleet_io_vtk_objects>)
  target_link_libraries(fleet_io PUBLIC fleet_io_base PRIVATE ${fleet_io_vtk_libraries})
  target_link_options(fleet_io INTERFACE "LINKER:--undefined=fleet_io_vtk_functions")
else()
  add_library(fleet_io INTERFACE)
  target_link_libraries(fleet_io INTERFACE fleet_io_base)
endif()
if(FLEET_HAVE_VTK AND FLEET_HAVE_OPENVDB)
  # Volume readers (fleet info, fleet contour): the table of formats, one file per format (beside
  # its fuzz target, fuzz/fuzz_read_<format>.cpp), and what they share.
  target_sources(fleet_io_base PRIVATE
    volume_reader.cpp reader_table.cpp reader_common.cpp raw_samples.cpp raw_sidecar.cpp
    vdb_loader.cpp read_mha.cpp read_nrrd.cpp read_raw.cpp read_vdb.cpp
    # NIfTI: plain files read by Fleet from its own parse of the header, the rest by VTK's reader.
    nifti_header.cpp read_nifti_plain.cpp
    # Series of volumes (series.h): one file per series format.
    series.cpp read_series_pvd.cpp read_series_pattern.cpp read_series_nifti.cpp read_series_raw.cpp
    # MetaImage and NRRD: their headers parsed and their samples read by Fleet itself.
    metaimage_header.cpp nrrd_header.cpp sample_data.cpp
    # Volume writers (fleet gen), and the 4D NIfTI header fleet gen and bench_series write.
    volume_writer.cpp nifti4d_header.cpp)
  target_sources(fleet_io_vtk_objects PRIVATE
    vtk_capture.cpp vtk_image_volume.cpp vtk_image_writer.cpp
    read_vti.cpp read_vtk.cpp read_nifti.cpp read_dicom.cpp)
  # zlib: the NIfTI header check reads .nii.gz headers itself; MetaImage and NRRD samples are
  # inflated by Fleet.
  find_package(ZLIB REQUIRED)
  target_link_libraries(fleet_io_base PRIVATE ZLIB::ZLIB)
  target_link_libraries(fleet_io_vtk_objects PUBLIC VTK::IOImage VTK::DICOMParser ZLIB::ZLIB)
  target_link_libraries(fleet_io PRIVATE VTK::IOImage VTK::DICOMParser ZLIB::ZLIB)
  target_compile_definitions(fleet_io_base PUBLIC FLEET_HAVE_VOLUME_WRITERS=1 FLEET_HAVE_VOLUME_READERS=1)

  # OpenVDB's reading and writing (vdb_module.h), out of fleet_io: loading OpenVDB costs a program
  # tens of milliseconds at start. A program that links fleet_io_vdb_objects uses them directly;
  # the fleet command loads the module fleet_io_vdb.so, beside its own module, on first use.
  add_library(fleet_io_vdb_objects OBJECT
    vdb_module.cpp read_vdb_grid.cpp write_vdb.cpp vdb_check.cpp vdb_dense.cpp)
  target_include_directories(fleet_io_vdb_objects PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(fleet_io_vdb_objects PUBLIC fleet_io_base OpenVDB::openvdb
    PRIVATE fleet_build_flags)
  # A static library that reads volumes gives its programs the objects (linked into the archive,
  # the weak reference in vdb_loader.cpp would not pull them out of it).
  function(fleet_give_vdb_io target)
    target_sources(${target} INTERFACE $<TARGET_OBJECTS:fleet_io_vdb_objects>)
    target_link_libraries(${target} INTERFACE OpenVDB::openvdb)
  endfunction()
  add_library(fleet_io_vdb MODULE)
  target_link_libraries(fleet_io_vdb PRIVATE fleet_io_vdb_objects fleet_io_base fleet_build_flags)
  set_target_properties(fleet_io_vdb PROPERTIES OUTPUT_NAME fleet_io_vdb PREFIX ""
    LIBRARY_OUTPUT_DIRECTORY ${FLEET_COMMAND_MODULE_BUILD_DIR}
    INSTALL_RPATH "$ORIGIN/..")
endif()
if(FLEET_HAVE_VTK)
  # The VTK part as the fleet command's module loads it.
  add_library(fleet_io_vtk MODULE)
  target_link_libraries(fleet_io_vtk PRIVATE fleet_io_vtk_objects fleet_build_flags)
  set_target_properties(fleet_io_vtk PROPERTIES OUTPUT_NAME fleet_io_vtk PREFIX ""
    LIBRARY_OUTPUT_DIRECTORY ${FLEET_COMMAND_MODULE_BUILD_DIR}
    INSTALL_RPATH "$ORIGIN/..")
endif()
