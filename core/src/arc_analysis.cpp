#include "hysim/core/arc_analysis.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>

#include "hysim/core/coupling.hpp"
#include "hysim/core/errors.hpp"

namespace hysim {
namespace {

constexpr char kProductModeSeparator = '|';  // couple()'s product modes (split_product_mode)

// The `component`-th part of a mode name split at `separator` ('\0': the whole name).
std::string_view part_of(std::string_view name, std::size_t component, char separator, std::string_view caller) {
  if (separator == '\0') return name;
  std::string_view rest = name;
  for (std::size_t part = 0; part < component; ++part) {
    const std::size_t at = rest.find(separator);
    if (at == std::string_view::npos)
      throw ArgumentError(fmt::format("{}: mode '{}' has {} components split at '{}', so no component {}", caller, name,
                                      part + 1, separator, component));
    rest.remove_prefix(at + 1);
  }
  return rest.substr(0, rest.find(separator));
}

// The mode name of sample i, or, with a separator, its component's part of it.
std::string name_of(const HybridArc& arc, std::size_t i, std::size_t component, char separator) {
  return std::string(part_of(arc.mode_names().at(arc.mode(i)), component, separator, "arc analysis"));
}

// Same length, non-decreasing finite times, finite values: what every settling time needs.
void check_signal(std::span<const double> times, std::span<const double> values, std::string_view caller) {
  if (times.empty() || times.size() != values.size())
    throw ArgumentError(fmt::format("{}: {} times and {} values; need the same, non-zero number", caller, times.size(),
                                    values.size()));
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (!std::isfinite(values[i]) || !std::isfinite(times[i]))
      throw ArgumentError(fmt::format("{}: sample {} (t = {}, value = {}) is not finite; a diverged or failed run has no "
                                      "settling time",
                                      caller, i, times[i], values[i]));
    if (i > 0 && times[i] < times[i - 1])
      throw ArgumentError(fmt::format("{}: times decrease at sample {} ({} < {})", caller, i, times[i], times[i - 1]));
  }
}

double last_time_outside(std::span<const double> times, std::span<const double> values, double band) {
  for (std::size_t i = values.size(); i-- > 0;)
    if (std::abs(values[i]) > band) return times[i];
  return times.front();
}

template <class Name>
std::map<std::string, double> durations(const HybridArc& arc, Name name) {
  if (arc.empty()) throw ArgumentError("mode_durations: the arc has no samples");
  std::map<std::string, double> out;
  // Consecutive samples with the same jump index belong to one flow; a jump repeats the time.
  for (std::size_t i = 0; i + 1 < arc.size(); ++i) {
    if (arc.jump_index(i + 1) != arc.jump_index(i)) continue;
    out[name(i)] += arc.time(i + 1) - arc.time(i);
  }
  if (out.empty()) out[name(arc.size() - 1)] = 0.0;
  return out;
}

}  // namespace

std::map<std::string, double> mode_durations(const HybridArc& arc) {
  return durations(arc, [&](std::size_t i) { return arc.mode_names().at(arc.mode(i)); });
}

std::map<std::string, double> component_mode_durations(const HybridArc& arc, std::size_t component) {
  return durations(arc, [&](std::size_t i) { return name_of(arc, i, component, kProductModeSeparator); });
}

long count_events(const HybridArc& arc, std::string_view label_prefix) {
  long count = 0;
  for (std::size_t k = 0; k < arc.events().size(); ++k)
    if (std::string_view(arc.event_label(k)).starts_with(label_prefix)) ++count;
  return count;
}

long component_switches(const HybridArc& arc, std::size_t component, char separator) {
  long count = 0;
  const auto& names = arc.mode_names();
  for (const EventRecord& e : arc.events()) {
    const std::string_view before = part_of(names.at(e.from), component, separator, "component_switches");
    if (before != part_of(names.at(e.to), component, separator, "component_switches")) ++count;
  }
  return count;
}

double settling_time_to_band(std::span<const double> times, std::span<const double> values, double band) {
  check_signal(times, values, "settling_time_to_band");
  if (!(band >= 0.0 && std::isfinite(band)))
    throw ArgumentError(fmt::format("settling_time_to_band: band = {} must be finite and >= 0", band));
  return last_time_outside(times, values, band);
}

double settling_time(std::span<const double> times, std::span<const double> values, double fraction) {
  check_signal(times, values, "settling_time");
  if (!(fraction > 0.0 && fraction < 1.0))
    throw ArgumentError(fmt::format("settling_time: fraction = {} must lie in (0, 1)", fraction));
  double peak = 0.0;
  for (double v : values) peak = std::max(peak, std::abs(v));
  return last_time_outside(times, values, fraction * peak);
}

namespace {

// Per mode of the arc: is it a stick phase of `contact`? Only visited modes are read, and each
// must be a region of the map.
std::vector<char> stick_modes(const HybridArc& arc, const ScalarSetValuedMap& contact, std::size_t component,
                              char separator) {
  std::vector<std::string> names;
  for (int r = 0; r < contact.region_count(); ++r) names.push_back(contact.region_name(r));
  std::vector<char> visited(arc.mode_names().size(), 0), stuck(arc.mode_names().size(), 0);
  for (std::size_t i = 0; i < arc.size(); ++i) {
    const ModeId q = arc.mode(i);
    if (visited.at(q)) continue;
    visited[q] = 1;
    const std::string name = name_of(arc, i, component, separator);
    const auto at = std::find(names.begin(), names.end(), name);
    if (at == names.end())
      throw ArgumentError(fmt::format("stick phases of {}: the arc's mode '{}' (component {} of '{}') is no region of this "
                                      "map, whose regions are {}; pass the map the arc was made with, and the component "
                                      "and separator of its contact",
                                      contact.describe(), name, component, arc.mode_names()[q], fmt::join(names, ", ")));
    stuck[q] = ScalarSetValuedMap::is_stick_region(static_cast<int>(at - names.begin()));
  }
  return stuck;
}

}  // namespace

std::vector<StickInterval> stick_intervals(const HybridArc& arc, const ScalarSetValuedMap& contact, std::size_t component,
                                           char separator) {
  const std::vector<char> stick = stick_modes(arc, contact, component, separator);
  std::vector<StickInterval> out;
  bool stuck = false;
  for (std::size_t i = 0; i < arc.size(); ++i) {
    const bool now = stick[arc.mode(i)] != 0;
    if (now && !stuck) out.push_back({arc.time(i), arc.time(i), false});
    if (!now && stuck) {
      out.back().exit = arc.time(i);
      out.back().closed = true;
    }
    if (now) out.back().exit = arc.time(i);
    stuck = now;
  }
  return out;
}

StickSlipCycle last_stick_slip_cycle(const HybridArc& arc, const ScalarSetValuedMap& contact, std::size_t component,
                                     char separator) {
  StickSlipCycle cycle;
  const auto phases = stick_intervals(arc, contact, component, separator);
  for (const auto& p : phases) {
    cycle.stick_entries.push_back(p.entry);
    if (p.closed) cycle.stick_exits.push_back(p.exit);
  }
  // A stick phase that starts the run at t0 was not entered: it does not begin a cycle.
  std::vector<StickInterval> entered;
  for (const auto& p : phases)
    if (!(arc.size() > 0 && p.entry == arc.time(0))) entered.push_back(p);
  if (entered.size() < 2 || !entered[entered.size() - 2].closed) return cycle;
  const StickInterval& first = entered[entered.size() - 2];
  cycle.complete = true;
  cycle.cycle_start_s = first.entry;
  cycle.period_s = entered.back().entry - first.entry;
  cycle.stick_duration_s = first.exit - first.entry;
  return cycle;
}

}  // namespace hysim
