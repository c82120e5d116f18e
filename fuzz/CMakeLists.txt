# Fuzz targets. Each is one LLVMFuzzerTestOneInput; it is built two ways:
#  - <name>_replay (any compiler, every build with tests): runs the target over its seed corpus
#    and over the regression inputs (crashes once found) as a ctest;
#  - <name> (FLEET_SANITIZER=fuzzer, clang): the libFuzzer binary that scripts/fuzz.sh runs.
# The checks use the brute-force references of the test suite (tests/support).
set(fleet_fuzz_support
  ${PROJECT_SOURCE_DIR}/tests/support/brute_force.cpp
  ${PROJECT_SOURCE_DIR}/tests/support/line_compare.cpp)

# fleet_add_fuzz_target(<name> [SOURCES <file>...] [LIBS <target>...])
function(fleet_add_fuzz_target name)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "" "SOURCES;LIBS")
  if(FLEET_BUILD_TESTS)
    add_executable(${name}_replay ${name}.cpp replay_main.cpp ${arg_SOURCES} ${fleet_fuzz_support})
    target_include_directories(${name}_replay PRIVATE ${PROJECT_SOURCE_DIR}/tests)
    target_link_libraries(${name}_replay PRIVATE fleet::core fleet_build_flags ${arg_LIBS})
    file(MAKE_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
    add_test(NAME Fuzz.${name}.CorpusAndRegressions
      COMMAND ${name}_replay ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name}
              ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
    # A regression that hangs again must fail, not stall the suite. A replay takes seconds
    # (under the sanitizers too); the limit leaves room for a loaded 2-core machine.
    set_tests_properties(Fuzz.${name}.CorpusAndRegressions PROPERTIES TIMEOUT 120)
    if(FLEET_TEST_ENVIRONMENT)
      set_tests_properties(Fuzz.${name}.CorpusAndRegressions PROPERTIES
        ENVIRONMENT "${FLEET_TEST_ENVIRONMENT}")
    endif()
  endif()
  if(FLEET_SANITIZER STREQUAL "fuzzer")
    add_executable(${name} ${name}.cpp ${arg_SOURCES} ${fleet_fuzz_support})
    target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
    target_link_libraries(${name} PRIVATE fleet::core fleet_build_flags ${arg_LIBS})
    target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  endif()
endfunction()

fleet_add_fuzz_target(fuzz_contour)
fleet_add_fuzz_target(fuzz_labels)
# One target per volume reader (src/io/read_<format>.cpp), each with its own corpus and
# regressions; they share read_harness.cpp. The readers exist with VTK and OpenVDB.
if(TARGET fleet_io AND FLEET_HAVE_VTK AND FLEET_HAVE_OPENVDB)
  foreach(format vti vtk mha nrrd nifti raw dicom vdb)
    fleet_add_fuzz_target(fuzz_read_${format} SOURCES read_harness.cpp LIBS fleet_io fleet_io_vdb_objects)
  endforeach()
  # The .vti findings where VTK's XML reader leaks its arrays: replayed with that leak (and only
  # that one) suppressed, so that the ASan build still checks everything else on them.
  if(FLEET_BUILD_TESTS)
    set(vti_leaks ${CMAKE_CURRENT_SOURCE_DIR}/regressions/fuzz_read_vti/leaks-inside-vtk)
    add_test(NAME Fuzz.fuzz_read_vti.LeaksInsideVtk COMMAND fuzz_read_vti_replay ${vti_leaks})
    set(vti_leaks_env "${FLEET_TEST_ENVIRONMENT}")
    if(FLEET_SANITIZER STREQUAL "address")
      list(APPEND vti_leaks_env
        "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan_vtk_xml.supp:print_suppressions=0")
    endif()
    set_tests_properties(Fuzz.fuzz_read_vti.LeaksInsideVtk PROPERTIES TIMEOUT 120
      ENVIRONMENT "${vti_leaks_env}")
  endif()
  # The generator of the seeds that are not text (fuzz/corpus/fuzz_read_{dicom,vdb,nifti}).
  if(FLEET_BUILD_TESTS)
    add_executable(fuzz_make_seeds make_seeds.cpp read_harness.cpp
      ${PROJECT_SOURCE_DIR}/tests/support/dicom_slice.cpp)
    target_include_directories(fuzz_make_seeds PRIVATE ${PROJECT_SOURCE_DIR}/tests)
    target_link_libraries(fuzz_make_seeds PRIVATE fleet_io fleet_io_vdb_objects fleet::data_gen fleet_build_flags)
  endif()
endif()
