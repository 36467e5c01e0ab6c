#pragma once
// The guard table of an automaton, built once per run: for every mode, which transition and
// component each CVODE root function stands for, in priority order, and the time-triggered
// transitions that leave it. CVODE sees max_guard_dim() root functions in every mode; a mode
// with fewer guard components leaves the rest unused.
#include <vector>

#include "hysim/core/hybrid_automaton.hpp"

namespace hysim::detail {

// Where one root function of a mode comes from.
struct GuardComponent {
  TransitionId transition;
  int index_in_guard;  // component of that transition's guard vector
  int offset;          // first root index of that transition in the mode
  CrossingDirection direction;
  int rank;            // position in transitions_from(mode): priority order
};

// A time-triggered transition leaving a mode.
struct TimedTransition {
  TransitionId transition;
  int rank;
};

inline int sign_of(double v) { return (v > 0.0) - (v < 0.0); }

inline bool crosses(CrossingDirection direction, double before, double after) {
  switch (direction) {
    case CrossingDirection::rising: return before < 0.0 && after >= 0.0;
    case CrossingDirection::falling: return before > 0.0 && after <= 0.0;
    case CrossingDirection::either: return (before < 0.0 && after >= 0.0) || (before > 0.0 && after <= 0.0);
  }
  return false;
}

// CVODE's root direction: +1 rising, -1 falling, 0 either; also the side a guard fires on.
inline int root_direction(CrossingDirection direction) {
  switch (direction) {
    case CrossingDirection::rising: return 1;
    case CrossingDirection::falling: return -1;
    case CrossingDirection::either: return 0;
  }
  return 0;
}

class GuardTable {
 public:
  explicit GuardTable(const HybridAutomaton& automaton);

  int root_count() const { return root_count_; }
  const std::vector<GuardComponent>& components(ModeId q) const { return layouts_[q]; }
  const std::vector<TimedTransition>& timed(ModeId q) const { return timed_[q]; }
  const int* directions(ModeId q) const { return directions_[q].data(); }
  /// The clock of a time-triggered transition: the first transition of its name. One lifted to
  /// many modes (a product of coupled automata) is one clock, whose instances fire once.
  TransitionId clock_of(TransitionId id) const { return clock_of_[id]; }

  /// The guards of mode q at (t, x, u), in component order, into g. Exceptions of the model pass.
  void evaluate(ModeId q, double t, ConstVectorRef x, ConstVectorRef u, VectorRef g) const {
    int offset = 0;
    for (TransitionId id : automaton_.transitions_from(q)) {
      const Transition& tr = automaton_.transition(id);
      if (tr.time_triggered()) continue;
      tr.guard(t, x, u, g.segment(offset, tr.guard_dim));
      offset += tr.guard_dim;
    }
  }

  /// The guard sampling interval h_q: the smallest declared time scale of q's guards and, if the
  /// system has inputs, of the input (0: none declared; also for a mode without guards).
  double sampling_interval(ModeId q, double input_time_scale) const;

 private:
  const HybridAutomaton& automaton_;
  int root_count_;
  std::vector<std::vector<GuardComponent>> layouts_;
  std::vector<std::vector<TimedTransition>> timed_;
  std::vector<std::vector<int>> directions_;
  std::vector<TransitionId> clock_of_;
};

}  // namespace hysim::detail
