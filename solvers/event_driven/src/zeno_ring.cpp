// Zeno detection of both event-driven solvers (see zeno_ring.hpp).
#include "zeno_ring.hpp"

#include <fmt/format.h>

#include <algorithm>

namespace hysim::detail {

ZenoRing::ZenoRing(int events, double window)
    : times_(static_cast<std::size_t>(std::max(events, 2)), 0.0), window_(window) {}

std::string ZenoRing::message(const char* what, double t, const HybridArc& arc) const {
  return fmt::format("Zeno behaviour: {} {} within {:.3g} time units (zeno_window = {:.3g}), ending at t = {:.17g}; cycle {}",
                     capacity(), what, t - oldest_, window_, t, describe_cycle(arc, capacity()));
}

std::string describe_cycle(const HybridArc& arc, std::size_t window) {
  const auto& events = arc.events();
  const std::size_t count = std::min(window, events.size());
  if (count == 0) return "(none)";
  const std::size_t first = events.size() - count;
  auto same = [&](std::size_t a, std::size_t b) {
    return events[a].from == events[b].from && events[a].to == events[b].to && events[a].label == events[b].label;
  };
  std::size_t period = count;
  for (std::size_t p = 1; p <= count / 2; ++p) {
    bool repeats = true;
    for (std::size_t k = first + p; k < events.size() && repeats; ++k) repeats = same(k, k - p);
    if (repeats) {
      period = p;
      break;
    }
  }
  std::string text = arc.mode_names()[events[events.size() - period].from];
  for (std::size_t k = events.size() - period; k < events.size(); ++k)
    text += fmt::format(" -[{}]-> {}", arc.labels()[events[k].label], arc.mode_names()[events[k].to]);
  return text;
}

}  // namespace hysim::detail
