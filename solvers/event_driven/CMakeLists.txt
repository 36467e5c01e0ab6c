# hysim::event_driven - hybrid automata on SUNDIALS CVODE with root-finding for the guards.
# CVODE types stay in src/; the public header is CVODE-free.
hysim_add_library(event_driven
  src/event_driven.cpp
  src/event_driven_options.cpp
  src/cvode_integrator.cpp
  src/contact_event_driven.cpp
)
target_link_libraries(hysim_event_driven
  PUBLIC hysim::core
  PRIVATE SUNDIALS::cvode_shared SUNDIALS::nvecserial_shared SUNDIALS::sunmatrixdense_shared
          SUNDIALS::sunlinsoldense_shared)
# Each keeps its run-time machinery in an anonymous namespace and holds it in a pimpl; inside a
# unity batch GCC sees those types as coming from an included file and warns (-Wsubobject-linkage).
# Both files are large, so a batch of their own costs little.
set_source_files_properties(src/event_driven.cpp src/contact_event_driven.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
