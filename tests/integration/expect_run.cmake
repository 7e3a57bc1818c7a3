# Runs a command and checks its exit code and output: used by ctest for the programs' command-line
# behaviour. Variables: CMD (program and arguments separated by '|'), EXPECT_EXIT, EXPECT_OUTPUT (regex, optional),
# REJECT_OUTPUT (regex, optional), INPUT_FILE/INPUT_TEXT (optional: write INPUT_TEXT to INPUT_FILE first),
# CLEAN_DIR (optional: removed first, for programs that refuse to overwrite their output).
if(DEFINED CLEAN_DIR)
  file(REMOVE_RECURSE "${CLEAN_DIR}")
endif()
if(DEFINED INPUT_FILE)
  file(WRITE "${INPUT_FILE}" "${INPUT_TEXT}")
endif()
string(REPLACE "|" ";" CMD "${CMD}")
execute_process(COMMAND ${CMD} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err TIMEOUT 120)
set(all "${out}${err}")
message("${all}")
if(NOT rc STREQUAL "${EXPECT_EXIT}")
  message(FATAL_ERROR "exit code ${rc}, expected ${EXPECT_EXIT}")
endif()
if(DEFINED EXPECT_OUTPUT AND NOT all MATCHES "${EXPECT_OUTPUT}")
  message(FATAL_ERROR "output does not match: ${EXPECT_OUTPUT}")
endif()
if(DEFINED REJECT_OUTPUT AND all MATCHES "${REJECT_OUTPUT}")
  message(FATAL_ERROR "output must not match: ${REJECT_OUTPUT}")
endif()
