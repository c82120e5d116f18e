# fleet::render: draws VTK props (Fleet's surfaces) into a host application's current OpenGL
# context and framebuffer, on vtkGenericOpenGLRenderWindow. Its public header
# (fleet/render/external_renderer.h) includes no VTK header.
add_library(fleet_render
  camera.cxx
  external_render_window.cxx
  external_renderer.cxx
)
add_library(fleet::render ALIAS fleet_render)
set_target_properties(fleet_render PROPERTIES EXPORT_NAME render OUTPUT_NAME fleet_render)
target_include_directories(fleet_render
  PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fleet_render
  PUBLIC fleet::core VTK::RenderingCore VTK::RenderingOpenGL2
  PRIVATE VTK::glew $<BUILD_INTERFACE:fleet_build_flags>)
# VTK's object factory picks the OpenGL2 implementations of vtkRenderer and friends.
vtk_module_autoinit(TARGETS fleet_render MODULES VTK::RenderingOpenGL2)
# Installed for fleet-host; not yet part of the exported fleet:: package (that needs
# find_dependency(VTK COMPONENTS RenderingOpenGL2) in fleetConfig.cmake).
install(TARGETS fleet_render
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
