#pragma once
// How `hysim simulate` runs a differential inclusion of the catalogue (hysim/models/catalogue.hpp):
//   --solver moreau : Moreau time-stepping (after a loop transformation if the map is not monotone)
//   --solver event  : the stick/slip hybrid automaton of the same inclusion, on CVODE
// Both give the same RunReport (run_report.hpp); the JSON adds `phases` ({kind: "stick"|"slip",
// mode, t_start, t_end}) for both.
//
//   const InclusionModelEntry* belt = find_inclusion_model("belt-friction");
//   RunReport run = run_inclusion_model(*belt, belt->defaults(), request);
#include <string>

#include "hysim/solvers/event_driven.hpp"

#include "hysim/core/hybrid_automaton.hpp"
#include "hysim/models/inclusion_model.hpp"
#include "hysim/runs/model_arguments.hpp"
#include "hysim/runs/run_report.hpp"
#include "hysim/runs/simulate_request.hpp"

namespace hysim::runs {

/// Runs an inclusion model (the catalogue's or a user's) with request.solver ("moreau" or "event")
/// from model.x0; the report's model, states and parameters are the caller's to fill.
RunReport run_inclusion(const models::InclusionModel& model, const SimulateRequest& request);

/// Runs the model with request.solver. Throws ArgumentError / ModelError for bad input.
RunReport run_inclusion_model(const InclusionModelEntry& entry, const ParameterValues& parameters,
                              const SimulateRequest& request);

/// --out keeps the arc in memory until the run ends: a run that would record more samples than
/// this is refused up front (ArgumentError) instead of growing until it is killed.
inline constexpr double max_recorded_samples = 1e7;
void refuse_too_many_samples(double samples);

/// A fixed-step run of `scheme` ("Moreau", "Moreau-Jean") to t_end with step h: refuses one that
/// needs more than max_steps steps or (with --out) would record too many samples, and gives the
/// steps it needs and which of them to record (every k-th: round(--output-interval / h), 1
/// without an interval; 0 without --out, events only, so memory is bounded by the events).
struct SteppedRecording {
  double steps = 0.0;
  int record_every = 0;
};
SteppedRecording stepped_recording(const SimulateRequest& request, double t_end, double h, long max_steps, const char* scheme);

/// The event-driven options of a `simulate` request (tolerances, method, output grid, limits, and
/// progress lines on stderr), with `default_t_end` when the request gives none. The one place both
/// hybrid models and inclusions (their stick/slip automaton) take them from.
EventDrivenOptions event_driven_options(const SimulateRequest& request, double default_t_end);

/// The stick/slip automaton `--solver event` runs (also what `hysim graph` draws).
HybridAutomaton stick_slip_automaton_of(const models::InclusionModel& model);

}  // namespace hysim::runs
