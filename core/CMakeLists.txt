# hysim::core - the modelling vocabulary. Depends on Eigen, Boost.Graph (headers) and fmt only:
# no solver library may be linked here.
hysim_add_library(core
  src/crossing_direction.cpp
  src/hybrid_automaton.cpp
  src/initial_mode.cpp
  src/context.cpp
  src/hybrid_arc.cpp
  src/lure_system.cpp
  src/lure_inclusion.cpp
  src/input.cpp
  src/piecewise_linear_system.cpp
  src/sign_switched_linear_system.cpp
  src/termination.cpp
  src/coupling.cpp
  src/arc_analysis.cpp
  src/run_comparison.cpp
)
# Further parts of core (set-valued maps, LMI descriptions, complementarity, mechanics) list their sources in their own file.
foreach(part set_valued lmi complementarity mechanics)
  include(${CMAKE_CURRENT_SOURCE_DIR}/${part}.cmake OPTIONAL)
endforeach()
target_link_libraries(hysim_core PUBLIC Eigen3::Eigen Boost::headers fmt::fmt)
