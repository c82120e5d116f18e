# Runs the layer check on the fixture: it must fail, name the three includes that break the
# order, and not name the two that follow it.
execute_process(COMMAND ${CMAKE_COMMAND} -DROOT=${FIXTURE} -P ${CHECK}
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
set(all "${out}${err}")
if(rc EQUAL 0)
  message(FATAL_ERROR "the layer check passed a tree that breaks the layer order:\n${all}")
endif()
foreach(expected
    "src/flying_edges/upward.cpp: includes interactive/session.h (layer interactive), which the core layer may not use"
    "src/core/upward.cpp: includes fleet/flying_edges.h (layer core), which the core_base layer may not use"
    "include/fleet/volume.h: includes <tbb/parallel_for.h>")
  string(FIND "${all}" "${expected}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "the layer check did not report '${expected}':\n${all}")
  endif()
endforeach()
foreach(allowed "src/smp/tbb.cpp" "src/interactive/session.h")
  string(FIND "${all}" "${allowed}" at)
  if(NOT at EQUAL -1)
    message(FATAL_ERROR "the layer check refused ${allowed}, which follows the order:\n${all}")
  endif()
endforeach()
