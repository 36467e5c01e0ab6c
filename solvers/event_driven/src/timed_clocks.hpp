#pragma once
// The clocks of time-triggered transitions: instance k of a transition fires at phase + k period
// (computed as such, never accumulated), once per clock (transitions of one name share a clock,
// whichever mode is active when an instance is due).
#include <limits>
#include <vector>

#include "crossing.hpp"
#include "guard_table.hpp"
#include "run_summary.hpp"

namespace hysim::detail {

class TimedClocks {
 public:
  TimedClocks(const HybridAutomaton& automaton, const GuardTable& table);

  /// No instance has fired (a run restarted from a context).
  void reset();
  double instance_time(TransitionId id, long k) const {
    const Transition& tr = automaton_.transition(id);
    return tr.phase + static_cast<double>(k) * tr.period;
  }
  /// The first instance k with phase + k period >= t that has not fired yet. Stops the run (and
  /// returns 0) for a t too many periods from the phase to count exactly.
  long next_instance(TransitionId id, double t, RunStop& stop) const;
  /// The earliest time >= t of an instance of q's time-triggered transitions not fired yet
  /// (+inf if none).
  double next_due(ModeId q, double t, RunStop& stop) const;
  /// Appends a crossing for every time-triggered transition of q due at t.
  void add_due(ModeId q, double t, std::vector<Crossing>& crossings, RunStop& stop) const;
  void fired(TransitionId id, long k) { last_fired_[table_.clock_of(id)] = k; }

 private:
  static constexpr long kNone = std::numeric_limits<long>::min();
  const HybridAutomaton& automaton_;
  const GuardTable& table_;
  std::vector<long> last_fired_;  // per clock: k of its last firing
};

}  // namespace hysim::detail
