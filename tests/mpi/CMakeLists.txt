# The distributed run under mpirun at 1 to 4 ranks on this machine (--oversubscribe: more ranks
# than cores), one thread per rank. OpenMPI refuses to run as root unless told: CI runs as root.
add_executable(test_mpi_union test_mpi_union.cpp)
target_link_libraries(test_mpi_union PRIVATE fleet_mpi fleet_build_flags VTK::IOXML VTK::IOParallelXML
  VTK::CommonDataModel)
foreach(n 1 2 3 4)
  add_test(NAME Mpi.UnionOfPiecesIsTheWholeSurface.${n}ranks
    COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} ${n} --oversubscribe ${MPIEXEC_PREFLAGS}
      $<TARGET_FILE:test_mpi_union> ${MPIEXEC_POSTFLAGS})
  set_tests_properties(Mpi.UnionOfPiecesIsTheWholeSurface.${n}ranks PROPERTIES
    TIMEOUT 300 PROCESSORS 2
    ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;FLEET_NUM_THREADS=1;OMPI_MCA_rmaps_base_oversubscribe=1"
    PASS_REGULAR_EXPRESSION "PASSED: 0 failure")
endforeach()

add_test(NAME Mpi.CommandLine
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/fleet_mpi_cli.sh ${MPIEXEC_EXECUTABLE}
    $<TARGET_FILE:fleet_mpi_cli> $<TARGET_FILE:fleet_cli>)
set_tests_properties(Mpi.CommandLine PROPERTIES TIMEOUT 300 PROCESSORS 2
  ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;FLEET_NUM_THREADS=1;OMPI_MCA_rmaps_base_oversubscribe=1"
  PASS_REGULAR_EXPRESSION "all checks passed")
