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

struct HybridImpactOptions {
  EventDrivenOptions event = {};       ///< event.t_end is the run's end time
  ImpactOptions impact = {};
  MoreauJeanOptions moreau_jean = {};  ///< h, theta, gamma, law, record_every (its t_end is not used)
  int quiet_steps = 20;                ///< Moreau–Jean steps without an active contact before handing back, >= 1
  int max_switches = 10000;            ///< the run stops (solver_failure) after this many switches
};

struct ParadigmSwitch {
  double t = 0.0;
  std::string from, to;  ///< "event", "moreau-jean"
  std::string reason;
};

struct HybridImpactSummary {
  Termination termination = Termination::not_run;
  std::string message = "simulate_impacts_hybrid was never called";
  double t_final = 0.0;
  long event_steps = 0;        ///< CVODE steps
  long moreau_jean_steps = 0;
  long impacts = 0;            ///< in both paradigms
  std::vector<ParadigmSwitch> switches;
  std::vector<ZenoAccumulation> accumulations;  ///< those the event-driven parts completed
  Vector q, v;                 ///< the final state
  std::vector<ContactPhase> phases;
  double wall_time_s = 0.0;

  bool ok() const { return termination == Termination::reached_end_time; }
  std::string brief_report() const;
};

/// Runs (q0, v0) from t0 to options.event.t_end, appending to `arc`. Throws ArgumentError /
/// ModelError as ImpactEventDriven and MoreauJeanStepper do, for quiet_steps < 1, and, before
/// anything runs, for a Moreau–Jean step longer than a declared input time scale.
HybridImpactSummary simulate_impacts_hybrid(const LinearMechanicalSystem& system, const Vector& q0, const Vector& v0,
                                            const HybridImpactOptions& options, HybridArc& arc, InputSignal input = {},
                                            double input_time_scale = 0.0, double t0 = 0.0);

}  // namespace hysim
