# Fleet's ParaView plugin in ParaView itself: pvpython (python3-paraview's, unpacked into the
# plugin's build tree by paraview/cmake/FleetParaViewPython.cmake), loading the plugin from an
# install tree of this build.
set(fleet_pv_python_root "${FLEET_PARAVIEW_BUILD_DIR}/paraview-python")
set(fleet_pv_install "${CMAKE_CURRENT_BINARY_DIR}/install")
set(fleet_pv_data "${CMAKE_CURRENT_BINARY_DIR}/data")
# Under an Xvfb server of its own (tests/paraview/run_with_display.sh) where rendering is needed.
find_program(FLEET_XVFB Xvfb)
set(fleet_pv_display "")
if(FLEET_XVFB)
  set(fleet_pv_display sh ${CMAKE_CURRENT_SOURCE_DIR}/run_with_display.sh)
endif()

# The install tree (the core libraries and the plugin, as a user gets them) and the inputs,
# written by Fleet's own command line: a scalar field, a CT-like head in NIfTI, a label map, a
# time series (.pvd).
add_test(NAME paraview.install
  COMMAND ${CMAKE_COMMAND} --install ${CMAKE_BINARY_DIR} --prefix ${fleet_pv_install})
add_test(NAME paraview.inputs
  COMMAND ${CMAKE_COMMAND} -E env FLEET=$<TARGET_FILE:fleet_cli> DATA=${fleet_pv_data}
          sh -c [[mkdir -p "$DATA" && "$FLEET" gen sphere --size 40 -o "$DATA/sphere.vti" && "$FLEET" gen shepp_logan --size 48 --type int16 -o "$DATA/head.nii" && "$FLEET" gen voronoi --size 48 --cells 12 -o "$DATA/labels.vti" && "$FLEET" gen sphere --steps 4 --size 32 --dt 0.5 -o "$DATA/series.pvd"]])
set_tests_properties(paraview.install PROPERTIES FIXTURES_SETUP paraview_install
  RESOURCE_LOCK fleet_install)
set_tests_properties(paraview.inputs PROPERTIES FIXTURES_SETUP paraview_inputs)

add_test(NAME paraview.plugin_against_paraview
  COMMAND ${fleet_pv_python_root}/usr/bin/pvpython
          ${CMAKE_CURRENT_SOURCE_DIR}/test_paraview_plugin.py
          ${fleet_pv_python_root}/usr/lib/python3/dist-packages
          ${fleet_pv_install}/${CMAKE_INSTALL_LIBDIR}/paraview-${FLEET_PARAVIEW_VERSION}/plugins/FleetFilters/FleetFilters.so
          ${FLEET_PARAVIEW_DIR}/../../paraview-${FLEET_PARAVIEW_VERSION}/plugins
          ${fleet_pv_data})
set_tests_properties(paraview.plugin_against_paraview PROPERTIES
  FIXTURES_REQUIRED "paraview_install;paraview_inputs"
  PASS_REGULAR_EXPRESSION "all checks passed"
  FAIL_REGULAR_EXPRESSION "FAIL "
  TIMEOUT 300)

# Rendered: Fleet's surface in a ParaView render view, the screenshot checked.
add_test(NAME paraview.screenshot_shows_the_surface
  COMMAND ${fleet_pv_display} ${fleet_pv_python_root}/usr/bin/pvpython
          ${CMAKE_CURRENT_SOURCE_DIR}/test_paraview_screenshot.py
          ${fleet_pv_python_root}/usr/lib/python3/dist-packages
          ${fleet_pv_install}/${CMAKE_INSTALL_LIBDIR}/paraview-${FLEET_PARAVIEW_VERSION}/plugins/FleetFilters/FleetFilters.so
          ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(paraview.screenshot_shows_the_surface PROPERTIES
  FIXTURES_REQUIRED paraview_install
  PASS_REGULAR_EXPRESSION "ok   screenshot"
  TIMEOUT 300)

# The README's other way in: PV_PLUGIN_PATH, and ParaView loads the plugin at start-up.
add_test(NAME paraview.plugin_path_loads_at_startup
  COMMAND ${CMAKE_COMMAND} -E env
          PV_PLUGIN_PATH=${fleet_pv_install}/${CMAKE_INSTALL_LIBDIR}/paraview-${FLEET_PARAVIEW_VERSION}/plugins/FleetFilters
          ${fleet_pv_python_root}/usr/bin/pvpython ${CMAKE_CURRENT_SOURCE_DIR}/test_plugin_path.py
          ${fleet_pv_python_root}/usr/lib/python3/dist-packages)
set_tests_properties(paraview.plugin_path_loads_at_startup PROPERTIES
  FIXTURES_REQUIRED paraview_install TIMEOUT 120)

# The ParaView application itself (its GUI, under Xvfb) imports the plugin from PV_PLUGIN_PATH at
# start-up, as its log says at verbosity 9, and exits.
find_program(FLEET_PARAVIEW_GUI paraview HINTS "${FLEET_PARAVIEW_DIR}/../../../../bin")
if(FLEET_PARAVIEW_GUI)
  add_test(NAME paraview.gui_imports_the_plugin
    COMMAND ${CMAKE_COMMAND} -E env
            PV_PLUGIN_PATH=${fleet_pv_install}/${CMAKE_INSTALL_LIBDIR}/paraview-${FLEET_PARAVIEW_VERSION}/plugins/FleetFilters
            ${fleet_pv_display} ${FLEET_PARAVIEW_GUI} --disable-registry --verbosity 9 --exit)
  set_tests_properties(paraview.gui_imports_the_plugin PROPERTIES
    FIXTURES_REQUIRED paraview_install TIMEOUT 120
    PASS_REGULAR_EXPRESSION "Importing plugin: \\*\\*FleetFilters\\*\\*")
endif()
