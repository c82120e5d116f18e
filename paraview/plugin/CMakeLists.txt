# The plugin: the ServerManager proxies (FleetFilters.xml) over the module's classes
# (../module), which the plugin build wraps for ParaView's client-server layer.
paraview_add_plugin(FleetFilters
  VERSION "${PROJECT_VERSION}"
  MODULES Fleet::vtkFleetParaView
  MODULE_FILES "${CMAKE_CURRENT_SOURCE_DIR}/../module/vtk.module"
  SERVER_MANAGER_XML FleetFilters.xml
  # The XML documentation strings show in the properties panel and pvpython; the compiled Qt help
  # (qch) would need Qt's development tools, which ParaView's runtime does not.
  XML_DOCUMENTATION OFF)
