# hysim::time_stepping - Moreau-type time-stepping for Lur'e differential inclusions, and
# Moreau–Jean time-stepping for mechanical systems with impacts, and time-stepping for linear
# complementarity systems.
hysim_add_library(time_stepping
  src/moreau.cpp
  src/moreau_options.cpp
  src/moreau_sparse_step.cpp
  src/band_lu.cpp
  src/moreau_recorders.cpp
  src/moreau_jean.cpp
  src/complementarity_stepping.cpp
)
target_link_libraries(hysim_time_stepping PUBLIC hysim::core)
