# Debian's paraview-dev ships CMake export sets that name files of python3-paraview (its Python
# modules, pvpython), a package Fleet must not install: it removes python3-vtk9 and libvtk9-dev.
# With those files missing, find_package(ParaView) stops in the export set's file check. The
# plugin uses nothing of those sets, so when a set names a missing file its targets are declared
# here first, as empty imported targets (executables at their files when present): an export
# file whose targets all exist is skipped by design ("Protect against multiple inclusion").
#
# fleet_paraview_fill_package_gaps(<dir of paraview-config.cmake>)
function(fleet_paraview_fill_package_gaps dir)
  foreach(set_file IN ITEMS vtk/VTKPython-targets.cmake ParaViewPython-targets.cmake
                            ParaViewTools-targets.cmake)
    set(path "${dir}/${set_file}")
    if(NOT EXISTS "${path}")
      continue()
    endif()
    # The files the set's per-configuration files import, prefix resolved as theirs is.
    get_filename_component(set_dir "${path}" DIRECTORY)
    string(REGEX REPLACE "\\.cmake$" "" set_stem "${path}")
    file(GLOB config_files "${set_stem}-*.cmake")
    file(READ "${path}" set_text)
    # The set's own computation: its folder, up one level per "PATH" step.
    string(REGEX MATCHALL "get_filename_component\\(_IMPORT_PREFIX \"\\\${_IMPORT_PREFIX}\" PATH\\)"
      steps "${set_text}")
    set(prefix "${set_dir}")
    foreach(step IN LISTS steps)
      get_filename_component(prefix "${prefix}" DIRECTORY)
    endforeach()
    set(missing FALSE)
    foreach(config_file IN LISTS config_files)
      file(STRINGS "${config_file}" checks REGEX "list\\(APPEND _cmake_import_check_files_for_|_IMPORT_CHECK_FILES_FOR_")
      string(REGEX MATCHALL "\"\\\${_IMPORT_PREFIX}[^\"]*\"" imported "${checks}")
      foreach(file IN LISTS imported)
        string(REPLACE "\"" "" file "${file}")
        string(REPLACE "\${_IMPORT_PREFIX}" "${prefix}" file "${file}")
        if(NOT EXISTS "${file}")
          set(missing TRUE)
        endif()
      endforeach()
    endforeach()
    if(NOT missing)
      continue()
    endif()
    string(REGEX MATCH "foreach\\(_cmake_expected_target IN ITEMS ([^)]*)\\)" _ "${set_text}")
    string(REPLACE " " ";" targets "${CMAKE_MATCH_1}")
    string(REGEX MATCHALL "add_executable\\(([^ ]+) IMPORTED\\)" executables "${set_text}")
    list(TRANSFORM executables REPLACE "add_executable\\(([^ ]+) IMPORTED\\)" "\\1")
    message(STATUS "Fleet's ParaView plugin: ${set_file} names files that are not installed "
                   "(python3-paraview's); its targets are left empty")
    foreach(target IN LISTS targets)
      if(TARGET "${target}")
        continue()
      endif()
      if(target IN_LIST executables)
        add_executable("${target}" IMPORTED GLOBAL)
        string(REGEX REPLACE "^ParaView::" "" tool "${target}")
        if(EXISTS "${prefix}/bin/${tool}")
          set_property(TARGET "${target}" PROPERTY IMPORTED_LOCATION "${prefix}/bin/${tool}")
        endif()
      else()
        add_library("${target}" INTERFACE IMPORTED GLOBAL)
      endif()
    endforeach()
  endforeach()
endfunction()
