# The plugin: the ServerManager proxies (FleetFilters.xml) over the module's classes
# (../module), which the plugin build wraps for ParaView's client-server layer.

# ParaView's Help-browser pages for the filters are a Qt help file made from the XML's
# documentation strings, with Qt's help and XML tools (qttools5-dev, qttools5-dev-tools,
# qtxmlpatterns5-dev-tools). Without them the strings still show in the properties panel and in
# pvpython's help().
set(fleet_help OFF)
find_package(Qt5 QUIET COMPONENTS Help)
if(Qt5Help_FOUND AND TARGET Qt5::qmake)
  get_target_property(fleet_qmake Qt5::qmake IMPORTED_LOCATION)
  get_filename_component(fleet_qt_bin "${fleet_qmake}" DIRECTORY)
  if(EXISTS "${fleet_qt_bin}/xmlpatterns" AND EXISTS "${fleet_qt_bin}/qhelpgenerator")
    set(fleet_help ON)
  endif()
endif()
if(NOT fleet_help)
  message(STATUS "Fleet's ParaView plugin: no Qt help tools (qttools5-dev, qttools5-dev-tools, "
                 "qtxmlpatterns5-dev-tools): the filters' help is not in ParaView's Help browser")
endif()

paraview_add_plugin(FleetFilters
  VERSION "${PROJECT_VERSION}"
  MODULES Fleet::vtkFleetParaView
  MODULE_FILES "${CMAKE_CURRENT_SOURCE_DIR}/../module/vtk.module"
  SERVER_MANAGER_XML FleetFilters.xml
  XML_DOCUMENTATION ${fleet_help})
