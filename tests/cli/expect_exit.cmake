# Runs EXE with ARGS (a CMake list) and fails unless it exits with EXPECT_STATUS and its output
# (stdout and stderr) contains EXPECT_OUTPUT. CTest alone can only check for zero/non-zero.
execute_process(COMMAND ${EXE} ${ARGS} RESULT_VARIABLE status OUTPUT_VARIABLE out
  ERROR_VARIABLE out)
if(NOT status STREQUAL "${EXPECT_STATUS}")
  message(FATAL_ERROR "${EXE} ${ARGS}: exit status ${status}, expected ${EXPECT_STATUS}\n${out}")
endif()
string(FIND "${out}" "${EXPECT_OUTPUT}" pos)
if(pos EQUAL -1)
  message(FATAL_ERROR "${EXE} ${ARGS}: output lacks '${EXPECT_OUTPUT}':\n${out}")
endif()
message(STATUS "ok: exit ${status}")
