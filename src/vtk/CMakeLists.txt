# fleet::vtk: VTK filters over Fleet's core. They translate VTK's requests and fill vtkPolyData
# in place; no contouring happens here.
add_library(fleet_vtk
  filter_common.cxx
  image_view.cxx
  mesh_polydata.cxx
  polydata_sink.cxx
  vtkFleetFlyingEdges2D.cxx
  vtkFleetFlyingEdges3D.cxx
  vtkFleetLowResInteraction.cxx
)
add_library(fleet::vtk ALIAS fleet_vtk)
set_target_properties(fleet_vtk PROPERTIES EXPORT_NAME vtk OUTPUT_NAME fleet_vtk)
target_include_directories(fleet_vtk
  PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(fleet_vtk
  PUBLIC fleet::interactive VTK::CommonCore VTK::CommonDataModel VTK::CommonExecutionModel VTK::FiltersCore
  PRIVATE $<BUILD_INTERFACE:fleet_build_flags>)
