# hysim_add_library(<name> <sources...>): the one way a hysim library is declared.
# Creates target hysim_<name> with alias hysim::<name>, public headers in ./include, the project
# warnings, and installs both into the hysim package (export set hysimTargets).
function(hysim_add_library name)
  add_library(hysim_${name} ${ARGN})
  add_library(hysim::${name} ALIAS hysim_${name})
  set_target_properties(hysim_${name} PROPERTIES EXPORT_NAME ${name} OUTPUT_NAME hysim_${name})
  target_include_directories(hysim_${name} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_compile_features(hysim_${name} PUBLIC cxx_std_20)
  target_link_libraries(hysim_${name} PRIVATE $<BUILD_INTERFACE:hysim_warnings>)
  install(TARGETS hysim_${name} EXPORT hysimTargets)
  install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endfunction()
