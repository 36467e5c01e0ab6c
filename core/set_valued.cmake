# Set-valued maps, monotonicity, loop transformation, the stick/slip automaton builder and the
# Moreau step problem. Included by core/CMakeLists.txt.
target_sources(hysim_core PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/src/set_valued/scalar_set_valued_map.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/set_valued/piecewise_linear_maps.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/set_valued/stribeck_friction.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/set_valued/diagonal_map.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/set_valued/monotonicity.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/set_valued/sticking_contacts.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/set_valued/loop_transformation.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/set_valued/theta_split_map.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/set_valued/stick_slip_automaton.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/set_valued/moreau_step_problem.cpp
)
