# The external renderer: camera math (no OpenGL needed) and the headless pixel test, which opens
# a GLFW window: under xvfb-run when it is installed (Mesa's llvmpipe gives OpenGL 4.5 core), else
# on $DISPLAY. Without a display the pixel test exits 77, which ctest reports as skipped.
fleet_add_test(test_render_camera SOURCES test_render_camera.cpp LIBS fleet::render)
vtk_module_autoinit(TARGETS test_render_camera MODULES VTK::RenderingOpenGL2)

add_executable(test_render_headless test_render_headless.cpp)
target_link_libraries(test_render_headless PRIVATE
  GTest::gtest fleet::render fleet::vtk fleet::data_gen glfw GLEW::GLEW OpenGL::GL VTK::IOImage
  fleet_build_flags)
vtk_module_autoinit(TARGETS test_render_headless
  MODULES VTK::RenderingOpenGL2 VTK::IOImage VTK::RenderingCore)

find_program(FLEET_XVFB_RUN xvfb-run)
set(fleet_display_wrapper "")
if(FLEET_XVFB_RUN)
  set(fleet_display_wrapper ${FLEET_XVFB_RUN} -a -s "-screen 0 1024x768x24")
endif()
set(FLEET_RENDER_DISPLAY_WRAPPER "${fleet_display_wrapper}" CACHE INTERNAL "")
add_test(NAME render.headless
  COMMAND ${fleet_display_wrapper} $<TARGET_FILE:test_render_headless>)
set_tests_properties(render.headless PROPERTIES
  SKIP_RETURN_CODE 77
  TIMEOUT 300
  ENVIRONMENT "FLEET_TEST_OUTPUT_DIR=${CMAKE_CURRENT_BINARY_DIR};${FLEET_TEST_ENVIRONMENT}")
