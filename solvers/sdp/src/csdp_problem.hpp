#pragma once
// Hands a ReducedProblem to CSDP's easy_sdp() and reads the result back. Internal to hysim::sdp.
#include <string>

#include "equality_elimination.hpp"

namespace hysim::sdp_detail {

struct CsdpOutcome {
  int return_code = -1;
  Vector w;  ///< CSDP's dual vector y, i.e. the reduced variables
  double primal_objective = 0.0;
  double dual_objective = 0.0;
  int blocks = 0;
};

/// Empty when CSDP can take the problem without calling exit(): at least one variable, every
/// variable in some block, every block square, symmetric and finite.
std::string validate_for_csdp(const ReducedProblem& problem);

/// Calls CSDP. Must run inside a CsdpSession, on a problem validate_for_csdp() accepted.
CsdpOutcome run_csdp(const ReducedProblem& problem);

}  // namespace hysim::sdp_detail
