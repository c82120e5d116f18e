# The VTK module around fleet::vtk. Its library holds no filter code: the classes live in
# fleet_vtk (src/vtk), which this module links; the module exists so that vtkWrapHierarchy and
# vtkWrapPython see the headers with VTK's module metadata.
vtk_module_add_module(Fleet::vtkFleetFilters
  SOURCES fleet_vtk_module.cxx
  HEADERS
    ${PROJECT_SOURCE_DIR}/include/fleet/vtk/vtkFleetFlyingEdges3D.h
    ${PROJECT_SOURCE_DIR}/include/fleet/vtk/vtkFleetFlyingEdges2D.h
    ${PROJECT_SOURCE_DIR}/include/fleet/vtk/vtkFleetDiscreteFlyingEdges3D.h
    ${PROJECT_SOURCE_DIR}/include/fleet/vtk/vtkFleetDiscreteFlyingEdges2D.h
    ${PROJECT_SOURCE_DIR}/include/fleet/vtk/vtkFleetFlyingEdgesPlaneCutter.h
    ${PROJECT_SOURCE_DIR}/include/fleet/vtk/vtkFleetLowResInteraction.h
    ${PROJECT_SOURCE_DIR}/include/fleet/vtk/vtkFleetSurfacePicker.h)
vtk_module_link(Fleet::vtkFleetFilters PUBLIC fleet::vtk)
# The generated wrappers include the header by its bare name.
vtk_module_include(Fleet::vtkFleetFilters PUBLIC
  "$<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include/fleet/vtk>")
