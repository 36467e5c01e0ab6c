# Runs `${HYSIM} ${ARGS}` (ARGS a ;-list) and checks its EXACT exit code, and that stdout+stderr
# match EXPECT_REGEX (if given). Unlike WILL_FAIL, a crash or CLI11's own codes (104-114) fail it.
#   cmake -DHYSIM=... "-DARGS=simulate;no-such-model" -DEXPECT_CODE=2 "-DEXPECT_REGEX=unknown model" -P expect_exit.cmake
execute_process(COMMAND ${HYSIM} ${ARGS} OUTPUT_VARIABLE out ERROR_VARIABLE err RESULT_VARIABLE rc TIMEOUT 120)
if(NOT "${rc}" STREQUAL "${EXPECT_CODE}")
  message(FATAL_ERROR "hysim ${ARGS}: exit code ${rc}, expected ${EXPECT_CODE}\nstdout:\n${out}\nstderr:\n${err}")
endif()
if(DEFINED EXPECT_REGEX AND NOT "${out}${err}" MATCHES "${EXPECT_REGEX}")
  message(FATAL_ERROR "hysim ${ARGS}: output does not match '${EXPECT_REGEX}'\nstdout:\n${out}\nstderr:\n${err}")
endif()
