# Fleet's VTK layer against ParaView's VTK: the sources of fleet::vtk (src/vtk/sources.cmake),
# compiled a second time, over the core (fleet::interactive) built once.
include("${FLEET_SOURCE_ROOT}/src/vtk/sources.cmake")
list(TRANSFORM FLEET_VTK_LAYER_SOURCES PREPEND "${FLEET_SOURCE_ROOT}/")
list(TRANSFORM FLEET_VTK_LAYER_HEADERS PREPEND "${FLEET_SOURCE_ROOT}/")
vtk_module_add_module(Fleet::vtkFleetParaView
  SOURCES ${FLEET_VTK_LAYER_SOURCES}
  HEADERS ${FLEET_VTK_LAYER_HEADERS}
  HEADERS_SUBDIR "fleet/vtk")
vtk_module_link(Fleet::vtkFleetParaView PRIVATE fleet::interactive)
# The layer's private headers (src/vtk, src/core) and the wrappers' bare-name includes.
vtk_module_include(Fleet::vtkFleetParaView
  PRIVATE "${FLEET_SOURCE_ROOT}/src"
  PUBLIC "$<BUILD_INTERFACE:${FLEET_SOURCE_ROOT}/include/fleet/vtk>"
         "$<BUILD_INTERFACE:${FLEET_SOURCE_ROOT}/include>")
vtk_module_compile_features(Fleet::vtkFleetParaView PRIVATE cxx_std_20)
