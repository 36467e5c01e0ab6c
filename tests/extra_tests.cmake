# Tests that are not Catch2 executables.

# find_package(hysim) from another project: install into a scratch prefix, build the consumer.
add_test(NAME package_consumer
  COMMAND ${CMAKE_COMMAND}
    -DHYSIM_BINARY_DIR=${PROJECT_BINARY_DIR}
    -DCONSUMER_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/package_consumer
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/package_consumer
    -DBUILD_TYPE=$<CONFIG>
    -P ${CMAKE_CURRENT_SOURCE_DIR}/package_consumer/run.cmake)
set_tests_properties(package_consumer PROPERTIES TIMEOUT 600)

# The command line: JSON shape and exit codes.
add_test(NAME cli_simulate_json
  COMMAND ${CMAKE_COMMAND} -DHYSIM=$<TARGET_FILE:hysim> -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/simulate_json.cmake)
add_test(NAME cli_unknown_model COMMAND $<TARGET_FILE:hysim> simulate no-such-model)
set_tests_properties(cli_unknown_model PROPERTIES WILL_FAIL TRUE)

# Differential inclusions on the command line: both paradigms, the same phases.
add_test(NAME cli_inclusion_json
  COMMAND ${CMAKE_COMMAND} -DHYSIM=$<TARGET_FILE:hysim> -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/inclusion_json.cmake)
# The paper's m = -0.02 does not make its friction law (18) monotone; the computed m does.
add_test(NAME cli_monotonicity_paper_m COMMAND $<TARGET_FILE:hysim> monotonicity doris2008 --m -0.02)
set_tests_properties(cli_monotonicity_paper_m PROPERTIES PASS_REGULAR_EXPRESSION "with m = -0.02: .* is not monotone")
add_test(NAME cli_monotonicity_computed_m COMMAND $<TARGET_FILE:hysim> monotonicity doris2008)
set_tests_properties(cli_monotonicity_computed_m PROPERTIES PASS_REGULAR_EXPRESSION "with m = -0.0208[0-9]*: .* is monotone")

# The rotor's loop transformation: the paper's m = -0.02 leaves law (18) non-monotone, so the
# observer theorem does not apply and the design says so (exit 1); the exact m certifies the
# paper's gains.
add_test(NAME cli_design_rotor_paper_m_not_monotone
  COMMAND $<TARGET_FILE:hysim> design rotor --verify-paper --loop-slope paper)
set_tests_properties(cli_design_rotor_paper_m_not_monotone PROPERTIES WILL_FAIL TRUE)
add_test(NAME cli_design_rotor_exact_m COMMAND $<TARGET_FILE:hysim> design rotor --verify-paper)
