# hysim::core - the modelling vocabulary. Depends on Eigen, Boost.Graph (headers) and fmt only:
# no solver library may be linked here.
add_library(hysim_core
  src/crossing_direction.cpp
  src/hybrid_automaton.cpp
  src/context.cpp
  src/hybrid_arc.cpp
  src/lure_system.cpp
  src/piecewise_linear_system.cpp
  src/termination.cpp
  src/coupling.cpp
)
# Further parts of core (set-valued maps, ...) list their sources in their own file.
foreach(part set_valued lmi)
  include(${CMAKE_CURRENT_SOURCE_DIR}/${part}.cmake OPTIONAL)
endforeach()
add_library(hysim::core ALIAS hysim_core)
set_target_properties(hysim_core PROPERTIES EXPORT_NAME core OUTPUT_NAME hysim_core)
target_include_directories(hysim_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(hysim_core PUBLIC Eigen3::Eigen Boost::headers fmt::fmt PRIVATE $<BUILD_INTERFACE:hysim_warnings>)
target_compile_features(hysim_core PUBLIC cxx_std_20)
install(TARGETS hysim_core EXPORT hysimTargets)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
