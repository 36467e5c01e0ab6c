# hysim::event_driven - hybrid automata on SUNDIALS CVODE with root-finding for the guards.
# CVODE types stay in src/; the public header is CVODE-free. The first eight files (one unity
# batch) are the step loop of simulate_event_driven and what it calls per step, so that they are
# compiled together and can be inlined into each other. The CVODE wrapper is compiled on its
# own: in a batch with a solver's class (final) GCC devirtualizes the callbacks speculatively,
# which costs more than the virtual call.
hysim_add_library(event_driven
  src/event_driven_run.cpp
  src/step_scan.cpp
  src/model_calls.cpp
  src/guard_table.cpp
  src/flow_start.cpp
  src/run_summary.cpp
  src/output_grid.cpp
  src/invariant_check.cpp
  src/event_driven.cpp
  src/event_driven_options.cpp
  src/timed_clocks.cpp
  src/zeno_ring.cpp
  src/contact_model.cpp
  src/contact_event_driven.cpp
  src/impact_model.cpp
  src/impact_event_driven.cpp
  src/cvode_integrator.cpp
)
target_link_libraries(hysim_event_driven
  PUBLIC hysim::core
  PRIVATE SUNDIALS::cvode_shared SUNDIALS::nvecserial_shared SUNDIALS::sunmatrixdense_shared
          SUNDIALS::sunlinsoldense_shared)
set_source_files_properties(src/cvode_integrator.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
