// What a flow of the event-driven run starts with (see flow_start.hpp).
#include "flow_start.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace hysim::detail {

FlowStart::FlowStart(const HybridAutomaton& automaton, const GuardTable& table)
    : automaton_(automaton),
      table_(table),
      masks_(static_cast<std::size_t>(table.root_count())),
      warned_(automaton.transition_count(), 0) {
  pending_.reserve(static_cast<std::size_t>(table.root_count()) + automaton.transition_count());
}

void FlowStart::begin(ModeId q, double t, ConstVectorRef g, double band, std::vector<Crossing>& crossings) {
  const auto& layout = table_.components(q);
  const std::size_t first = crossings.size();
  for (std::size_t i = 0; i < layout.size(); ++i) {
    const double gi = g[static_cast<Eigen::Index>(i)];
    masks_[i] = Mask{};
    int pending_sign = 0;
    for (const auto& p : pending_)
      if (p.index_in_guard == layout[i].index_in_guard &&
          automaton_.transition(p.transition).name == automaton_.transition(layout[i].transition).name)
        pending_sign = p.post_sign;
    if (pending_sign != 0 && sign_of(gi) == pending_sign && std::abs(gi) > band) {
      crossings.push_back({static_cast<int>(i), t, pending_sign, false});  // crossed together with the last jump
    } else if (std::abs(gi) <= band) {
      const int side = pending_sign != 0 ? pending_sign : root_direction(layout[i].direction);
      masks_[i] = Mask{true, side};
    }
  }
  pending_.clear();
  for (std::size_t k = first; k < crossings.size(); ++k) {
    Crossing& c = crossings[k];
    c.rank = layout[static_cast<std::size_t>(c.component)].rank;
    c.transition = layout[static_cast<std::size_t>(c.component)].transition;
  }
}

void FlowStart::leave_pending(ModeId q, const std::vector<Crossing>& crossings, TransitionId fired) {
  const auto& layout = table_.components(q);
  pending_.clear();
  for (const auto& c : crossings) {
    if (c.component < 0) continue;  // a time-triggered instance not taken is due again in the target mode
    const GuardComponent& gc = layout[static_cast<std::size_t>(c.component)];
    if (gc.transition != fired) pending_.push_back({gc.transition, gc.index_in_guard, c.post_sign});
  }
}

bool FlowStart::any_masked(std::size_t count) const {
  for (std::size_t i = 0; i < count; ++i)
    if (masks_[i].active) return true;
  return false;
}

void FlowStart::probe_time_dependence(ModeId q, double t, ConstVectorRef x, ConstVectorRef g, ModelCalls& calls,
                                      VectorRef work, std::vector<std::string>& warnings) {
  const auto& layout = table_.components(q);
  bool all_warned = true;
  for (const auto& gc : layout) all_warned = all_warned && warned_[gc.transition];
  if (all_warned) return;
  const double t_probe = t + 1e-4 * std::max(1.0, std::abs(t));
  try {
    calls.input_at(t_probe, calls.guard_input());
    table_.evaluate(q, t_probe, x, calls.guard_input(), work);
  } catch (...) {
    return;
  }
  for (std::size_t i = 0; i < layout.size(); ++i) {
    const auto idx = static_cast<Eigen::Index>(i);
    const double a = g[idx];
    const double b = work[idx];
    const TransitionId id = layout[i].transition;
    if (warned_[id] || !std::isfinite(b)) continue;
    if (std::abs(b - a) > 64.0 * std::numeric_limits<double>::epsilon() * std::max({1.0, std::abs(a), std::abs(b)})) {
      warned_[id] = 1;
      warnings.push_back(fmt::format(
          "guard '{}' (mode '{}') changes with time at a fixed state, and no time scale is declared "
          "(Transition::time_scale, or Context::set_input(u, time_scale) for inputs): crossings between CVODE's "
          "guard samples may have been missed",
          automaton_.transition(id).name, automaton_.mode(q).name));
    }
  }
}

}  // namespace hysim::detail
