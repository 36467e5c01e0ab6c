#pragma once
// Figures read off a finished run, the same for both paradigms because both write a HybridArc:
// how long each mode was active, how often each component switched, when a signal settled, and
// the stick-slip limit cycle of a friction contact. (Comparing two runs: run_comparison.hpp.)
//
//   const auto shares = mode_durations(arc);            // {"mode1|mode2": 0.31, ...} [s]
//   long plant = count_events(arc, "plant.");          // events whose label starts with "plant."
//   long moved = component_switches(arc, 0);           // events that change the plant's mode
//   double ts = settling_time(t, e, 0.01);             // last time |e| > 1 % of its peak
//   double tn = settling_time_to_band(t, e, 2e-3);     // last time |e| > 2e-3 (a noise floor)
//   StickSlipCycle c = last_stick_slip_cycle(arc, friction);   // friction: the contact's map
//   if (c.complete) fmt::print("period {} s, stuck {} s\n", c.period_s, c.stick_duration_s);
//
// A mode name of a coupled run joins the component modes with '|' (couple()); a phase of a
// Moreau run joins the map components' regions with ',' (DiagonalMap::phase_names()).
//
// Non-finite samples are refused, never skipped: a diverged run must not look settled, so the
// settling times throw ArgumentError naming the first NaN or infinite sample.
#include <map>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "hysim/core/hybrid_arc.hpp"
#include "hysim/core/set_valued/scalar_set_valued_map.hpp"

namespace hysim {

/// Time spent in each mode over the arc's time span (first to last sample), by mode name; modes
/// never active are absent. Jumps take no time. Throws ArgumentError for an empty arc.
std::map<std::string, double> mode_durations(const HybridArc& arc);

/// The same, for one component of a product automaton: the `component`-th part of each
/// "a|b|c" mode name (split_product_mode's separator).
std::map<std::string, double> component_mode_durations(const HybridArc& arc, std::size_t component);

/// Number of events whose label starts with `label_prefix` ("" counts every event): who fired.
long count_events(const HybridArc& arc, std::string_view label_prefix);

/// Number of events at which the `component`-th part of the mode name (split at `separator`)
/// changes: whose mode moved. For couple()'s products this equals count_events(arc, "name.")
/// unless a component has a self-loop (an event that keeps its mode); for a Moreau run (',')
/// it counts the phase changes of one contact. Throws ArgumentError if a mode name has no such part.
long component_switches(const HybridArc& arc, std::size_t component, char separator = '|');

/// The settling time to an absolute band: the last time at which |value| exceeds `band`, so the
/// signal stays within [-band, band] from then on (times.front() if it never leaves the band).
/// For a noisy measured signal, whose error never falls below its noise floor, pass a band above
/// that floor. `times` is non-decreasing and as long as `values`. Throws ArgumentError for empty
/// or mismatched input, a negative or non-finite band, or a non-finite sample (named by index and time).
double settling_time_to_band(std::span<const double> times, std::span<const double> values, double band);

/// The settling time as hysim reports it (e.g. `hysim observe`): settling_time_to_band with the
/// band `fraction` of the peak |value| over the whole record. Throws as settling_time_to_band
/// does, and for `fraction` outside (0, 1).
double settling_time(std::span<const double> times, std::span<const double> values, double fraction = 0.01);

/// Stick phases of a friction contact, from the arc's modes: an interval [entry, exit] during
/// which the mode is a stick phase of `contact`, the contact's map, i.e. its name is the
/// ScalarSetValuedMap::region_name() of a set-valued point of that map ("stick" for a map with one
/// such point, "point0", "point1", ... or a map's own names for more). The map owns the names, so
/// a caller never spells one. With a `separator` the mode name is split there and its
/// `component`-th part is read: '|' for couple()'s product modes ("stick|slip+"), ',' for the
/// per-contact phases of a Moreau or per-contact event-driven arc ("stick,slip+", DiagonalMap).
/// Throws ArgumentError if the arc visits a mode whose name (part) is no region of `contact`: the
/// arc was not made with this map (or the component or separator is wrong), and reading it anyway
/// would report no stick phase at all.
struct StickInterval {
  double entry = 0.0;  ///< time of the first sample in the stick mode (the arc's start for a phase that starts the run)
  double exit = 0.0;  ///< the arc's end when still stuck there (then `closed` is false)
  bool closed = true;  ///< false: the arc ends in this stick phase, so `exit` is no slip entry
};
/// The stick phases of `contact` along `arc`, in time order (see StickInterval above).
std::vector<StickInterval> stick_intervals(const HybridArc& arc, const ScalarSetValuedMap& contact,
                                           std::size_t component = 0, char separator = '\0');

/// The last complete stick-slip cycle: between the entries of the last two closed stick phases
/// (period), and the duration of the first of those two phases (stick duration). A stick phase
/// that starts the run was not entered and begins no cycle. `component` and `separator` as for
/// stick_intervals.
struct StickSlipCycle {
  bool complete = false;       ///< false: fewer than two stick entries with the first one closed
  double period_s = 0.0;          ///< time between the entries of the last two entered stick phases [s]; 0 unless complete
  double stick_duration_s = 0.0;  ///< exit - entry of the first of those two stick phases [s]; 0 unless complete
  double cycle_start_s = 0.0;  ///< entry time of the cycle's stick phase
  /// Every stick entry time of the run, in time order, a phase that starts the run included; stick_exits holds the
  /// exits of the closed phases only, so it is one shorter when the run ends stuck.
  std::vector<double> stick_entries, stick_exits;  ///< every stick entry / exit time of the run
};
/// The last complete stick-slip cycle of `contact` along `arc` (see StickSlipCycle above).
StickSlipCycle last_stick_slip_cycle(const HybridArc& arc, const ScalarSetValuedMap& contact,
                                     std::size_t component = 0, char separator = '\0');

}  // namespace hysim
