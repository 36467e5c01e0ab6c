# Precompiled headers: Eigen, fmt and the standard headers almost every hysim file includes are
# parsed once per target instead of once per file (about 2 s of each file's compile time, so a
# fifth to a third of a from-scratch build). HYSIM_PRECOMPILED_HEADERS=OFF turns them off, e.g.
# to check that every file includes what it uses.
option(HYSIM_PRECOMPILED_HEADERS "Precompile the common headers of each target" ON)
set(HYSIM_COMMON_HEADERS <Eigen/Dense> <fmt/format.h> <algorithm> <cmath> <functional> <memory> <string> <vector>)

# hysim_precompile_headers(<target> [extra headers...]): the common headers (and any extra ones) as
# the target's precompiled header.
function(hysim_precompile_headers target)
  if(HYSIM_PRECOMPILED_HEADERS)
    target_precompile_headers(${target} PRIVATE ${HYSIM_COMMON_HEADERS} ${ARGN})
  endif()
endfunction()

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
  hysim_precompile_headers(hysim_${name})
  install(TARGETS hysim_${name} EXPORT hysimTargets)
  install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endfunction()
