# Each solver family is its own library in its own folder; all depend on hysim::core only, except
# the strategy that combines two of them.
#   event_driven  -> hysim::event_driven  (SUNDIALS CVODE with root-finding)
#   time_stepping -> hysim::time_stepping (Moreau-type schemes for differential inclusions)
#   sdp           -> hysim::sdp           (semidefinite programs through CSDP)
#   pwl_exact     -> hysim::pwl_exact     (exact propagation of piecewise-linear systems)
#   impact_hybrid -> hysim::impact_hybrid (event-driven and Moreau–Jean impacts combined; needs both)
foreach(family event_driven time_stepping sdp pwl_exact impact_hybrid)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${family}/CMakeLists.txt)
    add_subdirectory(${family})
  endif()
endforeach()
