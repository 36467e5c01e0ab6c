#pragma once
// The differential inclusions `hysim simulate` knows by name, their parameters and state names,
// and how it runs them:
//   --solver moreau : Moreau time-stepping (after a loop transformation if the map is not monotone)
//   --solver event  : the stick/slip hybrid automaton of the same inclusion, on CVODE
// Both give the same RunReport (run_report.hpp); the JSON adds `phases` ({kind: "stick"|"slip",
// mode, t_start, t_end}) for both.
#include <functional>
#include <string>
#include <vector>

#include "hysim/solvers/event_driven.hpp"

#include "hysim/core/hybrid_automaton.hpp"
#include "hysim/models/inclusion_model.hpp"
#include "model_parameters.hpp"
#include "run_report.hpp"
#include "simulate_request.hpp"

namespace hysim::cli {

struct InclusionModelEntry {
  std::string name;
  std::string description;
  std::vector<ModelParameter> parameters;  ///< not the initial state: that is --x0
  std::vector<StateVariable> states;
  /// Throws ModelError for parameter values the model refuses.
  std::function<models::InclusionModel(const ParameterValues&)> build;
};

const std::vector<InclusionModelEntry>& inclusion_models();
/// nullptr if no inclusion model has this name.
const InclusionModelEntry* find_inclusion_model(const std::string& name);
/// "a, b": for error messages and help texts.
std::string inclusion_model_names();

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
