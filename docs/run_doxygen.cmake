# Runs Doxygen on DOXYFILE and fails, listing them, on any warning in WARNINGS (the Doxyfile sets
# WARN_AS_ERROR = FAIL_ON_WARNINGS as well, so the `docs` target fails the same way).
execute_process(COMMAND ${DOXYGEN} ${DOXYFILE} RESULT_VARIABLE rc OUTPUT_QUIET ERROR_VARIABLE err)
file(READ ${WARNINGS} warnings)
if(NOT rc EQUAL 0 OR NOT warnings STREQUAL "")
  message(FATAL_ERROR "Doxygen: warnings (exit code ${rc}):\n${warnings}${err}")
endif()
get_filename_component(out ${WARNINGS} DIRECTORY)
message(STATUS "API reference: ${out}/html/index.html, no warnings")
