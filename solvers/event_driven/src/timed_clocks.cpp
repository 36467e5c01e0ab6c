// The clocks of time-triggered transitions (see timed_clocks.hpp).
#include "timed_clocks.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace hysim::detail {

TimedClocks::TimedClocks(const HybridAutomaton& automaton, const GuardTable& table)
    : automaton_(automaton), table_(table), last_fired_(automaton.transition_count(), kNone) {}

void TimedClocks::reset() { std::fill(last_fired_.begin(), last_fired_.end(), kNone); }

long TimedClocks::next_instance(TransitionId id, double t, RunStop& stop) const {
  const Transition& tr = automaton_.transition(id);
  const double k_real = std::ceil((t - tr.phase) / tr.period);
  if (!(std::abs(k_real) < 4e15)) {
    stop.stop(Termination::solver_failure,
              fmt::format("time-triggered transition '{}': t = {:.17g} is {:.3g} periods from its phase; at most 4e15",
                          tr.name, t, k_real));
    return 0;
  }
  long k = static_cast<long>(k_real);
  if (instance_time(id, k) < t) ++k;  // rounding of the division
  if (instance_time(id, k - 1) >= t) --k;
  const long last = last_fired_[table_.clock_of(id)];
  return last == kNone ? k : std::max(k, last + 1);
}

double TimedClocks::next_due(ModeId q, double t, RunStop& stop) const {
  double next = std::numeric_limits<double>::infinity();
  for (const TimedTransition& tt : table_.timed(q)) {
    const long k = next_instance(tt.transition, t, stop);
    if (stop.stopped()) return next;
    next = std::min(next, instance_time(tt.transition, k));
  }
  return next;
}

void TimedClocks::add_due(ModeId q, double t, std::vector<Crossing>& crossings, RunStop& stop) const {
  for (const TimedTransition& tt : table_.timed(q)) {
    const long k = next_instance(tt.transition, t, stop);
    if (stop.stopped()) return;
    if (instance_time(tt.transition, k) == t) {
      Crossing c;
      c.time = t;
      c.rank = tt.rank;
      c.transition = tt.transition;
      c.instance = k;
      crossings.push_back(c);
    }
  }
}

}  // namespace hysim::detail
