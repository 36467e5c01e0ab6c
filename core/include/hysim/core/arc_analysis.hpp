#pragma once
// Figures read off a finished run, the same for both paradigms because both write a HybridArc:
// how long each mode was active, how often each component switched, when a signal settled, and
// the stick-slip limit cycle of a friction contact.
//
//   const auto shares = mode_durations(arc);            // {"mode1|mode2": 0.31, ...} [s]
//   long plant = count_events(arc, "plant.");          // events whose label starts with "plant."
//   double ts = settling_time(t, e, 0.01);             // last time |e| > 1 % of its peak
//   StickSlipCycle c = last_stick_slip_cycle(arc, "stick");
//   if (c.complete) fmt::print("period {} s, stuck {} s\n", c.period_s, c.stick_duration_s);
#include <map>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "hysim/core/hybrid_arc.hpp"

namespace hysim {

/// Time spent in each mode over the arc's time span (first to last sample), by mode name; modes
/// never active are absent. Jumps take no time. Throws ArgumentError for an empty arc.
std::map<std::string, double> mode_durations(const HybridArc& arc);

/// The same, for one component of a product automaton: the `component`-th part of each
/// "a|b|c" mode name (split_product_mode's separator).
std::map<std::string, double> component_mode_durations(const HybridArc& arc, std::size_t component);

/// Number of events whose label starts with `label_prefix` ("" counts every event).
long count_events(const HybridArc& arc, std::string_view label_prefix);

/// The last time at which |value| exceeds `fraction` of its peak |value| over the whole record:
/// the signal stays within that band from then on. `times` is increasing and as long as `values`.
/// This is the settling time as hysim reports it everywhere (e.g. `hysim observe`): a signal whose
/// only excursion beyond the band is its first sample has settling time times.front(). Throws ArgumentError for empty or mismatched input,
/// fraction outside (0, 1) or non-finite values.
double settling_time(std::span<const double> times, std::span<const double> values, double fraction = 0.01);

/// Stick phases of a friction contact, from the arc's modes: an interval [entry, exit] during
/// which the mode's name equals `stick_mode`. With a `separator` the name is split there and its
/// `component`-th part is compared: '|' for couple()'s product modes ("stick|slip+"), ',' for the
/// per-contact phases of a Moreau or per-contact event-driven arc ("stick,slip+", DiagonalMap).
struct StickInterval {
  double entry = 0.0;
  double exit = 0.0;  ///< the arc's end when still stuck there (then `closed` is false)
  bool closed = true;
};
std::vector<StickInterval> stick_intervals(const HybridArc& arc, std::string_view stick_mode,
                                           std::size_t component = 0, char separator = '\0');

/// The last complete stick-slip cycle: between the entries of the last two closed stick phases
/// (period), and the duration of the first of those two phases (stick duration). A stick phase
/// that starts the run was not entered and begins no cycle. `component` and `separator` as for
/// stick_intervals.
struct StickSlipCycle {
  bool complete = false;       ///< false: fewer than two stick entries with the first one closed
  double period_s = 0.0;
  double stick_duration_s = 0.0;
  double cycle_start_s = 0.0;  ///< entry time of the cycle's stick phase
  std::vector<double> stick_entries, stick_exits;  ///< every stick entry / exit time of the run
};
StickSlipCycle last_stick_slip_cycle(const HybridArc& arc, std::string_view stick_mode, std::size_t component = 0,
                                     char separator = '\0');

}  // namespace hysim
