# hysim::time_stepping - Moreau-type time-stepping for Lur'e differential inclusions.
add_library(hysim_time_stepping
  src/moreau.cpp
  src/moreau_step.cpp
)
add_library(hysim::time_stepping ALIAS hysim_time_stepping)
set_target_properties(hysim_time_stepping PROPERTIES EXPORT_NAME time_stepping OUTPUT_NAME hysim_time_stepping)
target_include_directories(hysim_time_stepping PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(hysim_time_stepping PUBLIC hysim::core PRIVATE $<BUILD_INTERFACE:hysim_warnings>)
install(TARGETS hysim_time_stepping EXPORT hysimTargets)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
