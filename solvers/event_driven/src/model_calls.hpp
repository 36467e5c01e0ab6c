#pragma once
// The automaton's functions (flow, Jacobian, guards, reset, invariant) as the event-driven run
// calls them: with the context's input u(t), and with failures recorded instead of thrown, since
// most calls come from inside CVODE's C frames. A constant input is read once per restart from
// the context instead of at every call: for small systems the std::function call of the input
// is a visible part of a step.
#include <cmath>
#include <exception>
#include <string>
#include <utility>

#include "guard_table.hpp"
#include "hysim/core/context.hpp"
#include "hysim/core/hybrid_automaton.hpp"
#include "run_summary.hpp"

namespace hysim::detail {

class ModelCalls {
 public:
  ModelCalls(const HybridAutomaton& automaton, const GuardTable& guards, const Context& ctx);

  /// Reads a constant input (ConstantInput, or none set) from the context; at every restart.
  void detect_constant_input();
  /// u(t) into `u`: flow_input() or guard_input(), which a constant input has filled already.
  void input_at(double t, VectorRef u) const {
    if (!input_constant_) ctx_.evaluate_input(t, u);
  }
  /// The input storage of flow and Jacobian calls, and that of every other call (guards, resets,
  /// invariants), kept apart so that a guard evaluation between two flow calls changes neither.
  Vector& flow_input() { return u_; }
  Vector& guard_input() { return u_witness_; }

  // A non-finite derivative at a non-finite trial iterate is recoverable (+1): CVODE retries with a
  // smaller step. At a finite state it is the model's answer, and the run stops (-1): retrying
  // would creep towards the point where the flow breaks with ever smaller steps.
  int flow(ModeId q, double t, ConstVectorRef x, VectorRef xdot) {
    try {
      input_at(t, u_);
      automaton_.mode(q).flow(t, x, u_, xdot);
    } catch (...) {
      user_exception_ = std::current_exception();
      return -1;
    }
    for (Eigen::Index i = 0; i < xdot.size(); ++i)
      if (!std::isfinite(xdot[i])) return record_non_finite_flow(q, t, x, xdot[i], i);
    return 0;
  }
  int jacobian(ModeId q, double t, ConstVectorRef x, MatrixRef jac);
  /// The guards of q at (t, x), unmasked, in component order; false (and why, recorded) when a
  /// guard threw or returned a non-finite value.
  bool guards(ModeId q, double t, ConstVectorRef x, VectorRef g) {
    try {
      input_at(t, u_witness_);
      table_.evaluate(q, t, x, u_witness_, g);
    } catch (...) {
      user_exception_ = std::current_exception();
      return false;
    }
    const auto count = static_cast<Eigen::Index>(table_.components(q).size());
    for (Eigen::Index i = 0; i < count; ++i)
      if (!std::isfinite(g[i])) return record_non_finite_guard(q, t, g, i);
    return true;
  }

  /// Records the exception being handled (a model function that threw outside a CVODE callback).
  void record_exception() { user_exception_ = std::current_exception(); }
  bool has_exception() const { return static_cast<bool>(user_exception_); }
  /// The exception a model function threw, once; the run rethrows it at the end of the call.
  std::exception_ptr take_exception() { return std::exchange(user_exception_, nullptr); }

  /// Stops the run for the failure recorded by the last failed call.
  void stop_for_failure(RunStop& stop) const;
  /// Stops the run after CVODE failed: for the model's failure if a callback recorded one.
  void stop_for_integrator_failure(RunStop& stop, const std::string& cvode_failure) const;

 private:
  int record_non_finite_flow(ModeId q, double t, ConstVectorRef x, double value, Eigen::Index i);
  bool record_non_finite_guard(ModeId q, double t, ConstVectorRef g, Eigen::Index i);

  const HybridAutomaton& automaton_;
  const GuardTable& table_;
  const Context& ctx_;
  bool input_constant_ = false;
  Vector u_, u_witness_;
  std::string callback_failure_;
  std::exception_ptr user_exception_;
};

/// "inf in component 2" for the first non-finite entry of x.
std::string describe_non_finite(ConstVectorRef x);

}  // namespace hysim::detail
