# Each solver family is its own library in its own folder; all depend on hysim::core only.
#   event_driven  -> hysim::event_driven  (SUNDIALS CVODE with root-finding)
#   time_stepping -> hysim::time_stepping (Moreau-type schemes for differential inclusions)
#   sdp           -> hysim::sdp           (semidefinite programs through CSDP)
foreach(family event_driven time_stepping sdp)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${family}/CMakeLists.txt)
    add_subdirectory(${family})
  endif()
endforeach()
