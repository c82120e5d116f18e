# Runs EXE with ARGS (a CMake list) and fails unless it exits with EXPECT_STATUS and its output
# (stdout and stderr) contains each of EXPECT_OUTPUT (a CMake list). CTest alone can only check
# for zero/non-zero.
execute_process(COMMAND ${EXE} ${ARGS} RESULT_VARIABLE status OUTPUT_VARIABLE out
  ERROR_VARIABLE out)
if(NOT status STREQUAL "${EXPECT_STATUS}")
  message(FATAL_ERROR "${EXE} ${ARGS}: exit status ${status}, expected ${EXPECT_STATUS}\n${out}")
endif()
foreach(expect IN LISTS EXPECT_OUTPUT)
  string(FIND "${out}" "${expect}" pos)
  if(pos EQUAL -1)
    message(FATAL_ERROR "${EXE} ${ARGS}: output lacks '${expect}':\n${out}")
  endif()
endforeach()
message(STATUS "ok: exit ${status}")
