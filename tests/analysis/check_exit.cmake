# Runs chute-analyze as a process and checks its exit code and that stderr names what broke:
#   cmake -DEXE=... -DARGS="a;b" -DEXPECT_CODE=2 -DEXPECT_TEXT=... -P check_exit.cmake
execute_process(COMMAND ${EXE} ${ARGS} RESULT_VARIABLE code ERROR_VARIABLE err OUTPUT_VARIABLE out)
if(NOT code STREQUAL "${EXPECT_CODE}")
  message(FATAL_ERROR "chute-analyze ${ARGS}: exit code ${code}, expected ${EXPECT_CODE}\n${err}")
endif()
string(FIND "${err}${out}" "${EXPECT_TEXT}" at)
if(at EQUAL -1)
  message(FATAL_ERROR "chute-analyze ${ARGS}: output lacks '${EXPECT_TEXT}':\n${err}${out}")
endif()
