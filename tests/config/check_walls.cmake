# Runs `chute walls --json [WALL]` and checks its exit code and output:
#   cmake -DEXE=... -DARGS="walls;--json;..." -DEXPECT_CODE=2 -DEXPECT_TEXT=... -P check_walls.cmake
#   cmake -DEXE=... -DARGS="walls;--json" -DEXPECT_CODE=0 -DSAME_AS=file.json -P check_walls.cmake
execute_process(COMMAND ${EXE} ${ARGS} RESULT_VARIABLE code ERROR_VARIABLE err OUTPUT_VARIABLE out)
if(NOT code STREQUAL "${EXPECT_CODE}")
  message(FATAL_ERROR "chute ${ARGS}: exit code ${code}, expected ${EXPECT_CODE}\n${err}")
endif()
if(DEFINED EXPECT_TEXT)
  string(FIND "${err}${out}" "${EXPECT_TEXT}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "chute ${ARGS}: output lacks '${EXPECT_TEXT}':\n${err}${out}")
  endif()
endif()
if(DEFINED SAME_AS)
  file(READ ${SAME_AS} committed)
  if(NOT out STREQUAL committed)
    message(FATAL_ERROR "chute ${ARGS} differs from ${SAME_AS}; regenerate it: "
                        "build/bin/chute walls --json > workflows/schemas/wall_grammar.json")
  endif()
endif()
