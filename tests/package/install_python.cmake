# Installs the build tree into a fresh prefix and imports the package fleet from there with the
# Python the wrapping is built for, with nothing but the installed folder on PYTHONPATH and not
# from the build or source tree. Arguments: -DBUILD_DIR= -DWORK_DIR= -DPYTHON= -DPACKAGE_DIR=
# (the package's folder relative to the prefix) -DCHECK= (python_installed.py) -DCLASSES=
# (tests/python/test_vtk_classes.py, run again on the installed package).
file(REMOVE_RECURSE "${WORK_DIR}")
file(MAKE_DIRECTORY "${WORK_DIR}")
function(run)
  execute_process(COMMAND ${ARGV} WORKING_DIRECTORY "${WORK_DIR}"
    RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "failed (${rc}): ${ARGV}\n${out}\n${err}")
  endif()
  message("${out}")
endfunction()
run(${CMAKE_COMMAND} --install "${BUILD_DIR}" --prefix "${WORK_DIR}/prefix")
if(NOT EXISTS "${WORK_DIR}/prefix/${PACKAGE_DIR}/fleet/__init__.py")
  message(FATAL_ERROR "cmake --install did not put the package fleet into ${PACKAGE_DIR}")
endif()
set(env ${CMAKE_COMMAND} -E env --unset=PYTHONHOME --unset=LD_LIBRARY_PATH
    "PYTHONPATH=${WORK_DIR}/prefix/${PACKAGE_DIR}")
run(${env} "${PYTHON}" "${CHECK}" "${WORK_DIR}/prefix" "${BUILD_DIR}")
run(${env} "${PYTHON}" "${CLASSES}")
