#pragma once
// What a flow starts with (at t0 and after every jump): which guard components start on zero and
// are masked from CVODE until the flow shows their side, which crossings left pending by the
// jump just taken fire at once, and, where no time scale is declared, a probe for guards that
// change with t at a fixed state (one warning per transition).
#include <vector>

#include "crossing.hpp"
#include "guard_table.hpp"
#include "model_calls.hpp"

namespace hysim::detail {

// A guard component that starts a flow on (or within guard_zero_band of) zero. It is hidden from
// CVODE (reported as exactly 0, which CVODE treats as inactive) until the flow shows on which side
// it moves: to its firing side (the transition is enabled at the start of the flow), or away.
struct Mask {
  bool active = false;
  int firing_side = 0;  // +1 / -1: fire if g moves to this side; 0: never fires from the mask
};

// A crossing found simultaneous with the one that fired, not yet consumed by a jump. It is matched
// in the target mode by transition name: the same guard leaving different modes is one guard (as
// in a product of coupled automata, where a component's transition is lifted to many modes).
struct PendingCrossing {
  TransitionId transition;
  int index_in_guard;
  int post_sign;
};

class FlowStart {
 public:
  FlowStart(const HybridAutomaton& automaton, const GuardTable& table);

  /// At a flow start at t in mode q with guard values g: masks the components within `band` of
  /// zero, and appends to `crossings` the pending ones already on their post-crossing side beyond
  /// the band (they fire at t). Consumes the pending crossings.
  void begin(ModeId q, double t, ConstVectorRef g, double band, std::vector<Crossing>& crossings);
  /// At a jump: the crossings simultaneous with the fired one (other transitions) stay pending.
  void leave_pending(ModeId q, const std::vector<Crossing>& crossings, TransitionId fired);
  void clear_pending() { pending_.clear(); }

  Mask& mask(std::size_t i) { return masks_[i]; }
  bool masked(std::size_t i) const { return masks_[i].active; }
  bool any_masked(std::size_t count) const;

  /// Warns (once per transition, into `warnings`) about a guard of q that changes with t at the
  /// fixed state x while no time scale is declared: its crossings can fall between samples
  /// unnoticed. One guard evaluation at (t + delta, x) into `work`, compared with g (the values at
  /// t); a failure there is not the run's, so it only skips the probe.
  void probe_time_dependence(ModeId q, double t, ConstVectorRef x, ConstVectorRef g, ModelCalls& calls, VectorRef work,
                             std::vector<std::string>& warnings);

 private:
  const HybridAutomaton& automaton_;
  const GuardTable& table_;
  std::vector<Mask> masks_;
  std::vector<PendingCrossing> pending_;
  std::vector<char> warned_;  // per transition: time-dependence warning given
};

}  // namespace hysim::detail
