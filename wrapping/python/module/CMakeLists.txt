# The VTK module around fleet::vtk. Its library holds no filter code: the classes live in
# fleet_vtk (src/vtk), which this module links; the module exists so that vtkWrapHierarchy and
# vtkWrapPython see the headers with VTK's module metadata.
include(${PROJECT_SOURCE_DIR}/src/vtk/sources.cmake)
list(TRANSFORM FLEET_VTK_LAYER_HEADERS PREPEND "${PROJECT_SOURCE_DIR}/")
vtk_module_add_module(Fleet::vtkFleetFilters
  SOURCES fleet_vtk_module.cxx
  HEADERS ${FLEET_VTK_LAYER_HEADERS})
vtk_module_link(Fleet::vtkFleetFilters PUBLIC fleet::vtk)
# The generated wrappers include the header by its bare name.
vtk_module_include(Fleet::vtkFleetFilters PUBLIC
  "$<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include/fleet/vtk>")
