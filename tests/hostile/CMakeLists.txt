# The command line gets the hostile files too: every finding of the single-file reader fuzz
# targets (fuzz/regressions/<target>) and their seeds (fuzz/corpus/<target>/seed*; the inputs that
# campaigns add to the corpus go through the library's door only, where they cost no process
# start each), as `fleet info FILE` and
# `fleet contour FILE`, must exit 0 or with a "fleet:" error (status 1), never die of a signal
# or hang. The library and VTK filter doors: tests/io/test_hostile_doors.cpp.
if(TARGET fleet_cli AND TARGET fleet_io AND FLEET_HAVE_VTK AND FLEET_HAVE_OPENVDB)
  foreach(pair IN ITEMS mha:input.mha nrrd:input.nrrd vti:input.vti vtk:input.vtk
                        nifti:input.nii vdb:input.vdb)
    string(REPLACE ":" ";" pair "${pair}")
    list(GET pair 0 format)
    list(GET pair 1 name)
    add_test(NAME hostile.cli.${format}
      COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:fleet_cli>
              -DGLOBS=${PROJECT_SOURCE_DIR}/fuzz/corpus/fuzz_read_${format}/seed*|${PROJECT_SOURCE_DIR}/fuzz/regressions/fuzz_read_${format}/*
              -DNAME=${name} -DWORK=${CMAKE_CURRENT_BINARY_DIR}/${format}
              -P ${CMAKE_CURRENT_SOURCE_DIR}/run_cli_doors.cmake)
    # A hang must fail, not stall the suite (each file takes well under a second).
    set_tests_properties(hostile.cli.${format} PROPERTIES TIMEOUT 300)
    if(FLEET_TEST_ENVIRONMENT)
      set_tests_properties(hostile.cli.${format} PROPERTIES ENVIRONMENT "${FLEET_TEST_ENVIRONMENT}")
    endif()
  endforeach()
endif()
