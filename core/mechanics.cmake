# Mechanical systems with unilateral contacts and the complementarity problem of their contact
# step. Included by core/CMakeLists.txt.
target_sources(hysim_core PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/src/mechanics/linear_mechanical_system.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/mechanics/contact_phase.cpp
)
