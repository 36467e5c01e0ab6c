#pragma once
// One simulation run as `hysim simulate` reports it, whichever paradigm ran it. Both paradigms fill
// the same fields, so the text summary and the JSON use the same words for the same figures:
//
//   status       why the run stopped (to_string(Termination))
//   final time   t at the end;  final mode: the mode (event-driven) or phase (Moreau) there
//   final state  NAME = value [unit] for each state entry
//   jumps        events in the arc (transitions, or phase changes for Moreau)
//   steps        integrator steps (CVODE internal steps, or Moreau steps)
//
// Paradigm-specific figures follow under "solver" (text) / in their own keys (JSON).
#include <nlohmann/json.hpp>
#include <iosfwd>
#include <string>
#include <vector>

#include "hysim/core/hybrid_arc.hpp"
#include "hysim/solvers/event_driven.hpp"
#include "hysim/runs/model_arguments.hpp"

namespace hysim::runs {

struct RunReport {
  std::string model;
  std::string solver;       ///< "event" or "moreau"
  std::string solver_text;  ///< e.g. "event-driven (CVODE bdf, rtol 1e-08, atol 1e-10)"
  std::string status;
  std::string message;
  bool usable = false;  ///< the run gives the documented outcome (exit 0); otherwise exit 1, no files written
  double t_final = 0.0;
  std::string final_mode;
  Vector final_state;
  long jumps = 0;
  long steps = 0;
  double wall_time_s = 0.0;
  std::vector<StateVariable> states;
  std::vector<ModelParameter> parameter_table;
  std::vector<double> parameters;
  Vector initial_state;
  std::vector<std::pair<std::string, std::string>> solver_figures;  ///< (label, value) lines under "solver"
  nlohmann::json extra = nlohmann::json::object();                ///< paradigm-specific JSON keys
  HybridArc arc;
};

/// Fills the paradigm-independent fields and the event-driven solver figures of `run` from one
/// event-driven run (the same for hybrid models and for inclusions run by their stick/slip
/// automaton). Zeno and the jump limit are findings about the model (usable), failures are not.
void fill_event_driven_report(RunReport& run, const EventDrivenSummary& summary, const HybridAutomaton& automaton,
                              const Context& ctx, double rtol, double atol);

/// The JSON object `simulate --json` prints.
nlohmann::json run_json(const RunReport& run);
/// The text summary `simulate` prints on stdout (events: the first and last ones if there are many).
std::string run_text(const RunReport& run);

/// Samples as CSV: t,j,mode,<state names>.
void write_samples_csv(std::ostream& out, const HybridArc& arc, const std::vector<StateVariable>& states);
/// Events as CSV: t,j,from,to,guard,<name>_minus...,<name>_plus...
void write_events_csv(std::ostream& out, const HybridArc& arc, const std::vector<StateVariable>& states);

}  // namespace hysim::runs
