# hysim::sdp - semidefinite programs (LMI problems described in hysim::core) solved with CSDP.
# CSDP is a private dependency: no CSDP type or header appears in the public API.
find_package(CSDP REQUIRED)
add_library(hysim_sdp
  src/csdp_problem.cpp
  src/csdp_session.cpp
  src/equality_elimination.cpp
  src/sdp_solver.cpp
)
add_library(hysim::sdp ALIAS hysim_sdp)
set_target_properties(hysim_sdp PROPERTIES EXPORT_NAME sdp OUTPUT_NAME hysim_sdp)
target_include_directories(hysim_sdp PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(hysim_sdp PUBLIC hysim::core PRIVATE CSDP::CSDP $<BUILD_INTERFACE:hysim_warnings>)
install(TARGETS hysim_sdp EXPORT hysimTargets)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
