# fleet::vtk: VTK filters over Fleet's core. They translate VTK's requests and fill vtkPolyData
# in place; no contouring happens here.
include(${PROJECT_SOURCE_DIR}/src/vtk/sources.cmake)
list(TRANSFORM FLEET_VTK_LAYER_SOURCES PREPEND "${PROJECT_SOURCE_DIR}/")
fleet_library(fleet_vtk EXPORT vtk OUTPUT fleet_vtk SOURCES ${FLEET_VTK_LAYER_SOURCES})
target_link_libraries(fleet_vtk
  PUBLIC fleet::interactive VTK::CommonCore VTK::CommonDataModel VTK::CommonExecutionModel VTK::FiltersCore
  # vtkFleetDiscreteFlyingEdges3D derives from vtkDiscreteFlyingEdges3D.
  VTK::FiltersGeneral
  # vtkFleetSurfacePicker derives from vtkPicker (no OpenGL: RenderingCore only).
  VTK::RenderingCore)
