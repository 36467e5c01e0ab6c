# The four paths a researcher takes, each written once against the public headers as a user
# outside the project would write it. Each program prints a short report, ends with a line
# "<name>: PASS ..." only when its own check holds and exits non-zero otherwise; ctest runs each
# (label "example") through run_example.cmake and passes it only with that line and exit code 0.
#
#   hybrid_model     a hybrid automaton of your own (modes, flows, invariants, guards, resets) on
#                    the event-driven CVODE solver, checked against its analytic switching times
#   lure_inclusion   a Lur'e inclusion with a set-valued law of your own, Moreau time-stepping,
#                    stick phases, checked against the analytic stopping time
#   pwl_observer     a bimodal PWL plant of your own, observer gains from the LMI design (CSDP),
#                    plant and observer run coupled, the error against the certified bound
#   paradigms        one inclusion run in every paradigm that applies (Moreau, the stick/slip
#                    automaton, the contact solver) and the runs compared
function(hysim_add_example name)
  add_executable(example_${name} ${name}.cpp)
  target_link_libraries(example_${name} PRIVATE ${ARGN} hysim_warnings)
  add_test(NAME example_${name}
    COMMAND ${CMAKE_COMMAND} -DEXAMPLE=$<TARGET_FILE:example_${name}> -P ${CMAKE_CURRENT_SOURCE_DIR}/run_example.cmake)
  set_tests_properties(example_${name} PROPERTIES
    LABELS example
    TIMEOUT 120
    PASS_REGULAR_EXPRESSION "(^|\n)${name}: PASS"
    FAIL_REGULAR_EXPRESSION "example exited with code|(^|\n)${name}: FAIL")
endfunction()

hysim_add_example(hybrid_model hysim::event_driven)
hysim_add_example(lure_inclusion hysim::time_stepping)
hysim_add_example(pwl_observer hysim::observers hysim::event_driven)
hysim_add_example(paradigms hysim::time_stepping hysim::event_driven)
