#pragma once
#include <string_view>

namespace hysim {

/// Why a run stopped. Every solver reports one of these in its Summary.
enum class Termination {
  not_run,             ///< the solver was never called with this summary
  reached_end_time,    ///< t_end reached
  jump_limit,          ///< Options::max_jumps transitions happened
  zeno,                ///< events accumulated (Zeno behaviour or chattering)
  left_invariant,      ///< the state left the active mode's invariant without a transition firing
  non_finite_state,    ///< NaN or Inf in the state, a flow, a guard or a reset
  solver_failure,      ///< the numerical integrator or step solver failed
  contact_limit,       ///< more contacts held at once than the solver was told to take (ImpactOptions::max_held_contacts)
};

/// The enumerator's name, as "reached_end_time"; "unknown" for a value outside the enumeration.
std::string_view to_string(Termination termination);

}  // namespace hysim
