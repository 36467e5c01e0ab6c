# hysim::pwl_exact - piecewise-linear systems under a sinusoidal input, propagated exactly between
# switches (matrix exponentials of the mode with the sine as an exosystem), switch times by a
# root-finder on the exact solution. Eigen only (its unsupported MatrixFunctions module).
hysim_add_library(pwl_exact
  src/pwl_exact.cpp
)
target_link_libraries(hysim_pwl_exact PUBLIC hysim::core)
