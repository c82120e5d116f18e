# fleet-host: the VR-style host application (GLFW window and core-profile context, its own scene
# in plain OpenGL, Fleet's surface drawn into it by fleet::render for two eyes).
add_executable(fleet_host main.cpp host_scene.cpp host_surface.cpp)
set_target_properties(fleet_host PROPERTIES OUTPUT_NAME fleet-host)
target_link_libraries(fleet_host PRIVATE
  fleet::render fleet::data_gen fleet::core glfw GLEW::GLEW OpenGL::GL
  VTK::IOXML VTK::IOImage VTK::RenderingCore VTK::RenderingOpenGL2
  fleet_build_flags)
vtk_module_autoinit(TARGETS fleet_host
  MODULES VTK::RenderingOpenGL2 VTK::IOXML VTK::IOImage VTK::RenderingCore)
install(TARGETS fleet_host RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
