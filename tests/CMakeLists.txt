# Fleet's test suite. The folders mirror the source tree; each adds its executables with
# fleet_add_test().
include(GoogleTest)

# Sanitizer run-time options for every test (and for the processes a test starts, which inherit
# them). One variable only: gtest_discover_tests() splits a list-valued property into separate
# arguments, whatever the escaping. UBSan needs none: -fno-sanitize-recover=undefined already
# makes every report fatal. TSan reads tests/tsan.supp: see the comments there.
set(FLEET_TEST_ENVIRONMENT "")
if(FLEET_SANITIZER STREQUAL "address")
  set(FLEET_TEST_ENVIRONMENT
    "ASAN_OPTIONS=detect_leaks=1:strict_string_checks=1:check_initialization_order=1:detect_stack_use_after_return=1")
elseif(FLEET_SANITIZER STREQUAL "thread")
  set(FLEET_TEST_ENVIRONMENT
    "TSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/tsan.supp:halt_on_error=1:second_deadlock_stack=1")
endif()
set(FLEET_TEST_ENVIRONMENT "${FLEET_TEST_ENVIRONMENT}" PARENT_SCOPE)  # for fuzz/

# fleet_add_test(<name> SOURCES <file>... [LIBS <target>...])
#
# Builds executable <name> from SOURCES, linked with GTest::gtest_main, every layer of the core
# (fleet::smp, fleet::core, fleet::interactive, fleet::distributed), the warning
# and sanitizer flags (fleet_build_flags) and LIBS, and registers each of its GoogleTest cases as
# a CTest test named "<Suite>.<Case>".
function(fleet_add_test name)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "" "SOURCES;LIBS")
  if(NOT arg_SOURCES)
    message(FATAL_ERROR "fleet_add_test(${name}): SOURCES is required")
  endif()
  if(arg_UNPARSED_ARGUMENTS)
    message(FATAL_ERROR "fleet_add_test(${name}): unknown arguments: ${arg_UNPARSED_ARGUMENTS}")
  endif()
  add_executable(${name} ${arg_SOURCES})
  target_link_libraries(${name} PRIVATE GTest::gtest_main fleet::interactive fleet::distributed
                        fleet_build_flags ${arg_LIBS})
  gtest_discover_tests(${name}
    DISCOVERY_TIMEOUT 60
    PROPERTIES ENVIRONMENT "${FLEET_TEST_ENVIRONMENT}")
endfunction()

# Shared checks (welding, topology, surface comparison); independent of Fleet's internals.
add_library(fleet_test_support STATIC support/mesh_compare.cpp support/line_compare.cpp
  support/triangle_compare.cpp
  support/brute_force.cpp)
target_include_directories(fleet_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fleet_test_support PUBLIC fleet::core PRIVATE fleet_build_flags)

set(fleet_test_dirs layers docs core cli smp flying_edges distributed data_gen io hostile package interactive labels pick slice)
if(FLEET_HAVE_VTK)
  list(APPEND fleet_test_dirs vtk)
endif()
if(FLEET_HAVE_RENDER)
  list(APPEND fleet_test_dirs render)
endif()
if(FLEET_HAVE_MPI)
  list(APPEND fleet_test_dirs mpi)
endif()
if(FLEET_HAVE_PYTHON)
  list(APPEND fleet_test_dirs python)
endif()
if(FLEET_HAVE_PARAVIEW)
  list(APPEND fleet_test_dirs paraview)
endif()
foreach(dir IN LISTS fleet_test_dirs)
  add_subdirectory(${dir})
endforeach()
