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
#include "model_arguments.hpp"
#include "run_report.hpp"
#include "simulate_request.hpp"

namespace hysim::cli {

/// Runs the model with request.solver. Throws ArgumentError / ModelError for bad input.
RunReport run_inclusion_model(const InclusionModelEntry& entry, const ParameterValues& parameters,
                              const SimulateRequest& request);

/// --out keeps the arc in memory until the run ends: a run that would record more samples than
/// this is refused up front (ArgumentError) instead of growing until it is killed.
inline constexpr double max_recorded_samples = 1e7;
void refuse_too_many_samples(double samples);

/// The event-driven options of a `simulate` request (tolerances, method, output grid, limits, and
/// progress lines on stderr), with `default_t_end` when the request gives none. The one place both
/// hybrid models and inclusions (their stick/slip automaton) take them from.
EventDrivenOptions event_driven_options(const SimulateRequest& request, double default_t_end);

/// The stick/slip automaton `--solver event` runs (also what `hysim graph` draws).
HybridAutomaton stick_slip_automaton_of(const models::InclusionModel& model);

}  // namespace hysim::cli
