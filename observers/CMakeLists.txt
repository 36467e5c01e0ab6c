# hysim::observers - observers built from a plant model plus a gain, and the LMI gain design.
file(GLOB_RECURSE HYSIM_OBSERVER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
if(HYSIM_OBSERVER_SOURCES)
  add_library(hysim_observers ${HYSIM_OBSERVER_SOURCES})
  add_library(hysim::observers ALIAS hysim_observers)
  set_target_properties(hysim_observers PROPERTIES EXPORT_NAME observers OUTPUT_NAME hysim_observers)
  target_include_directories(hysim_observers PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(hysim_observers PUBLIC hysim::core PRIVATE $<BUILD_INTERFACE:hysim_warnings>)
  foreach(lib sdp time_stepping event_driven)
    if(TARGET hysim::${lib})
      target_link_libraries(hysim_observers PUBLIC hysim::${lib})
    endif()
  endforeach()
  install(TARGETS hysim_observers EXPORT hysimTargets)
  install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endif()
