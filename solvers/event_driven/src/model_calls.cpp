// The automaton's functions as the event-driven run calls them (see model_calls.hpp).
#include "model_calls.hpp"

#include <fmt/format.h>

#include <cmath>
#include <utility>

#include "hysim/core/input.hpp"

namespace hysim::detail {

ModelCalls::ModelCalls(const HybridAutomaton& automaton, const GuardTable& guards, const Context& ctx)
    : automaton_(automaton),
      table_(guards),
      ctx_(ctx),
      u_(Vector::Zero(automaton.input_dim())),
      u_witness_(Vector::Zero(automaton.input_dim())) {}

void ModelCalls::detect_constant_input() {
  input_constant_ = false;
  if (automaton_.input_dim() == 0) {
    input_constant_ = true;
  } else if (!ctx_.input()) {
    u_.setZero();
    input_constant_ = true;
  } else if (const auto* c = ctx_.input().target<ConstantInput>(); c && c->value.size() == automaton_.input_dim()) {
    u_ = c->value;
    input_constant_ = true;
  }
  if (input_constant_) u_witness_ = u_;
}

int ModelCalls::record_non_finite_flow(ModeId q, double t, ConstVectorRef x, double value, Eigen::Index i) {
  const bool wild_iterate = !x.allFinite();
  try {
    callback_failure_ =
        fmt::format("the flow of mode '{}' returned {} in component {} at t = {:.17g} (its state argument {})",
                    automaton_.mode(q).name, value, i, t, wild_iterate ? "was not finite" : "was finite");
  } catch (...) {
    user_exception_ = std::current_exception();
    return -1;
  }
  return wild_iterate ? 1 : -1;
}

int ModelCalls::jacobian(ModeId q, double t, ConstVectorRef x, MatrixRef jac) {
  try {
    input_at(t, u_);
    automaton_.mode(q).jacobian(t, x, u_, jac);
    if (!jac.allFinite()) {
      callback_failure_ = fmt::format("the Jacobian of mode '{}' is not finite at t = {:.17g}", automaton_.mode(q).name, t);
      return 1;
    }
  } catch (...) {
    user_exception_ = std::current_exception();
    return -1;
  }
  return 0;
}

bool ModelCalls::record_non_finite_guard(ModeId q, double t, ConstVectorRef g, Eigen::Index i) {
  const GuardComponent& gc = table_.components(q)[static_cast<std::size_t>(i)];
  callback_failure_ = fmt::format("guard '{}' returned {} in component {} at t = {:.17g}",
                                  automaton_.transition(gc.transition).name, g[i], gc.index_in_guard, t);
  return false;
}

void ModelCalls::stop_for_failure(RunStop& stop) const {
  if (user_exception_) {
    stop.stop(Termination::solver_failure, "a model function threw an exception");
  } else {
    stop.stop(Termination::non_finite_state, callback_failure_.empty() ? "a model function failed" : callback_failure_);
  }
}

void ModelCalls::stop_for_integrator_failure(RunStop& stop, const std::string& cvode_failure) const {
  if (!callback_failure_.empty()) {
    stop_for_failure(stop);
  } else {
    stop.stop(Termination::solver_failure, cvode_failure);
  }
}

std::string describe_non_finite(ConstVectorRef x) {
  for (Eigen::Index i = 0; i < x.size(); ++i)
    if (!std::isfinite(x[i])) return fmt::format("{} in component {}", x[i], i);
  return "finite";
}

}  // namespace hysim::detail
