// The guard table of an automaton (see guard_table.hpp).
#include "guard_table.hpp"

#include <algorithm>

namespace hysim::detail {

GuardTable::GuardTable(const HybridAutomaton& automaton)
    : automaton_(automaton), root_count_(automaton.max_guard_dim()) {
  layouts_.resize(automaton.mode_count());
  timed_.resize(automaton.mode_count());
  directions_.assign(automaton.mode_count(), std::vector<int>(static_cast<std::size_t>(root_count_), 0));
  for (ModeId q = 0; q < automaton.mode_count(); ++q) {
    int offset = 0;
    int rank = 0;
    for (TransitionId id : automaton.transitions_from(q)) {
      const Transition& tr = automaton.transition(id);
      if (tr.time_triggered()) {
        timed_[q].push_back({id, rank++});
        continue;
      }
      for (int k = 0; k < tr.guard_dim; ++k) {
        layouts_[q].push_back({id, k, offset, tr.direction, rank});
        directions_[q][static_cast<std::size_t>(offset + k)] = root_direction(tr.direction);
      }
      offset += tr.guard_dim;
      ++rank;
    }
  }
  clock_of_.resize(automaton.transition_count());
  for (TransitionId id = 0; id < automaton.transition_count(); ++id) {
    clock_of_[id] = id;
    for (TransitionId other = 0; other < id; ++other)
      if (automaton.transition(other).name == automaton.transition(id).name) {
        clock_of_[id] = other;
        break;
      }
  }
}

double GuardTable::sampling_interval(ModeId q, double input_time_scale) const {
  double h = 0.0;
  auto take = [&h](double scale) {
    if (scale > 0.0) h = h > 0.0 ? std::min(h, scale) : scale;
  };
  if (layouts_[q].empty()) return 0.0;
  for (const auto& gc : layouts_[q]) take(automaton_.transition(gc.transition).time_scale);
  if (automaton_.input_dim() > 0) take(input_time_scale);
  return h;
}

}  // namespace hysim::detail
