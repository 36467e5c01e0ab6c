# Mechanical systems with unilateral contacts: the linear and the Lagrangian description, and the
# contact phase names. Included by core/CMakeLists.txt.
target_sources(hysim_core PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/src/mechanics/linear_mechanical_system.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/mechanics/contact_phase.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/mechanics/lagrangian_system.cpp
)
