#pragma once
// Crossings found in a step and the rule that picks the one that fires: the earliest, and among
// crossings simultaneous with it (within twice the event time tolerance) the transition of the
// highest priority (declaration order in transitions_from; time-triggered and guarded alike).
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "hysim/core/hybrid_automaton.hpp"
#include "hysim/solvers/event_driven.hpp"

namespace hysim::detail {

// A crossing found in a step, already located in time. A due time-triggered instance is a
// Crossing too (component -1), so that one rule (rank) decides between it and simultaneous state
// events.
struct Crossing {
  int component = -1;  // layout index of the guard component; -1: a time-triggered instance
  double time = 0.0;
  int post_sign = 0;  // sign of g just after the crossing (for simultaneous crossings left pending)
  bool seen_by_cvode = false;
  int rank = 0;
  TransitionId transition = 0;
  long instance = 0;  // k of t = phase + k period (time-triggered only)
};

inline bool fires_before(const Crossing& a, const Crossing& b) {
  if (a.rank != b.rank) return a.rank < b.rank;
  return a.component < b.component;
}

/// The crossing that fires among simultaneous ones (non-empty).
inline const Crossing& winner(const std::vector<Crossing>& crossings) {
  const Crossing* best = &crossings.front();
  for (const auto& c : crossings)
    if (fires_before(c, *best)) best = &c;
  return *best;
}

/// The event time tolerance at t: options.event_time_tolerance, or CVODE's own, 100 ulp of
/// (|t| + |h|) for the last step size h.
inline double event_time_tolerance(const EventDrivenOptions& options, double t, double last_step) {
  if (options.event_time_tolerance > 0.0) return options.event_time_tolerance;
  return 100.0 * std::numeric_limits<double>::epsilon() * (std::abs(t) + std::abs(last_step));
}

/// Keeps only the earliest crossing (non-empty) and those within tolerance(earliest) of it, all
/// at the earliest time (never before `not_before`, the start of the flow). `scratch` has the room.
template <class Tolerance>
void keep_simultaneous(std::vector<Crossing>& crossings, std::vector<Crossing>& scratch, Tolerance&& tolerance,
                       double not_before) {
  double earliest = crossings.front().time;
  for (const auto& c : crossings) earliest = std::min(earliest, c.time);
  const double tol = tolerance(earliest);
  scratch.clear();
  for (const auto& c : crossings)
    if (c.time <= earliest + tol) scratch.push_back(c);
  crossings.assign(scratch.begin(), scratch.end());
  for (auto& c : crossings) c.time = std::max(earliest, not_before);
}

/// A time within rounding of t: 4 ulp of max(1, |t|).
inline double end_tolerance(double t) { return 4.0 * std::numeric_limits<double>::epsilon() * std::max(1.0, std::abs(t)); }

}  // namespace hysim::detail
