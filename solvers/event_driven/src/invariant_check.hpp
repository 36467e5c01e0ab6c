#pragma once
// The invariant of the active mode, checked at t0 (a run never starts on the wrong dynamics) and
// at every step end: a component below -invariant_tolerance without a transition firing stops
// the run (left_invariant), NaN stops it as a non-finite state.
#include "hysim/core/hybrid_automaton.hpp"
#include "model_calls.hpp"
#include "run_summary.hpp"

namespace hysim::detail {

class InvariantCheck {
 public:
  InvariantCheck(const HybridAutomaton& automaton, double tolerance);
  /// Checks mode q's invariant at (t, x) (nothing for a mode without one); stops the run if violated.
  void check(ModeId q, double t, ConstVectorRef x, ModelCalls& calls, RunStop& stop) {
    if (automaton_.mode(q).invariant) check_values(q, t, x, calls, stop);
  }

 private:
  void check_values(ModeId q, double t, ConstVectorRef x, ModelCalls& calls, RunStop& stop);
  const HybridAutomaton& automaton_;
  double tolerance_;
  Vector values_;
};

}  // namespace hysim::detail
