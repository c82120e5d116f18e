# A Python VTK pipeline that imports Fleet and uses vtkFleetFlyingEdges3D in place of
# vtkFlyingEdges3D, checked against vtkFlyingEdges3D (wrapping/python).
add_test(NAME python.vtk_pipeline
  COMMAND ${FLEET_PYTHON_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_vtk_pipeline.py)
set_tests_properties(python.vtk_pipeline PROPERTIES
  ENVIRONMENT "PYTHONPATH=${FLEET_PYTHON_PATH}"
  PASS_REGULAR_EXPRESSION "- ok")
