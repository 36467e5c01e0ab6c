# hysim::event_driven - hybrid automata on SUNDIALS CVODE with root-finding for the guards.
# CVODE types stay in src/; the public header is CVODE-free.
add_library(hysim_event_driven
  src/event_driven.cpp
  src/event_driven_options.cpp
  src/cvode_integrator.cpp
)
add_library(hysim::event_driven ALIAS hysim_event_driven)
set_target_properties(hysim_event_driven PROPERTIES EXPORT_NAME event_driven OUTPUT_NAME hysim_event_driven)
target_include_directories(hysim_event_driven PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(hysim_event_driven
  PUBLIC hysim::core
  PRIVATE SUNDIALS::cvode_shared SUNDIALS::nvecserial_shared SUNDIALS::sunmatrixdense_shared
          SUNDIALS::sunlinsoldense_shared $<BUILD_INTERFACE:hysim_warnings>)
install(TARGETS hysim_event_driven EXPORT hysimTargets)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
