# fleet::render: draws VTK props (Fleet's surfaces) into a host application's current OpenGL
# context and framebuffer, on vtkGenericOpenGLRenderWindow. Its public header
# (fleet/render/external_renderer.h) includes no VTK header.
fleet_library(fleet_render EXPORT render OUTPUT fleet_render SOURCES
  camera.cxx
  controller_pointer.cxx
  external_render_window.cxx
  external_renderer.cxx
)
target_link_libraries(fleet_render
  PUBLIC fleet::core VTK::RenderingCore VTK::RenderingOpenGL2
  PRIVATE VTK::glew)
# VTK's object factory picks the OpenGL2 implementations of vtkRenderer and friends.
vtk_module_autoinit(TARGETS fleet_render MODULES VTK::RenderingOpenGL2)
# Installed for fleet-host; not yet part of the exported fleet:: package (that needs
# find_dependency(VTK COMPONENTS RenderingOpenGL2) in fleetConfig.cmake).
install(TARGETS fleet_render
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
