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
