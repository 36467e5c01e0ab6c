# Linear complementarity problems and the first-order linear complementarity systems built on
# them. Included by core/CMakeLists.txt.
target_sources(hysim_core PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/src/complementarity/lcp.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/complementarity/lemke.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/complementarity/linear_complementarity_system.cpp
)
