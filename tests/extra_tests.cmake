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
# Exact exit codes (0 success, 1 a run or design that did not succeed, 2 bad input); WILL_FAIL
# would pass on any non-zero code, a crash included. The table of bad inputs is cli_bad_input_test.
function(hysim_expect_exit name code regex)
  add_test(NAME ${name} COMMAND ${CMAKE_COMMAND} -DHYSIM=$<TARGET_FILE:hysim> "-DARGS=${ARGN}" -DEXPECT_CODE=${code}
                                "-DEXPECT_REGEX=${regex}" -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/expect_exit.cmake)
endfunction()
hysim_expect_exit(cli_unknown_model 2 "unknown model 'no-such-model'" simulate no-such-model)
hysim_expect_exit(cli_unknown_command 2 "unknown command 'frobnicate'" frobnicate)
hysim_expect_exit(cli_bouncing_ball_accumulation 0 "accumulation floor: t_inf = 4.0637" simulate bouncing-ball)
hysim_expect_exit(cli_thermostat_jump_limit 0 "status       jump_limit" simulate thermostat --max-jumps 3)
hysim_expect_exit(cli_thermostat_step_limit 1 "status       solver_failure" simulate thermostat --max-steps 5)

# Differential inclusions on the command line: both paradigms, the same phases.
add_test(NAME cli_inclusion_json
  COMMAND ${CMAKE_COMMAND} -DHYSIM=$<TARGET_FILE:hysim> -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/inclusion_json.cmake)
# The paper's m = -0.02 does not make its friction law (18) monotone; the computed m does. Either
# answer is a report, not a failure: exit 0, and a crash after the message fails.
hysim_expect_exit(cli_monotonicity_paper_m 0 "with m = -0.02: .* is not monotone" monotonicity doris2008 --m -0.02)
hysim_expect_exit(cli_monotonicity_computed_m 0 "with m = -0.0208[0-9]*: .* is monotone" monotonicity doris2008)

# The rotor's loop transformation: the paper's m = -0.02 leaves law (18) non-monotone, so the
# observer theorem does not apply and the design says so (exit 1); the exact m certifies the
# paper's gains.
hysim_expect_exit(cli_design_rotor_paper_m_not_monotone 1 "does NOT make it monotone" design rotor --verify-paper --loop-slope paper)
hysim_expect_exit(cli_design_rotor_exact_m 0 "" design rotor --verify-paper)
# hysim observe: bad input exits 2 with a message naming the culprit.
hysim_expect_exit(cli_observe_unknown_system 2 "unknown system 'pendulum'" observe pendulum)
hysim_expect_exit(cli_observe_bad_h 2 "--h" observe beam --h -1)
hysim_expect_exit(cli_observe_nan_h 2 "--h" observe rotor --h nan)
hysim_expect_exit(cli_observe_bad_mode 2 "--mode" observe beam --mode hybrid)
hysim_expect_exit(cli_observe_unreadable_gains 2 "cannot read" observe beam --gains ${CMAKE_CURRENT_SOURCE_DIR}/cli/data/no-such-file.json)
hysim_expect_exit(cli_observe_gains_wrong_shape 2 "gain 'L1' has 3 entries, expected 6x1" observe beam --gains ${CMAKE_CURRENT_SOURCE_DIR}/cli/data/beam_gains_wrong_shape.json)
hysim_expect_exit(cli_observe_rotor_gains_missing_K 2 "no gain 'K'" observe rotor --gains ${CMAKE_CURRENT_SOURCE_DIR}/cli/data/rotor_gains_no_K.json)
hysim_expect_exit(cli_observe_beam_short 0 "settling_time_s" observe beam --t-end 0.05)

# issue 10: hysim experiment / estimate / sweep end to end (exit codes, gains JSON re-check, log
# defects, sweep determinism across thread counts).
if(TARGET hysim::paper_experiments)
  find_program(HYSIM_ESTIMATE_MPIRUN NAMES mpirun mpiexec)
  set(_estimate_mpirun "")
  if(TARGET hysim::experiments_mpi AND HYSIM_ESTIMATE_MPIRUN AND NOT HYSIM_SANITIZE)
    set(_estimate_mpirun ${HYSIM_ESTIMATE_MPIRUN})
  endif()
  add_test(NAME cli_estimate_workflow
    COMMAND ${CMAKE_COMMAND} -DHYSIM=$<TARGET_FILE:hysim> -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/estimate_cli "-DMPIRUN=${_estimate_mpirun}"
            -P ${CMAKE_CURRENT_SOURCE_DIR}/experiments/estimate_cli.cmake)
  set_tests_properties(cli_estimate_workflow PROPERTIES TIMEOUT 120 PROCESSORS 2)
endif()

# A model callable written with the wrong signature fails to compile with one error that names
# the signature it must have (core/include/hysim/core/model_function.hpp). These test the
# compiler's diagnostics, which the sanitizers do not change: the Release suite runs them.
if(NOT HYSIM_SANITIZE)
set(_signature_includes "${PROJECT_SOURCE_DIR}/core/include|$<JOIN:$<TARGET_PROPERTY:Eigen3::Eigen,INTERFACE_INCLUDE_DIRECTORIES>,|>")
foreach(_case IN ITEMS "right_signatures|" "wrong_flow|a mode's flow is called as flow\\(double t, ConstVectorRef x, ConstVectorRef u, VectorRef xdot\\)"
                       "wrong_guard|a transition's guard is called as guard\\(double t" "wrong_input|an input signal is called as input\\(double t, VectorRef u\\)"
                       "copied_vector|copies it on every call .* take ConstVectorRef")
  string(REPLACE "|" ";" _parts "${_case}")
  list(GET _parts 0 _name)
  list(LENGTH _parts _n)
  set(_expect "")
  if(_n GREATER 1)
    list(GET _parts 1 _expect)
  endif()
  add_test(NAME core_signature_${_name}
    COMMAND ${CMAKE_COMMAND} -DCXX=${CMAKE_CXX_COMPILER} "-DINCLUDES=${_signature_includes}"
            -DSOURCE=${CMAKE_CURRENT_SOURCE_DIR}/core/signatures/${_name}.cpp "-DEXPECT=${_expect}"
            -P ${CMAKE_CURRENT_SOURCE_DIR}/core/signatures/expect_compile_error.cmake)
endforeach()
endif()
