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

# The environment of the tests that open an OpenGL context. Under ASan, leak checking is off for
# them only: Mesa's GLX driver leaks two 56-byte blocks at every exit (a plain vtkRenderWindow
# does the same), and by then the driver is unloaded, so LSan cannot name the frames and no
# suppression can match them. ASan's other checks stay on; the tests above keep leak checking.
set(fleet_gl_environment "${FLEET_TEST_ENVIRONMENT}")
if(FLEET_SANITIZER STREQUAL "address")
  string(REPLACE "detect_leaks=1" "detect_leaks=0" fleet_gl_environment "${FLEET_TEST_ENVIRONMENT}")
elseif(FLEET_SANITIZER STREQUAL "thread")
  # Under TSan: the project's suppressions plus Mesa's (tsan_gl.supp explains them).
  file(READ ${PROJECT_SOURCE_DIR}/tests/tsan.supp fleet_tsan_common)
  file(READ ${CMAKE_CURRENT_SOURCE_DIR}/tsan_gl.supp fleet_tsan_gl)
  file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/tsan_gl_all.supp "${fleet_tsan_common}\n${fleet_tsan_gl}")
  string(REPLACE "${PROJECT_SOURCE_DIR}/tests/tsan.supp" "${CMAKE_CURRENT_BINARY_DIR}/tsan_gl_all.supp"
    fleet_gl_environment "${FLEET_TEST_ENVIRONMENT}")
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
    ${PROJECT_SOURCE_DIR}/tests/tsan.supp ${CMAKE_CURRENT_SOURCE_DIR}/tsan_gl.supp)
endif()

find_program(FLEET_XVFB_RUN xvfb-run)
set(fleet_display_wrapper "")
if(FLEET_XVFB_RUN)
  set(fleet_display_wrapper ${FLEET_XVFB_RUN} -a -s "-screen 0 1024x768x24")
endif()
add_test(NAME render.headless
  COMMAND ${fleet_display_wrapper} $<TARGET_FILE:test_render_headless>)
set_tests_properties(render.headless PROPERTIES
  SKIP_RETURN_CODE 77
  TIMEOUT 300
  ENVIRONMENT "FLEET_TEST_OUTPUT_DIR=${CMAKE_CURRENT_BINARY_DIR};${fleet_gl_environment}")

# The controller's ray and marker (external_renderer::set_controller_pose, last_hit) against
# fleet::pick_surface and fleet::pick_plane, and where they are drawn.
add_executable(test_render_pick test_render_pick.cpp)
target_link_libraries(test_render_pick PRIVATE
  GTest::gtest fleet::render fleet::vtk fleet::data_gen glfw GLEW::GLEW OpenGL::GL fleet_build_flags)
vtk_module_autoinit(TARGETS test_render_pick MODULES VTK::RenderingOpenGL2 VTK::RenderingCore)
add_test(NAME render.pick COMMAND ${fleet_display_wrapper} $<TARGET_FILE:test_render_pick>)
set_tests_properties(render.pick PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300
  ENVIRONMENT "${fleet_gl_environment}")

# fleet-host: renders frames and writes a screenshot; the sweep reports the latency numbers; a
# translucent surface read from a .vti file (written by "fleet gen"); bad input exits non-zero
# with a clear message and writes nothing.
if(TARGET fleet_host)
  set(host $<TARGET_FILE:fleet_host>)
  add_test(NAME host.screenshot
    COMMAND ${fleet_display_wrapper} ${host} --field sphere --size 40 --frames 3 --width 320
            --height 160 --screenshot ${CMAKE_CURRENT_BINARY_DIR}/fleet-host.png)
  set_tests_properties(host.screenshot PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300
    ENVIRONMENT "${fleet_gl_environment}"
    PASS_REGULAR_EXPRESSION "wrote .*fleet-host\\.png")
  # 24 frames, 12 of them with the value held: room for the background extraction to finish
  # under TSan with the whole suite running beside it.
  add_test(NAME host.sweep
    COMMAND ${fleet_display_wrapper} ${host} --field tangle --size 48 --frames 24 --sweep --quiet
            --width 320 --height 160)
  set_tests_properties(host.sweep PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300
    ENVIRONMENT "${fleet_gl_environment}"
    PASS_REGULAR_EXPRESSION "low resolution: median .*value held to full-resolution surface on screen: median")
  # The frame budget picks the factor of each new value's surface (here, on a small volume, it
  # can afford full resolution).
  add_test(NAME host.sweep_budget
    COMMAND ${fleet_display_wrapper} ${host} --field tangle --size 48 --frames 8 --sweep --quiet
            --budget 11.1 --width 320 --height 160)
  set_tests_properties(host.sweep_budget PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300
    ENVIRONMENT "${fleet_gl_environment}"
    PASS_REGULAR_EXPRESSION "iso change to surface on screen, (low|full) resolution: median")
  # Slice mode, scripted: the plane sweeps (the slice session's cuts shown), the isosurface with
  # it, and a fixed pointer standing in for the mouse: its ray's hit on the slice and the value
  # there. Without the slice, the pointer's hit is on the surface, at the iso value.
  add_test(NAME host.slice
    COMMAND ${fleet_display_wrapper} ${host} --field tangle --size 48 --slice --slice-with-surface
            --frames 16 --sweep --quiet --width 320 --height 160 --pointer 80,80
            --screenshot ${CMAKE_CURRENT_BINARY_DIR}/fleet-host-slice.png)
  set_tests_properties(host.slice PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300
    ENVIRONMENT "${fleet_gl_environment}"
    PASS_REGULAR_EXPRESSION "slice: [1-9][0-9]* cuts shown.*full resolution median .*pointer: slice at .*value")
  add_test(NAME host.pointer_surface
    COMMAND ${fleet_display_wrapper} ${host} --field sphere --size 40 --iso 0.3 --frames 3
            --width 320 --height 160 --pointer 80,80)
  set_tests_properties(host.pointer_surface PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300
    ENVIRONMENT "${fleet_gl_environment}"
    PASS_REGULAR_EXPRESSION "pointer: surface at .*value 0\\.3 ")
  # While the coarse surface is drawn (one frame at --stride 4), the pointer picks it, not the
  # full-resolution surface that is not on screen.
  add_test(NAME host.pointer_coarse_surface
    COMMAND ${fleet_display_wrapper} ${host} --field sphere --size 40 --iso 0.3 --stride 4
            --frames 1 --width 320 --height 160 --pointer 80,80)
  set_tests_properties(host.pointer_coarse_surface PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300
    ENVIRONMENT "${fleet_gl_environment}"
    PASS_REGULAR_EXPRESSION "pointer: surface at .*value 0\\.3, on the stride-4 surface ")
  # A series played: fleet gen writes it, fleet-host plays it at 240 steps a second for 6 frames
  # (each frame takes longer than a step's period here: one step a frame).
  if(TARGET fleet_cli AND TARGET fleet_host_series)
    add_test(NAME host.make_series
      COMMAND fleet_cli gen gyroid --dims 24,24,24 --steps 4 -o ${CMAKE_CURRENT_BINARY_DIR}/host_series.pvd)
    set_tests_properties(host.make_series PROPERTIES FIXTURES_SETUP fleet_host_series)
    add_test(NAME host.series_play
      COMMAND ${fleet_display_wrapper} ${host} --series ${CMAKE_CURRENT_BINARY_DIR}/host_series.pvd
              --frames 6 --fps 240 --width 320 --height 160)
    set_tests_properties(host.series_play PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300
      ENVIRONMENT "${fleet_gl_environment}" FIXTURES_REQUIRED fleet_host_series
      PASS_REGULAR_EXPRESSION "frame 5: .*step [0-3]/4.*series: 4 steps, [1-9][0-9]* advanced at 240 steps/s \\(playing, looping\\), 6 surfaces shown")
  endif()
  if(TARGET fleet_cli AND TARGET fleet_io)
    add_test(NAME host.make_vti
      COMMAND fleet_cli gen sphere --dims 24,20,18 --type int16 -o ${CMAKE_CURRENT_BINARY_DIR}/host_input.vti)
    set_tests_properties(host.make_vti PROPERTIES FIXTURES_SETUP fleet_host_vti)
    add_test(NAME host.vti_translucent
      COMMAND ${fleet_display_wrapper} ${host} --volume ${CMAKE_CURRENT_BINARY_DIR}/host_input.vti
              --opacity 0.5 --frames 2 --width 320 --height 160
              --screenshot ${CMAKE_CURRENT_BINARY_DIR}/fleet-host-vti.png)
    set_tests_properties(host.vti_translucent PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300
    ENVIRONMENT "${fleet_gl_environment}"
      FIXTURES_REQUIRED fleet_host_vti
      PASS_REGULAR_EXPRESSION "host_input\\.vti \\(24x20x18 int16\\).*translucent surface")
  endif()
  file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/not_a_volume.vti "this is not VTK XML\n")
  # fleet_host_expect(<name> <exit status> <text in the output> <argument>...)
  function(fleet_host_expect name status expect)
    add_test(NAME host.error_${name}
      COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:fleet_host> "-DARGS=${ARGN}"
              -DEXPECT_STATUS=${status} "-DEXPECT_OUTPUT=${expect}"
              -P ${PROJECT_SOURCE_DIR}/tests/cli/expect_exit.cmake)
  endfunction()
  fleet_host_expect(unknown_option 2 "--no-such-flag;fleet-host --help" --no-such-flag)
  fleet_host_expect(screenshot_needs_frames 2 "--screenshot needs --frames" --screenshot x.png)
  fleet_host_expect(screenshot_not_png 2 "must end in .png" --frames 1 --screenshot x.jpg)
  fleet_host_expect(screenshot_missing_folder 2 "does not exist"
    --frames 1 --screenshot ${CMAKE_CURRENT_BINARY_DIR}/no/such/x.png)
  fleet_host_expect(bad_opacity 2 "--opacity: needs a number in (0, 1]" --opacity 0)
  fleet_host_expect(bad_budget 2 "--budget: needs a number in (0, 10000]" --budget 0)
  fleet_host_expect(bad_size 2 "--size: needs an integer" --size 1)
  fleet_host_expect(help 0 "usage: fleet-host;--field;--size;--volume;--series;--fps;--iso;--opacity;--stride;--budget;--frames;--screenshot;--slice;--pointer;Slice mode: S toggles it" --help)
  fleet_host_expect(bad_pointer 2 "--pointer" --pointer 3)
  fleet_host_expect(unknown_field 1 "teapot" --field teapot)
  fleet_host_expect(missing_volume 1 "no such file" --volume ${CMAKE_CURRENT_BINARY_DIR}/missing.vti)
  fleet_host_expect(not_a_volume 1 "not a VTK XML image data"
    --volume ${CMAKE_CURRENT_BINARY_DIR}/not_a_volume.vti)
  if(TARGET fleet_host_series)
    fleet_host_expect(series_with_slice 2 "--slice is not offered with --series"
      --series x.pvd --slice)
    fleet_host_expect(series_with_volume 2 "--series and --volume" --series x.pvd --volume y.vti)
    fleet_host_expect(missing_series 1 "missing_series.pvd"
      --series ${CMAKE_CURRENT_BINARY_DIR}/missing_series.pvd)
    fleet_host_expect(bad_fps 2 "--fps: needs a number in (0, 240]" --fps 0)
  endif()
endif()

# fleet-host's low-resolution strided view and poly data sink against vtkExtractVOI and
# vtkFlyingEdges3D (no display needed).
if(TARGET fleet_host_surface)
  fleet_add_test(test_host_surface SOURCES test_host_surface.cpp
    LIBS fleet_host_surface VTK::FiltersCore VTK::ImagingCore VTK::CommonDataModel)
  vtk_module_autoinit(TARGETS test_host_surface MODULES VTK::FiltersCore VTK::ImagingCore)
endif()
# fleet-host's series player: every surface against a fresh extraction of its step (no display).
if(TARGET fleet_host_series)
  fleet_add_test(test_host_series SOURCES test_host_series.cpp LIBS fleet_host_series fleet::data_gen)
endif()

# xvfb-run -a takes the first display number without a lock file, which two servers starting at
# once can both take (the second then fails to start): the tests that start one take turns.
if(FLEET_XVFB_RUN)
  get_property(fleet_render_tests DIRECTORY PROPERTY TESTS)
  set_tests_properties(${fleet_render_tests} PROPERTIES RESOURCE_LOCK fleet_xvfb_run)
endif()
