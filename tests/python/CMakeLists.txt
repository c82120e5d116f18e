# A Python VTK pipeline that imports Fleet and uses vtkFleetFlyingEdges3D in place of
# vtkFlyingEdges3D, checked against vtkFlyingEdges3D (wrapping/python).
add_test(NAME python.vtk_pipeline
  COMMAND ${FLEET_PYTHON_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_vtk_pipeline.py)
# Every public VTK class from Python with its Fleet methods: vtkFleetFlyingEdges2D,
# vtkFleetFlyingEdges3D's sample rate and modes, vtkFleetLowResInteraction on VTK's events.
add_test(NAME python.vtk_classes
  COMMAND ${FLEET_PYTHON_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_vtk_classes.py)
# vtkFleetFlyingEdgesPlaneCutter in place of vtkFlyingEdgesPlaneCutter, with its Fleet methods.
add_test(NAME python.vtk_plane_cutter
  COMMAND ${FLEET_PYTHON_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_vtk_plane_cutter.py)
# vtkFleetSurfacePicker against a brute-force intersection over the filter's output.
add_test(NAME python.vtk_picker
  COMMAND ${FLEET_PYTHON_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_vtk_picker.py)
set_tests_properties(python.vtk_pipeline python.vtk_classes python.vtk_plane_cutter python.vtk_picker PROPERTIES
  ENVIRONMENT "PYTHONPATH=${FLEET_PYTHON_PATH}"
  PASS_REGULAR_EXPRESSION "- ok")

# A rendered picture follows a re-executed filter (the arrays say they changed): under xvfb-run
# when it is installed, else on $DISPLAY; without a display it exits 77 (skipped).
find_program(FLEET_XVFB_RUN xvfb-run)
set(fleet_python_display "")
if(FLEET_XVFB_RUN)
  set(fleet_python_display ${FLEET_XVFB_RUN} -a -s "-screen 0 1024x768x24")
endif()
add_test(NAME python.vtk_render_follows_reexecution
  COMMAND ${fleet_python_display} ${FLEET_PYTHON_EXECUTABLE}
          ${CMAKE_CURRENT_SOURCE_DIR}/test_vtk_render.py)
set_tests_properties(python.vtk_render_follows_reexecution PROPERTIES
  ENVIRONMENT "PYTHONPATH=${FLEET_PYTHON_PATH}"
  SKIP_RETURN_CODE 77
  TIMEOUT 300)
if(FLEET_XVFB_RUN)
  # One xvfb-run at a time (tests/render/CMakeLists.txt says why).
  set_tests_properties(python.vtk_render_follows_reexecution PROPERTIES RESOURCE_LOCK fleet_xvfb_run)
endif()

# The core's memory-limit message in units that show the sizes (through the numpy module; skipped
# where it is not built).
add_test(NAME python.memory_limit_units
  COMMAND ${FLEET_PYTHON_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_memory_limit_units.py)
set_tests_properties(python.memory_limit_units PROPERTIES
  ENVIRONMENT "PYTHONPATH=${FLEET_PYTHON_PATH}"
  SKIP_RETURN_CODE 77)
