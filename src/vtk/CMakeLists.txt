# fleet::vtk: VTK filters over Fleet's core. They translate VTK's requests and fill vtkPolyData
# in place; no contouring happens here.
fleet_library(fleet_vtk EXPORT vtk OUTPUT fleet_vtk SOURCES
  filter_common.cxx
  image_view.cxx
  mesh_polydata.cxx
  polydata_sink.cxx
  vtkFleetDiscreteFlyingEdges2D.cxx
  vtkFleetDiscreteFlyingEdges3D.cxx
  vtkFleetFlyingEdges2D.cxx
  vtkFleetFlyingEdges3D.cxx
  vtkFleetFlyingEdgesPlaneCutter.cxx
  vtkFleetLowResInteraction.cxx
  vtkFleetSurfacePicker.cxx
)
target_link_libraries(fleet_vtk
  PUBLIC fleet::interactive VTK::CommonCore VTK::CommonDataModel VTK::CommonExecutionModel VTK::FiltersCore
  # vtkFleetDiscreteFlyingEdges3D derives from vtkDiscreteFlyingEdges3D.
  VTK::FiltersGeneral
  # vtkFleetSurfacePicker derives from vtkPicker (no OpenGL: RenderingCore only).
  VTK::RenderingCore)
