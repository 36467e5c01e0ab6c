// The invariant check of the event-driven run (see invariant_check.hpp).
#include "invariant_check.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace hysim::detail {

InvariantCheck::InvariantCheck(const HybridAutomaton& automaton, double tolerance)
    : automaton_(automaton), tolerance_(tolerance) {
  int dim = 0;
  for (ModeId q = 0; q < automaton.mode_count(); ++q) dim = std::max(dim, automaton.mode(q).invariant_dim);
  values_ = Vector::Zero(dim);
}

void InvariantCheck::check_values(ModeId q, double t, ConstVectorRef x, ModelCalls& calls, RunStop& stop) {
  const Mode& mode = automaton_.mode(q);
  auto c = values_.head(mode.invariant_dim);
  try {
    calls.input_at(t, calls.guard_input());
    mode.invariant(t, x, calls.guard_input(), c);
  } catch (...) {
    calls.record_exception();
    stop.stop(Termination::solver_failure, fmt::format("the invariant of mode '{}' threw at t = {:.17g}", mode.name, t));
    return;
  }
  for (int k = 0; k < mode.invariant_dim; ++k) {
    if (std::isnan(c[k])) {
      stop.stop(Termination::non_finite_state,
                fmt::format("the invariant of mode '{}' returned NaN in component {} at t = {:.17g}", mode.name, k, t));
      return;
    }
    if (!(c[k] >= -tolerance_)) {
      stop.stop(Termination::left_invariant,
                fmt::format("the state left the invariant of mode '{}' (component {} = {:.6g} < 0) at t = {:.17g} "
                            "without a transition firing",
                            mode.name, k, c[k], t));
      return;
    }
  }
}

}  // namespace hysim::detail
