# The VTK layer's sources and public headers, relative to Fleet's source root. One list for the
# two builds of the layer: against Debian's VTK (src/vtk/CMakeLists.txt, fleet::vtk) and against
# ParaView's VTK (paraview/module, the plugin's module).
set(FLEET_VTK_LAYER_SOURCES
  src/vtk/filter_common.cxx
  src/vtk/image_view.cxx
  src/vtk/mesh_polydata.cxx
  src/vtk/polydata_sink.cxx
  src/vtk/vtkFleetDiscreteFlyingEdges2D.cxx
  src/vtk/vtkFleetDiscreteFlyingEdges3D.cxx
  src/vtk/vtkFleetFlyingEdges2D.cxx
  src/vtk/vtkFleetFlyingEdges3D.cxx
  src/vtk/vtkFleetFlyingEdgesPlaneCutter.cxx
  src/vtk/vtkFleetLowResInteraction.cxx
  src/vtk/vtkFleetSurfacePicker.cxx)
set(FLEET_VTK_LAYER_HEADERS
  include/fleet/vtk/vtkFleetFlyingEdges3D.h
  include/fleet/vtk/vtkFleetFlyingEdges2D.h
  include/fleet/vtk/vtkFleetDiscreteFlyingEdges3D.h
  include/fleet/vtk/vtkFleetDiscreteFlyingEdges2D.h
  include/fleet/vtk/vtkFleetFlyingEdgesPlaneCutter.h
  include/fleet/vtk/vtkFleetLowResInteraction.h
  include/fleet/vtk/vtkFleetSurfacePicker.h)
