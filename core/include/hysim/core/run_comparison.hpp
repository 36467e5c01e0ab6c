#pragma once
// Comparing two runs of one system: two paradigms (Moreau against event-driven), two tolerances,
// or a run against a reference. Each question is answered from the two HybridArcs:
//  - how far apart the states are on a time grid (max_state_error), or at the end (final_state_error);
//  - which events correspond, by label and time, and which have no partner (match_events);
//  - at what rate a method's error falls with its step size (observed_order).
//
//   const StateError d = max_state_error(moreau_arc, reference_arc, grid, {.time_tolerance = 1e-6 * h});
//   const EventMatch m = match_events(moreau_arc, reference_arc, 20 * h);
//   if (!m.complete()) fmt::print("{} events missed, {} extra\n", m.unmatched_reference.size(), m.unmatched_run.size());
//   const ObservedOrder p = observed_order(steps, errors);   // p.fitted near 1 for backward Euler
//
// Non-finite states are refused with ArgumentError naming the arc and the time, never skipped: a
// diverged run must not look close to its reference.
#include <cstddef>
#include <limits>
#include <span>
#include <vector>

#include "hysim/core/hybrid_arc.hpp"

namespace hysim {

/// How max_state_error reads the two arcs at a grid time t.
struct StateErrorOptions {
  /// A sample whose time is within this of t counts as the arc's state at t. Each arc's state at
  /// t is its first such sample, so at a jump at t it is the state before the jump, x⁻. There is
  /// no interpolation: interpolating across a jump would blend x⁻ and x⁺, and between the steps
  /// of a fixed-step run it would add an error of its own. An arc must have a sample at every
  /// grid time (an event-driven run given output_times, a Moreau run on multiples of its step).
  double time_tolerance = 0.0;
  /// Grid times within this of an event of either arc are not compared. Where the two runs jump
  /// at slightly different times, a grid time between the two jumps compares states on opposite
  /// sides of a jump, and the difference is the jump's size, not the method's error. 0 compares
  /// every grid time (right for friction, where only the mode jumps and the state is continuous).
  double skip_near_events = 0.0;
};

/// The result of max_state_error: the largest state difference, where it is, and how many grid times went into it.
struct StateError {
  double max = 0.0;  ///< largest max-norm |x_run(t) - x_reference(t)| over the compared grid times
  double at = std::numeric_limits<double>::quiet_NaN();  ///< the grid time where it is reached (NaN: none compared)
  std::size_t compared = 0;  ///< grid times at which the two states were compared
  std::size_t skipped = 0;  ///< grid times left out by skip_near_events
};

/// The largest state difference between `run` and `reference` over the non-decreasing grid
/// `times`, read as StateErrorOptions says. Throws ArgumentError if the state dimensions differ,
/// an arc has no sample at a grid time, or a state read there is not finite.
StateError max_state_error(const HybridArc& run, const HybridArc& reference, std::span<const double> times,
                           const StateErrorOptions& options = {});

/// Max-norm difference of the two arcs' last samples (after a final jump, x⁺). Throws
/// ArgumentError for an empty arc, different state dimensions or a non-finite final state.
double final_state_error(const HybridArc& run, const HybridArc& reference);

/// Events of the two runs paired by label and time.
struct EventPair {
  std::size_t run = 0;        ///< index into run.events()
  std::size_t reference = 0;  ///< index into reference.events()
  double gap = 0.0;           ///< t_run - t_reference
};
/// The result of match_events: the event pairs and the events of either run without a partner.
struct EventMatch {
  std::vector<EventPair> pairs;                  ///< in the reference's order
  std::vector<std::size_t> unmatched_run;        ///< run events with no partner (extra events)
  std::vector<std::size_t> unmatched_reference;  ///< reference events with no partner (missed events)
  double max_gap = 0.0;         ///< largest |gap| over the pairs (0 when there are none)
  bool same_sequence = false;   ///< both logs list the same labels in the same order (times aside)
  /// True if every event of both runs has a partner: nothing missed, nothing extra.
  bool complete() const { return unmatched_run.empty() && unmatched_reference.empty(); }
};

/// Pairs the events of `run` with those of `reference` label by label, in time order: the
/// earliest unpaired events of one label on both sides pair when their times differ by at most
/// `time_tolerance`; otherwise the earlier of the two has no partner (no later event on the
/// other side can be closer to it). This pairs as many events as any order-keeping rule can.
/// With the default (infinite) tolerance the k-th event of a label pairs with the k-th of that
/// label on the other side, and the surplus of the longer side is unmatched. Throws
/// ArgumentError for a negative or NaN tolerance.
EventMatch match_events(const HybridArc& run, const HybridArc& reference,
                        double time_tolerance = std::numeric_limits<double>::infinity());

/// The observed order of convergence from errors at several step sizes.
struct ObservedOrder {
  double fitted = 0.0;           ///< least-squares slope of log(error) against log(h)
  std::vector<double> pairwise;  ///< log(e[k-1] / e[k]) / log(h[k-1] / h[k]) for k = 1 .. n-1
};
/// Throws ArgumentError for fewer than two points or different lengths, a step or error that is
/// not finite and > 0 (named by index: an error of 0 or NaN has no logarithm), or two successive
/// equal steps.
ObservedOrder observed_order(std::span<const double> h, std::span<const double> error);

}  // namespace hysim
