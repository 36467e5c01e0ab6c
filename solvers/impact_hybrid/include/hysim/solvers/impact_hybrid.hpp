#pragma once
// The hybrid strategy for mechanical systems with impacts: event-driven (ImpactEventDriven) while
// impacts are isolated, Moreau–Jean (MoreauJeanStepper) through an accumulation the event-driven
// solver cannot complete, and back to event-driven once the contacts have opened. One arc records
// the whole run (both paradigms name modes and events alike, contact_phase.hpp); every switch is
// logged with its time and reason.
//
//   HybridImpactOptions options;
//   options.event.t_end = 20.0;  options.moreau_jean.h = 1e-4;
//   HybridArc arc;
//   HybridImpactSummary s = simulate_impacts_hybrid(shaker.system, shaker.q0, shaker.v0, options, arc, shaker.input);
//   for (const ParadigmSwitch& w : s.switches) fmt::print("{} -> {} at t = {}: {}\n", w.from, w.to, w.t, w.reason);
//
// When it switches:
//   event -> moreau-jean: the event-driven run stopped at an accumulation (Termination::zeno: the
//     impacts piled up without the geometric sequence a Zeno completion needs, or completion is
//     off), or with more contacts held than impact.max_held_contacts (Termination::contact_limit:
//     many persistent contacts, which Moreau–Jean steps at the cost of one LCP), at the time of
//     the stop;
//   moreau-jean -> event: quiet_steps consecutive Moreau–Jean steps had no active contact (every
//     predicted gap open), checked every quiet_steps steps. The state is handed over as it is:
//     Moreau–Jean leaves a penetration of O(h), which the event-driven solver accepts up to its
//     make_state tolerance; a contact still penetrated beyond it keeps Moreau–Jean running.
// Any other stop of either solver ends the run with its termination and message.
#include <string>
#include <vector>

#include "hysim/core/hybrid_arc.hpp"
#include "hysim/solvers/impact_event_driven.hpp"
#include "hysim/solvers/moreau_jean.hpp"

namespace hysim {

/// Settings of simulate_impacts_hybrid(): those of both solvers and the rules for switching between them.
struct HybridImpactOptions {
  EventDrivenOptions event = {};       ///< event.t_end is the run's end time
  ImpactOptions impact = {};           ///< Zeno completion and max_held_contacts of the event-driven part (what makes it hand over)
  MoreauJeanOptions moreau_jean = {};  ///< h, theta, gamma, law, record_every (its t_end is not used)
  int quiet_steps = 20;                ///< Moreau–Jean steps without an active contact before handing back, >= 1
  int max_switches = 10000;            ///< the run stops (solver_failure) after this many switches
};

/// One hand-over between the paradigms during simulate_impacts_hybrid().
struct ParadigmSwitch {
  double t = 0.0;  ///< Time of the hand-over
  /// The paradigm left; `to` the one entered.
  std::string from, to;  ///< "event", "moreau-jean"
  /// Why: the event-driven stop message (to Moreau–Jean), or "no contact active for N steps" (back to event-driven).
  std::string reason;
};

/// The outcome of simulate_impacts_hybrid(): termination, final state, work of each paradigm and the switches.
struct HybridImpactSummary {
  Termination termination = Termination::not_run;  ///< reached_end_time, solver_failure (max_switches), or a solver's own stop
  /// "reached t_end", or the stopping solver's message prefixed "event-driven: " or "moreau-jean: ".
  std::string message = "simulate_impacts_hybrid was never called";
  double t_final = 0.0;        ///< Time of the final state
  long event_steps = 0;        ///< CVODE steps
  long moreau_jean_steps = 0;  ///< Moreau–Jean time steps, summed over all Moreau–Jean parts
  long impacts = 0;            ///< in both paradigms
  std::vector<ParadigmSwitch> switches;  ///< Every hand-over, in time order
  std::vector<ZenoAccumulation> accumulations;  ///< those the event-driven parts completed
  /// q: the final positions.
  Vector q, v;                 ///< the final state
  std::vector<ContactPhase> phases;  ///< Phase of each contact in the final state
  double wall_time_s = 0.0;    ///< wall-clock time of the whole call, in seconds

  /// True when the run reached options.event.t_end.
  bool ok() const { return termination == Termination::reached_end_time; }
  /// One line: termination, t_final, message, switches, impacts, CVODE and Moreau–Jean steps, accumulations, time.
  std::string brief_report() const;
};

/// Runs (q0, v0) from t0 to options.event.t_end, appending to `arc`. Throws ArgumentError /
/// ModelError as ImpactEventDriven and MoreauJeanStepper do, for quiet_steps < 1, and, before
/// anything runs, for a Moreau–Jean step longer than a declared input time scale.
HybridImpactSummary simulate_impacts_hybrid(const LinearMechanicalSystem& system, const Vector& q0, const Vector& v0,
                                            const HybridImpactOptions& options, HybridArc& arc, InputSignal input = {},
                                            double input_time_scale = 0.0, double t0 = 0.0);

}  // namespace hysim
