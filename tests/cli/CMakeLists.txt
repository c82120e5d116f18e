# The fleet command: exit codes and the output of the subcommands that need no data.
add_test(NAME cli.version COMMAND fleet_cli --version)
set_tests_properties(cli.version PROPERTIES
  PASS_REGULAR_EXPRESSION "^fleet ${PROJECT_VERSION}\nbackends: sequential")
# The core copy it names is the one $FLEET_ISA caps it to (generic runs on every CPU).
add_test(NAME cli.version_core_copy COMMAND fleet_cli version)
set_tests_properties(cli.version_core_copy PROPERTIES ENVIRONMENT "FLEET_ISA=generic"
  PASS_REGULAR_EXPRESSION "\ncore: generic\n")
add_test(NAME cli.version_command COMMAND fleet_cli version)
set_tests_properties(cli.version_command PROPERTIES
  PASS_REGULAR_EXPRESSION "^fleet ${PROJECT_VERSION}\n")
# fleet_cli_libraries(<name> "<loaded>" "<not loaded>" "<gen arguments>" <argument>...): runs
# fleet under LD_DEBUG=libs and checks which libraries it loaded (regular expressions).
function(fleet_cli_libraries name loaded not_loaded gen)
  add_test(NAME cli.${name}
    COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:fleet_cli> "-DARGS=${ARGN}" "-DGEN_ARGS=${gen}"
            "-DLOADED=${loaded}" "-DNOT_LOADED=${not_loaded}"
            -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_libraries.cmake)
endfunction()
# fleet --version loads the core and the SMP layer only: no command module, no VTK, no OpenVDB.
fleet_cli_libraries(version_loads_no_vtk "libfleet" "fleet_commands;libvtk;openvdb" "" --version)
add_test(NAME cli.help COMMAND fleet_cli --help)
set_tests_properties(cli.help PROPERTIES PASS_REGULAR_EXPRESSION "usage: fleet .*demo.*version")
# A small volume keeps the sanitizer builds quick; the output goes to the build tree.
add_test(NAME cli.demo COMMAND fleet_cli demo --size 48 -o ${CMAKE_CURRENT_BINARY_DIR}/demo.ply)
set_tests_properties(cli.demo PROPERTIES PASS_REGULAR_EXPRESSION "triangles.*wrote")

# fleet_cli_expect(<name> <exit status> "<text>;<text>..." <argument>...): runs fleet with the
# arguments and checks its exit status and that its output holds each text.
function(fleet_cli_expect name status expect)
  add_test(NAME cli.${name}
    COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:fleet_cli> "-DARGS=${ARGN}"
            -DEXPECT_STATUS=${status} "-DEXPECT_OUTPUT=${expect}"
            -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_exit.cmake)
endfunction()

# Every subcommand's --help exits 0 and lists its options; a bad option exits 2 and names it.
fleet_cli_expect(help_command 0 "usage: fleet;contour;demo;version" help)
fleet_cli_expect(demo_help 0 "usage: fleet demo;--field;--size;--value;--backend;--threads;--no-normals;-o,--output"
  demo --help)
fleet_cli_expect(demo_unknown_option 2 "--no-such-flag;fleet demo --help" demo --no-such-flag)
fleet_cli_expect(demo_bad_size 2 "--size: needs an integer in [2, 2048], got '1'" demo --size 1)
fleet_cli_expect(demo_bad_field 2 "--field;teapot" demo --field teapot)
fleet_cli_expect(demo_bad_backend 2 "--backend;nosuch" demo --backend nosuch)
if(TARGET fleet_io AND FLEET_HAVE_VTK AND FLEET_HAVE_OPENVDB)
  fleet_cli_expect(contour_help 0
    "usage: fleet contour;INPUT;-v,--value;-o,--output;--format;--normals;--gradients;--scalars;--component;--sample-rate;--backend;--threads;-q,--quiet;--verbose;--array;--input-format;--dims;--type;--spacing;--origin;--offset"
    contour --help)
  fleet_cli_expect(contour_unknown_option 2 "--no-such-flag;fleet contour --help"
    contour in.vti -v 0 --no-such-flag -o out.ply)
  fleet_cli_expect(contour_bad_dims 2 "--dims: needs 3 positive integers, got '4,4'"
    contour in.raw --dims 4,4 -v 0 -o out.ply)
  fleet_cli_expect(info_help 0 "usage: fleet info;INPUT;--array;--input-format;--dims;--max-input-size" info --help)
  fleet_cli_expect(contour_bad_max_input_size 2 "--max-input-size"
    contour in.vti -v 0 -o out.ply --max-input-size lots)
  # A valid 15 KB sparse .vdb whose dense box takes 780 MB: refused under 256 MB, by its claim.
  fleet_cli_expect(contour_max_input_size 1 "the dense copy of grid;--max-input-size"
    contour ${PROJECT_SOURCE_DIR}/fuzz/regressions/fuzz_read_vdb/vdb-15kb-file-describing-a-780mb-dense-box
    --input-format vdb -v 0 -o ${CMAKE_CURRENT_BINARY_DIR}/max_input_size.ply --max-input-size 256MB)
  fleet_cli_expect(gen_help 0 "usage: fleet gen;KIND;--size;--dims;--type;--periods;--seed;--format;-o,--output"
    gen --help)
  fleet_cli_expect(gen_bad_type 2 "--type: unknown type 'int7'" gen sphere --type int7 -o x.vti)
endif()

# Usage errors must exit with status 2 and say what was wrong.
foreach(case IN ITEMS unknown none)
  if(case STREQUAL "unknown")
    set(args no-such-command)
    set(expect "unknown command 'no-such-command'")
  else()
    set(args "")
    set(expect "usage: fleet")
  endif()
  add_test(NAME cli.usage_error_${case}
    COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:fleet_cli> "-DARGS=${args}" "-DEXPECT_STATUS=2"
            "-DEXPECT_OUTPUT=${expect}" -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_exit.cmake)
endforeach()

# fleet gen: one file per format; a bad extension is a usage error; a missing folder fails and
# leaves nothing.
if(TARGET fleet_io AND FLEET_HAVE_OPENVDB)
  set(gen_formats vti nii nii.gz mha raw)
  if(NOT FLEET_SANITIZER STREQUAL "thread")
    list(APPEND gen_formats vdb)  # see tests/io/test_volume_writer.cpp on OpenVDB under TSan
  endif()
  foreach(ext IN ITEMS ${gen_formats})
    string(REPLACE "." "_" name ${ext})
    add_test(NAME cli.gen_${name}
      COMMAND fleet_cli gen gyroid --dims 12,10,8 --type int16 -o ${CMAKE_CURRENT_BINARY_DIR}/gen.${ext})
    set_tests_properties(cli.gen_${name} PROPERTIES PASS_REGULAR_EXPRESSION "wrote .*gen\\.${name}")
  endforeach()
  set_tests_properties(cli.gen_nii_gz PROPERTIES PASS_REGULAR_EXPRESSION "wrote .*gen\\.nii\\.gz")
  # OpenVDB is loaded for a .vdb file only (src/io/vdb_module.h).
  fleet_cli_libraries(raw_loads_no_openvdb "fleet_commands" "openvdb;fleet_io_vdb"
    "gen;sphere;--size;12;-o;${CMAKE_CURRENT_BINARY_DIR}/libs.raw"
    info ${CMAKE_CURRENT_BINARY_DIR}/libs.raw)
  # VTK is loaded for a format read or written through it only (src/io/vtk_module.h): raw, .mha
  # and .nrrd in, .ply, .stl, .obj and .glb out need none of it.
  fleet_cli_libraries(raw_to_ply_loads_no_vtk "fleet_commands" "libvtk;fleet_io_vtk"
    "gen;sphere;--size;12;-o;${CMAKE_CURRENT_BINARY_DIR}/novtk.raw"
    contour ${CMAKE_CURRENT_BINARY_DIR}/novtk.raw -v 4 -o ${CMAKE_CURRENT_BINARY_DIR}/novtk.ply)
  # A NIfTI-1 .nii or .nii.gz is read by Fleet itself (src/io/read_nifti_plain.cpp).
  fleet_cli_libraries(nii_to_ply_loads_no_vtk "fleet_commands" "libvtk;fleet_io_vtk"
    "gen;sphere;--size;12;-o;${CMAKE_CURRENT_BINARY_DIR}/novtk.nii"
    contour ${CMAKE_CURRENT_BINARY_DIR}/novtk.nii -v 4 -o ${CMAKE_CURRENT_BINARY_DIR}/novtk_nii.ply)
  fleet_cli_libraries(nii_gz_to_ply_loads_no_vtk "fleet_commands" "libvtk;fleet_io_vtk"
    "gen;sphere;--size;12;-o;${CMAKE_CURRENT_BINARY_DIR}/novtk.nii.gz"
    contour ${CMAKE_CURRENT_BINARY_DIR}/novtk.nii.gz -v 4 -o ${CMAKE_CURRENT_BINARY_DIR}/novtk_niigz.ply)
  fleet_cli_libraries(vti_loads_vtk "fleet_io_vtk;libvtkIOXML" ""
    "gen;sphere;--size;12;-o;${CMAKE_CURRENT_BINARY_DIR}/vtk.vti"
    contour ${CMAKE_CURRENT_BINARY_DIR}/vtk.vti -v 4 -o ${CMAKE_CURRENT_BINARY_DIR}/vtk.stl)
  if(NOT FLEET_SANITIZER STREQUAL "thread")
    fleet_cli_libraries(vdb_loads_openvdb "fleet_io_vdb;openvdb" ""
      "gen;sphere;--size;12;-o;${CMAKE_CURRENT_BINARY_DIR}/libs.vdb"
      info ${CMAKE_CURRENT_BINARY_DIR}/libs.vdb)
  endif()
  add_test(NAME cli.gen_bad_extension
    COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:fleet_cli>
            "-DARGS=gen;sphere;-o;${CMAKE_CURRENT_BINARY_DIR}/gen.xyz" "-DEXPECT_STATUS=2"
            "-DEXPECT_OUTPUT=cannot tell the volume format" -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_exit.cmake)
  add_test(NAME cli.gen_missing_folder
    COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:fleet_cli>
            "-DARGS=gen;sphere;-o;${CMAKE_CURRENT_BINARY_DIR}/no/such/dir/gen.vti" "-DEXPECT_STATUS=1"
            "-DEXPECT_OUTPUT=does not exist" -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_exit.cmake)
endif()

# fleet contour and fleet info, run as processes: against vtkFlyingEdges3D on the same file, every
# output format and flag, and every bad input (message, exit status, no output left).
if(TARGET fleet_io AND FLEET_HAVE_VTK AND FLEET_HAVE_OPENVDB)
  fleet_add_test(test_cli_contour SOURCES test_cli_contour.cpp
    LIBS fleet_io fleet_io_vdb_objects fleet::data_gen VTK::IOXML VTK::IOPLY VTK::FiltersCore
         VTK::FiltersModeling VTK::ImagingCore)
  target_compile_definitions(test_cli_contour PRIVATE FLEET_CLI_PATH="$<TARGET_FILE:fleet_cli>")
  add_dependencies(test_cli_contour fleet_cli)
endif()

# Label maps through the command line: fleet gen voronoi, fleet info --labels, fleet contour
# --labels, against VTK's reader and vtkDiscreteFlyingEdges3D.
if(FLEET_HAVE_VTK AND FLEET_HAVE_OPENVDB)
  fleet_add_test(test_cli_labels SOURCES test_cli_labels.cpp
    LIBS nlohmann_json::nlohmann_json VTK::IOXML VTK::IOImage VTK::IOGeometry VTK::FiltersGeneral)
  target_compile_definitions(test_cli_labels PRIVATE FLEET_CLI_PATH="$<TARGET_FILE:fleet_cli>")
  add_dependencies(test_cli_labels fleet_cli)
endif()

# Series (issue 33): fleet gen --steps, fleet info and fleet contour on .pvd, 4D NIfTI, numbered
# files and raw series, against VTK's readers, vtkXMLDataParser and vtkFlyingEdges3D.
if(TARGET fleet_io AND FLEET_HAVE_VTK AND FLEET_HAVE_OPENVDB)
  fleet_add_test(test_cli_series SOURCES test_cli_series.cpp
    LIBS VTK::IOXML VTK::IOImage VTK::FiltersCore VTK::ImagingCore)
  target_compile_definitions(test_cli_series PRIVATE FLEET_CLI_PATH="$<TARGET_FILE:fleet_cli>")
  add_dependencies(test_cli_series fleet_cli)
endif()
