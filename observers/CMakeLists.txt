# hysim::observers - observers built from a plant model plus a gain, and the LMI gain design.
# Depends on core and, for the design, sdp: no simulation solver.
file(GLOB_RECURSE HYSIM_OBSERVER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
list(REMOVE_ITEM HYSIM_OBSERVER_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/src/observer_experiment.cpp)
if(NOT HYSIM_OBSERVER_SOURCES)
  return()
endif()
hysim_add_library(observers ${HYSIM_OBSERVER_SOURCES})
target_link_libraries(hysim_observers PUBLIC hysim::core)
if(TARGET hysim::sdp)
  target_link_libraries(hysim_observers PUBLIC hysim::sdp)
endif()

# hysim::observer_experiments - a plant and its observer run side by side
# (observer_experiment.hpp): the one part of observers/ that runs the simulation solvers.
if(TARGET hysim::event_driven AND TARGET hysim::time_stepping)
  hysim_add_library(observer_experiments src/observer_experiment.cpp)
  target_link_libraries(hysim_observer_experiments PUBLIC hysim::observers hysim::event_driven hysim::time_stepping)
endif()
