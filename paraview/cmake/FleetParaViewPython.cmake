# ParaView's Python side, for the plugin's build and tests: Debian's python3-paraview (pvpython,
# the paraview Python package, and the wrapping hierarchy files of ParaView's VTK modules, which
# the plugin's client-server wrapping reads). The package cannot be installed next to Fleet's
# build (it removes python3-vtk9 and libvtk9-dev), so its archive is downloaded with apt-get and
# unpacked into the build tree, at the version of the installed paraview package.
#
# fleet_paraview_python(<root var>): sets <root var> to the unpacked package's root (with
# usr/bin/pvpython), FLEET_PARAVIEW_PYTHON_ROOT when given. Stops configure with the reason when
# the package cannot be had.
function(fleet_paraview_python out)
  set(root "${FLEET_PARAVIEW_PYTHON_ROOT}")
  if(NOT root)
    set(root "${CMAKE_BINARY_DIR}/paraview-python")
  endif()
  if(EXISTS "${root}/usr/bin/pvpython")
    set(${out} "${root}" PARENT_SCOPE)
    return()
  endif()
  find_program(FLEET_APT_GET apt-get)
  find_program(FLEET_DPKG_DEB dpkg-deb)
  find_program(FLEET_DPKG_QUERY dpkg-query)
  if(NOT FLEET_APT_GET OR NOT FLEET_DPKG_DEB OR NOT FLEET_DPKG_QUERY)
    message(FATAL_ERROR "Fleet's ParaView plugin needs python3-paraview's files unpacked (not "
      "installed): set FLEET_PARAVIEW_PYTHON_ROOT to a folder where its .deb was unpacked "
      "(dpkg-deb -x), or install apt-get and dpkg to fetch it.")
  endif()
  execute_process(COMMAND "${FLEET_DPKG_QUERY}" -W "-f=\${Version}" paraview
    OUTPUT_VARIABLE version RESULT_VARIABLE rc OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(NOT rc EQUAL 0 OR version STREQUAL "")
    message(FATAL_ERROR "Fleet's ParaView plugin: the paraview package is not installed "
      "(sudo apt-get install --no-install-recommends paraview-dev)")
  endif()
  set(deb_dir "${CMAKE_BINARY_DIR}/paraview-python-deb")
  file(REMOVE_RECURSE "${deb_dir}")
  file(MAKE_DIRECTORY "${deb_dir}")
  message(STATUS "Fleet's ParaView plugin: fetching python3-paraview ${version} into ${root}")
  execute_process(COMMAND "${FLEET_APT_GET}" -o APT::Sandbox::User=root download
                          "python3-paraview=${version}"
    WORKING_DIRECTORY "${deb_dir}" RESULT_VARIABLE rc OUTPUT_QUIET ERROR_VARIABLE err)
  file(GLOB deb "${deb_dir}/python3-paraview_*.deb")
  if(NOT rc EQUAL 0 OR NOT deb)
    message(FATAL_ERROR "Fleet's ParaView plugin: apt-get download python3-paraview=${version} "
      "failed (${err}). Unpack its .deb yourself and set FLEET_PARAVIEW_PYTHON_ROOT, or "
      "configure Fleet with -DFLEET_ENABLE_PARAVIEW=OFF.")
  endif()
  # Unpacked beside, then moved: an interrupted unpack never passes for a complete one.
  file(REMOVE_RECURSE "${root}.partial")
  execute_process(COMMAND "${FLEET_DPKG_DEB}" -x "${deb}" "${root}.partial" RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0 OR NOT EXISTS "${root}.partial/usr/bin/pvpython")
    message(FATAL_ERROR "Fleet's ParaView plugin: unpacking ${deb} failed")
  endif()
  file(REMOVE_RECURSE "${root}")
  file(RENAME "${root}.partial" "${root}")
  file(REMOVE_RECURSE "${deb_dir}")
  set(${out} "${root}" PARENT_SCOPE)
endfunction()

# fleet_paraview_use_unpacked_hierarchies(<root>): points every imported VTK module whose
# wrapping hierarchy file is missing (it is python3-paraview's) at that file under <root>.
function(fleet_paraview_use_unpacked_hierarchies root)
  get_property(targets DIRECTORY PROPERTY IMPORTED_TARGETS)
  foreach(target IN LISTS targets)
    get_property(hierarchy TARGET "${target}" PROPERTY INTERFACE_vtk_module_hierarchy)
    if(hierarchy AND NOT EXISTS "${hierarchy}" AND EXISTS "${root}${hierarchy}")
      set_property(TARGET "${target}" PROPERTY INTERFACE_vtk_module_hierarchy "${root}${hierarchy}")
    endif()
  endforeach()
endfunction()
