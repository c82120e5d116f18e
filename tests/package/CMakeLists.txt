# cmake --install gives a config package that a downstream project can use (fleet::core,
# fleet::interactive and fleet::vtk with their dependencies): install, build a consumer against
# it, run it.
# A sanitized libfleet needs a sanitized consumer; the consumer project builds with plain flags,
# as a user's would, so the check runs in the normal build only.
if(FLEET_SANITIZER)
  return()
endif()
add_test(NAME package.install_and_consume
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR}
          -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
          -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer_work
          "-DGENERATOR=${CMAKE_GENERATOR}"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/install_and_consume.cmake)
set_tests_properties(package.install_and_consume PROPERTIES TIMEOUT 600)
