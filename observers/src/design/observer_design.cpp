#include "hysim/observers/observer_design.hpp"

#include <cmath>
#include <utility>

namespace hysim {

std::string_view to_string(DesignObjective objective) {
  switch (objective) {
    case DesignObjective::max_mu: return "max_mu";
    case DesignObjective::min_gain: return "min_gain";
    case DesignObjective::feasibility: return "feasibility";
    case DesignObjective::max_decay: return "max_decay";
  }
  return "unknown";
}

std::optional<DesignObjective> design_objective_from_string(std::string_view text) {
  if (text == "decay" || text == "max_decay") return DesignObjective::max_decay;
  if (text == "mu" || text == "nu" || text == "max_mu") return DesignObjective::max_mu;
  if (text == "gain" || text == "min_gain") return DesignObjective::min_gain;
  if (text == "feasible" || text == "feasibility") return DesignObjective::feasibility;
  return std::nullopt;
}

std::string_view to_string(DesignStatus status) {
  switch (status) {
    case DesignStatus::not_run: return "not_run";
    case DesignStatus::certified: return "certified";
    case DesignStatus::infeasible: return "infeasible";
    case DesignStatus::not_detectable: return "not_detectable";
    case DesignStatus::not_monotone: return "not_monotone";
    case DesignStatus::solver_failed: return "solver_failed";
    case DesignStatus::certificate_rejected: return "certificate_rejected";
  }
  return "unknown";
}

double ExponentialBound::squared_error_bound(double initial_squared_error, double t) const {
  return prefactor * initial_squared_error * std::exp(-rate * t);
}

ExponentialBound ExponentialBound::from_lyapunov(double lambda_min_P, double lambda_max_P, double alpha,
                                                 std::string derivation) {
  ExponentialBound bound;
  if (!(lambda_min_P > 0.0) || !(alpha > 0.0)) {
    bound.formula = "no bound: the certificate does not give a positive decay rate";
    return bound;
  }
  bound.prefactor = lambda_max_P / lambda_min_P;
  bound.rate = alpha;
  bound.formula = "e'e(t) <= prefactor * e'e(0) * exp(-rate * t), " + std::move(derivation);
  return bound;
}

}  // namespace hysim
