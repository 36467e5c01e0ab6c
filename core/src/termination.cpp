#include "hysim/core/termination.hpp"

namespace hysim {

std::string_view to_string(Termination termination) {
  switch (termination) {
    case Termination::not_run: return "not_run";
    case Termination::reached_end_time: return "reached_end_time";
    case Termination::jump_limit: return "jump_limit";
    case Termination::zeno: return "zeno";
    case Termination::left_invariant: return "left_invariant";
    case Termination::non_finite_state: return "non_finite_state";
    case Termination::solver_failure: return "solver_failure";
    case Termination::contact_limit: return "contact_limit";
  }
  return "unknown";
}

}  // namespace hysim
