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
          # With fleet gen (VTK and OpenVDB), the installed fleet reads and writes through the
          # VTK module too.
          "-DVTK_MODULE=$<$<AND:$<TARGET_EXISTS:fleet_io_vtk>,$<TARGET_EXISTS:fleet_io_vdb>>:${CMAKE_INSTALL_LIBDIR}/fleet/fleet_io_vtk.so>"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/install_and_consume.cmake)
set_tests_properties(package.install_and_consume PROPERTIES TIMEOUT 600)

# The Python package (numpy module and VTK classes) from a fresh cmake --install, imported by the
# Python the wrapping is built for with only the installed folder on PYTHONPATH.
if(FLEET_HAVE_PYTHON)
  add_test(NAME package.python_install
    COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR}
            -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/python_work
            -DPYTHON=${FLEET_PYTHON_EXECUTABLE}
            -DPACKAGE_DIR=${FLEET_PYTHON_INSTALL_DIR}
            -DCHECK=${CMAKE_CURRENT_SOURCE_DIR}/python_installed.py
            -DCLASSES=${PROJECT_SOURCE_DIR}/tests/python/test_vtk_classes.py
            -P ${CMAKE_CURRENT_SOURCE_DIR}/install_python.cmake)
  set_tests_properties(package.python_install PROPERTIES TIMEOUT 600)
endif()
# Both install the same build tree (and write its install_manifest.txt): one at a time.
set_tests_properties(package.install_and_consume PROPERTIES RESOURCE_LOCK fleet_install)
if(TEST package.python_install)
  set_tests_properties(package.python_install PROPERTIES RESOURCE_LOCK fleet_install)
endif()
