#pragma once
// One run of a catalogue model, as `hysim simulate` and Python's hysim.simulate() ask for it: the
// arguments as text (what the user typed, or what Python was given, numbers written with 17
// significant digits), checked against the model in one place, so that both front ends refuse the
// same input with the same message and run the same request.
//
//   SimulateInput in{.model = "bouncing-ball"};
//   in.solver = "event";
//   in.t_end = "3";
//   in.parameters = {"restitution=0.8"};
//   const SimulatePlan plan = plan_simulation(in);   // ArgumentError names the first problem
//   const RunReport run = run_simulation(plan);      // run.status, run.arc, run_json(run)
//
// Options are named as on the command line ("--h", "--t-end") in messages; Python's keywords are
// the same names without the dashes, with '_' for '-'.
#include <optional>
#include <string>
#include <vector>

#include "hysim/core/hybrid_automaton.hpp"
#include "hysim/solvers/event_driven.hpp"
#include "hysim/models/inclusion_model.hpp"
#include "hysim/models/mechanical_model.hpp"
#include "hysim/runs/model_arguments.hpp"
#include "hysim/runs/run_report.hpp"
#include "hysim/runs/simulate_request.hpp"

namespace hysim::runs {

/// The arguments of one run; an empty optional is an option not given.
struct SimulateInput {
  std::string model;
  std::optional<std::string> solver;  ///< event, moreau, moreau-jean, hybrid; default: the model's
  std::optional<std::string> t_end, x0, rtol, atol, method, h, theta, gamma, law, output_interval, max_jumps, max_steps,
      max_held_contacts;
  std::vector<std::string> parameters;  ///< NAME=VALUE
  bool samples_wanted = false;          ///< the arc's samples are wanted (`--out`, or Python's arrays)
};

/// What kind of catalogue model a run is of: which solvers and options apply.
enum class ModelKind { hybrid, inclusion, mechanical, complementarity };
const char* kind_name(ModelKind kind);

/// A checked run, ready to go: the model found, its parameters and the request.
struct SimulatePlan {
  ModelKind kind;
  const models::HybridModelEntry* hybrid;  ///< the one entry of its kind; the others are null
  const models::InclusionModelEntry* inclusion;
  const models::MechanicalModelEntry* mechanical;
  const models::ComplementarityModelEntry* circuit;
  ParameterValues parameters;
  SimulateRequest request;
  std::vector<StateVariable> states;  ///< the built model's (the cradle's depend on a parameter)
};

/// Finds the model and checks every argument against it. Throws ArgumentError naming the first
/// problem (an unknown model, an option that does not apply to its solver, a number out of range).
SimulatePlan plan_simulation(const SimulateInput& input);

/// Runs the plan. A run that fails says so in its status (run.usable is false); a model that
/// refuses its initial state throws ArgumentError (naming --x0 when the state was given).
RunReport run_simulation(const SimulatePlan& plan);

/// A user's hybrid automaton (one built in Python, say) started as a catalogue automaton is run:
/// the input's options checked as for a hybrid model of these states (--x0 by their names,
/// required here: a user's automaton has no default state), the context at x0 (in initial_mode,
/// or the one mode x0 admits; with the input u(t) and its time scale where the automaton has
/// inputs) and the event-driven options (default_t_end without --t-end). The caller runs it, in
/// one piece (simulate_event_driven) or in many (EventDrivenSimulator), and reports it with
/// user_automaton_report.
struct UserAutomatonStart {
  Context context;
  EventDrivenOptions options;
  SimulateRequest request;
};
UserAutomatonStart start_user_automaton(const HybridAutomaton& automaton, const std::string& name, const std::vector<StateVariable>& states,
                                        const SimulateInput& input, double default_t_end,
                                        std::function<void(double, long, long)> progress = {}, double progress_interval_s = 2.0,
                                        const std::string& initial_mode = "", InputSignal signal = {}, double input_time_scale = 0.0);
/// The report of a run started by start_user_automaton, from its summary, context and arc so far.
RunReport user_automaton_report(const HybridAutomaton& automaton, const std::string& name, const std::vector<StateVariable>& states,
                                const UserAutomatonStart& start, const EventDrivenSummary& summary, const Context& ctx, HybridArc arc);

/// A user's Lur'e inclusion (from Python's numpy matrices, say) run as a catalogue inclusion:
/// --solver moreau (the default here) or event, the options checked as for an inclusion model of
/// these states, --x0 required. The report's model is model.name.
RunReport run_user_inclusion(const models::InclusionModel& model, const std::vector<StateVariable>& states, const SimulateInput& input,
                             std::function<void(double, long, long)> progress = {}, double progress_interval_s = 2.0);

/// A user's mechanical system (LinearMechanicalSystem from Python's matrices, say) run as a
/// catalogue mechanical model: --solver event (the default where every strategy applies),
/// moreau-jean or hybrid, the options checked as for a mechanical model of model.states, --x0
/// required. The report's model is model.name.
RunReport run_user_mechanical(const models::MechanicalModel& model, const SimulateInput& input,
                              std::function<void(double, long, long)> progress = {}, double progress_interval_s = 2.0);

}  // namespace hysim::runs
