# LMI problem description and certificate helpers: Eigen only, no solver.
target_sources(hysim_core PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/src/lmi/affine_matrix.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/lmi/lmi_problem.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/lmi/eigen_checks.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/lmi/riccati.cpp
)
