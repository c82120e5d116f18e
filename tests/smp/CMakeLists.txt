# The SMP layer's conformance suite, run on every compiled-in backend and thread count.

# Prints the backend and thread count that FLEET_BACKEND / FLEET_NUM_THREADS select; the suite
# runs it as a child process with different environments.
add_executable(smp_env_probe smp_env_probe.cpp)
target_link_libraries(smp_env_probe PRIVATE fleet::core fleet_build_flags)

set(smp_test_libs "")
if(FLEET_HAVE_OPENMP)
  list(APPEND smp_test_libs OpenMP::OpenMP_CXX)
endif()
if(FLEET_HAVE_TBB)
  list(APPEND smp_test_libs TBB::tbb)
endif()
fleet_add_test(test_smp_conformance SOURCES test_smp_conformance.cpp LIBS ${smp_test_libs})
# What CMake decided: the suite checks that the library really has these backends, so that a CI
# run cannot quietly fall back to sequential only.
target_compile_definitions(test_smp_conformance PRIVATE
  FLEET_HAVE_OPENMP=${FLEET_HAVE_OPENMP} FLEET_HAVE_TBB=${FLEET_HAVE_TBB}
  FLEET_SMP_ENV_PROBE="$<TARGET_FILE:smp_env_probe>")
add_dependencies(test_smp_conformance smp_env_probe)
