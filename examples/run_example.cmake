# Runs one example and prints its report. ctest's PASS_REGULAR_EXPRESSION ignores the exit code,
# so a non-zero one (a crash, a sanitizer abort after the PASS line) is turned into a line that the
# test's FAIL_REGULAR_EXPRESSION matches.
#   cmake -DEXAMPLE=<executable> -P run_example.cmake
execute_process(COMMAND ${EXAMPLE} OUTPUT_VARIABLE out ERROR_VARIABLE err RESULT_VARIABLE rc)
message("${out}${err}")
if(NOT "${rc}" STREQUAL "0")
  message(FATAL_ERROR "example exited with code ${rc}")
endif()
