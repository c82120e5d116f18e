# fleet-host: the VR-style host application (GLFW window and core-profile context, its own scene
# in plain OpenGL, Fleet's surface drawn into it by fleet::render for two eyes).
# The volume loading, the surface session (strided low-resolution view, full resolution in the
# background) and its results shown through vtkPolyData, also used by the tests.
add_library(fleet_host_surface STATIC host_surface.cpp)
target_include_directories(fleet_host_surface PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fleet_host_surface
  PUBLIC fleet::core fleet::data_gen fleet::vtk VTK::CommonCore VTK::CommonDataModel
  PRIVATE VTK::IOXML fleet_build_flags)

add_executable(fleet_host main.cpp host_scene.cpp)
set_target_properties(fleet_host PROPERTIES OUTPUT_NAME fleet-host)
# Its command line is parsed as every Fleet program's (src/cli/options.h, CLI11).
target_link_libraries(fleet_host PRIVATE
  fleet_cli_options fleet_host_surface fleet::render fleet::data_gen fleet::core glfw GLEW::GLEW OpenGL::GL
  VTK::IOXML VTK::IOImage VTK::RenderingCore VTK::RenderingOpenGL2
  fleet_build_flags)
# --series: the series readers of fleet_io (with VTK and OpenVDB) and the core's playback
# session, in a library the tests use too.
if(FLEET_HAVE_VTK AND FLEET_HAVE_OPENVDB)
  add_library(fleet_host_series STATIC host_series.cpp)
  target_include_directories(fleet_host_series PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(fleet_host_series PUBLIC fleet::core fleet::interactive fleet_io
    PRIVATE fleet_build_flags)
  fleet_give_vdb_io(fleet_host_series)  # a .vdb series
  target_link_libraries(fleet_host PRIVATE fleet_host_series)
  target_compile_definitions(fleet_host PRIVATE FLEET_HOST_SERIES=1)
endif()
vtk_module_autoinit(TARGETS fleet_host
  MODULES VTK::RenderingOpenGL2 VTK::IOXML VTK::IOImage VTK::RenderingCore)
install(TARGETS fleet_host RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
