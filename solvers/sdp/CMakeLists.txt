# hysim::sdp - semidefinite programs (LMI problems described in hysim::core) solved with CSDP.
# CSDP is a private dependency: no CSDP type or header appears in the public API.
find_package(CSDP REQUIRED)
hysim_add_library(sdp
  src/csdp_problem.cpp
  src/csdp_session.cpp
  src/equality_elimination.cpp
  src/sdp_solver.cpp
)
target_link_libraries(hysim_sdp PUBLIC hysim::core PRIVATE CSDP::CSDP)
