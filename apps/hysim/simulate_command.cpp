// hysim simulate <model>: one run of a model, as a text summary (stdout), CSV files, or JSON.
//
// Every argument is checked before the run, and the output paths are reserved: a bad input exits
// with code 2 before any work is done, and a run that does not give its documented outcome
// (exit 1) writes no file.
#include <fmt/format.h>

#include <memory>
#include <optional>

#include "command_registry.hpp"
#include "hysim/core/errors.hpp"
#include "hysim/solvers/event_driven.hpp"
#include "complementarity_runs.hpp"
#include "inclusion_runs.hpp"
#include "mechanical_runs.hpp"
#include "model_arguments.hpp"
#include "output_file.hpp"
#include "run_report.hpp"
#include "strict_numbers.hpp"

namespace hysim::cli {
namespace {

// What the user typed, as text: numbers are converted strictly once the model (and so which
// options apply) is known.
struct SimulateArguments {
  std::string model;
  std::string solver = "event";
  std::string t_end, rtol, atol, method, h, theta, gamma, law, output_interval, max_jumps, max_steps, max_held_contacts, x0;
  std::vector<std::string> parameters;
  std::string samples_csv, events_csv;
  bool json = false;
};

struct SimulateOptions {
  CLI::Option *solver, *t_end, *x0, *rtol, *atol, *method, *h, *theta, *gamma, *law, *max_jumps, *max_steps, *max_held_contacts, *output_interval, *out,
      *events_out;
};

// The context of the run from x0; a refused x0 given by the user is reported as --x0's problem.
Context start_context(const HybridModelEntry& entry, const HybridAutomaton& automaton, const ParameterValues& parameters,
                      const Vector& x0, bool x0_given) {
  try {
    return entry.make_context(automaton, parameters, x0);
  } catch (const ArgumentError& e) {
    if (!x0_given) throw;
    throw ArgumentError(fmt::format("--x0: {}", e.what()));
  }
}

RunReport run_hybrid_model(const HybridModelEntry& entry, const ParameterValues& parameters, const SimulateRequest& request) {
  const HybridAutomaton automaton = entry.automaton(parameters);
  const Vector x0 = request.x0.value_or(entry.initial_state);
  Context ctx = start_context(entry, automaton, parameters, x0, request.x0.has_value());
  const EventDrivenOptions options = event_driven_options(request, entry.default_t_end);
  RunReport run;
  const EventDrivenSummary summary = simulate_event_driven(automaton, ctx, options, run.arc);
  run.model = entry.name;
  fill_event_driven_report(run, summary, automaton, ctx, request.rtol, request.atol);
  run.states = entry.states;
  run.parameter_table = entry.parameters;
  run.parameters = parameters.values();
  run.initial_state = x0;
  return run;
}

void refuse_if_given(const CLI::Option* option, const std::string& why) {
  if (option->count() > 0) throw ArgumentError(fmt::format("{} does not apply: {}", option->get_name(), why));
}

double positive(const CLI::Option* option, const std::string& text) {
  const double value = parse_real(option->get_name(), text);
  if (!(value > 0.0)) throw ArgumentError(fmt::format("{}: must be > 0, got {}", option->get_name(), text));
  return value;
}

// What kind of catalogue model a run is of: which solvers and options apply.
enum class ModelKind { hybrid, inclusion, mechanical, complementarity };

const char* kind_name(ModelKind kind) {
  switch (kind) {
    case ModelKind::hybrid: return "hybrid automaton";
    case ModelKind::inclusion: return "differential inclusion";
    case ModelKind::mechanical: return "mechanical model";
    case ModelKind::complementarity: return "complementarity system";
  }
  return "model";
}

double theta_in_range(const std::string& text) {
  const double theta = parse_real("--theta", text);
  if (!(theta >= 0.5 && theta <= 1.0)) throw ArgumentError(fmt::format("--theta: must be in [0.5, 1], got {}", text));
  return theta;
}

// Converts and checks the arguments for this model; throws ArgumentError naming the first problem.
SimulateRequest make_request(const SimulateArguments& args, const SimulateOptions& opt, ModelKind kind,
                             const std::vector<StateVariable>& states, const std::string& moreau_jean_only) {
  SimulateRequest request;
  request.solver = args.solver;
  if (!moreau_jean_only.empty()) {
    // Friction at a contact, or a nonlinear description: Moreau–Jean is the one strategy that
    // simulates it, and the default.
    if (opt.solver->count() && args.solver != "moreau-jean")
      throw ArgumentError(fmt::format("--solver {}: {}: use --solver moreau-jean (the default for it)", args.solver, moreau_jean_only));
    request.solver = "moreau-jean";
  }
  if (kind == ModelKind::complementarity) {
    // A circuit has one paradigm, time-stepping: it is the default, and --solver event is refused.
    if (opt.solver->count() && args.solver != "moreau")
      throw ArgumentError(fmt::format("--solver {}: '{}' is a complementarity system (a circuit with ideal diodes), which runs by "
                                      "time-stepping only: use --solver moreau (the default for it)",
                                      args.solver, args.model));
    request.solver = "moreau";
  }
  if (kind != ModelKind::inclusion && kind != ModelKind::complementarity && request.solver == "moreau")
    throw ArgumentError(fmt::format("--solver moreau needs a differential inclusion ({}) or a complementarity system ({}); '{}' is a {}{}",
                                    models::inclusion_model_names(), models::complementarity_model_names(), args.model, kind_name(kind),
                                    kind == ModelKind::mechanical ? ": use --solver moreau-jean" : ""));
  if (kind != ModelKind::mechanical && (request.solver == "moreau-jean" || request.solver == "hybrid"))
    throw ArgumentError(fmt::format("--solver {} needs a mechanical model ({}); '{}' is a {}", request.solver, models::mechanical_model_names(),
                                    args.model, kind_name(kind)));
  const bool stepping = request.solver == "moreau" || request.solver == "moreau-jean";
  if (request.solver == "hybrid") {
    // Both paradigms run: CVODE's options and the Moreau–Jean scheme's apply.
    refuse_if_given(opt.law, "it sets the Moreau scheme of an inclusion, and --solver hybrid runs a mechanical model");
    if (opt.h->count()) request.h = positive(opt.h, args.h);
    if (opt.theta->count()) request.theta = theta_in_range(args.theta);
    if (opt.gamma->count()) {
      request.gamma = parse_real("--gamma", args.gamma);
      if (!(request.gamma >= 0.0 && request.gamma <= 1.0)) throw ArgumentError(fmt::format("--gamma: must be in [0, 1], got {}", args.gamma));
    }
  }
  if (stepping) {
    const std::string why = fmt::format("it sets CVODE, and --solver {} runs time-stepping", request.solver);
    for (const CLI::Option* o : {opt.rtol, opt.atol, opt.method, opt.max_jumps, opt.max_steps}) refuse_if_given(o, why);
    if (opt.h->count()) request.h = positive(opt.h, args.h);
    if (opt.theta->count()) request.theta = theta_in_range(args.theta);
    if (kind == ModelKind::complementarity) {
      refuse_if_given(opt.gamma, "it sets Moreau-Jean's contact activation, and this is a complementarity system");
      refuse_if_given(opt.law, "it sets where the Moreau scheme of an inclusion puts its set-valued law; a complementarity step is "
                               "implicit in the multipliers");
    } else if (request.solver == "moreau") {
      refuse_if_given(opt.gamma, "it sets Moreau-Jean's contact activation, and --solver moreau runs an inclusion");
      if (opt.law->count()) request.law = args.law == "implicit" ? MoreauLaw::implicit : MoreauLaw::split;
    } else {
      refuse_if_given(opt.law, "it sets the Moreau scheme of an inclusion, and --solver moreau-jean runs a mechanical model");
      if (opt.gamma->count()) {
        request.gamma = parse_real("--gamma", args.gamma);
        if (!(request.gamma >= 0.0 && request.gamma <= 1.0)) throw ArgumentError(fmt::format("--gamma: must be in [0, 1], got {}", args.gamma));
      }
    }
  } else {
    const std::string why = kind == ModelKind::inclusion    ? "it sets the Moreau scheme, and this run is event-driven (--solver event; add --solver moreau)"
                            : kind == ModelKind::mechanical ? "it sets the Moreau-Jean scheme, and this run is event-driven (--solver event; add --solver moreau-jean)"
                                                            : "it sets the Moreau scheme, and a hybrid automaton runs event-driven";
    if (request.solver != "hybrid")
      for (const CLI::Option* o : {opt.h, opt.theta, opt.gamma, opt.law}) refuse_if_given(o, why);
    if (opt.rtol->count()) {
      request.rtol = positive(opt.rtol, args.rtol);
      if (!(request.rtol < 1.0)) throw ArgumentError(fmt::format("--rtol: must be in (0, 1), got {}", args.rtol));
    }
    if (opt.atol->count()) request.atol = positive(opt.atol, args.atol);
    if (opt.method->count()) request.method = args.method;
    if (opt.max_jumps->count()) request.max_jumps = parse_count("--max-jumps", args.max_jumps);
    if (opt.max_steps->count()) {
      request.max_steps = parse_count("--max-steps", args.max_steps);
      if (*request.max_steps < 1) throw ArgumentError("--max-steps: must be >= 1, got 0");
    }
  }
  if (opt.max_held_contacts->count()) {
    if (kind != ModelKind::mechanical || (request.solver != "event" && request.solver != "hybrid"))
      throw ArgumentError(fmt::format("--max-held-contacts does not apply: it stops the event-driven impact solver (--solver event, or hands "
                                      "over to Moreau-Jean with --solver hybrid) on a mechanical model; this run is {} on a {}",
                                      request.solver, kind_name(kind)));
    const long n = parse_count("--max-held-contacts", args.max_held_contacts);
    if (n < 1 || n > 1000000) throw ArgumentError(fmt::format("--max-held-contacts: must be in [1, 1e6], got {}", args.max_held_contacts));
    request.max_held_contacts = static_cast<int>(n);
  }
  if (opt.t_end->count()) {
    // Runs start at t = 0: an end time must lie after it.
    const double t_end = parse_real("--t-end", args.t_end);
    if (!(t_end > 0.0)) throw ArgumentError(fmt::format("--t-end: the run starts at t = 0, so the end time must be > 0, got {}", args.t_end));
    request.t_end = t_end;
  }
  if (opt.output_interval->count()) {
    request.output_interval = parse_real("--output-interval", args.output_interval);
    if (request.output_interval < 0.0)
      throw ArgumentError(fmt::format("--output-interval: must be >= 0 (0: events only), got {}", args.output_interval));
  }
  if (opt.x0->count()) request.x0 = parse_initial_state(args.model, states, args.x0);
  request.samples_wanted = opt.out->count() > 0;
  return request;
}

void run_simulation(const SimulateArguments& args, const SimulateOptions& opt) {
  const InclusionModelEntry* inclusion = models::find_inclusion_model(args.model);
  const HybridModelEntry* hybrid = models::find_hybrid_model(args.model);
  const models::MechanicalModelEntry* mechanical = models::find_mechanical_model(args.model);
  const models::ComplementarityModelEntry* circuit = models::find_complementarity_model(args.model);
  if (!inclusion && !hybrid && !mechanical && !circuit)
    throw ArgumentError(fmt::format("unknown model '{}' (models: {})", args.model, models::model_names()));
  const std::vector<ModelParameter>& table = inclusion    ? inclusion->parameters
                                             : hybrid     ? hybrid->parameters
                                             : mechanical ? mechanical->parameters
                                                          : circuit->parameters;
  const ParameterValues parameters = parse_parameter_assignments(args.model, table, args.parameters);
  const ModelKind kind = inclusion    ? ModelKind::inclusion
                         : hybrid     ? ModelKind::hybrid
                         : mechanical ? ModelKind::mechanical
                                      : ModelKind::complementarity;
  // A mechanical model's or circuit's state names come with the built model (the cradle's number
  // of balls depends on a parameter).
  const std::vector<StateVariable> states = inclusion    ? inclusion->states
                                            : hybrid     ? hybrid->states
                                            : mechanical ? mechanical->model(parameters).states
                                                         : circuit->model(parameters).states;
  const std::string moreau_jean_only = mechanical ? mechanical->model(parameters).moreau_jean_only() : std::string();
  const SimulateRequest request = make_request(args, opt, kind, states, moreau_jean_only);

  // The output paths are checked, and the files reserved, before the run.
  std::vector<std::pair<std::string, std::string>> paths;
  if (opt.out->count()) paths.emplace_back("--out", args.samples_csv);
  if (opt.events_out->count()) paths.emplace_back("--events-out", args.events_csv);
  require_distinct_paths(paths);
  std::optional<OutputFile> samples_file, events_file;
  if (opt.out->count()) samples_file.emplace("--out", args.samples_csv);
  if (opt.events_out->count()) events_file.emplace("--events-out", args.events_csv);

  const RunReport run = inclusion    ? run_inclusion_model(*inclusion, parameters, request)
                        : hybrid     ? run_hybrid_model(*hybrid, parameters, request)
                        : mechanical ? run_mechanical_model(*mechanical, parameters, request)
                                     : run_complementarity_model(*circuit, parameters, request);

  if (run.usable) {
    if (samples_file) samples_file->commit([&](std::ostream& o) { write_samples_csv(o, run.arc, run.states); });
    if (events_file) events_file->commit([&](std::ostream& o) { write_events_csv(o, run.arc, run.states); });
  }
  if (args.json) {
    fmt::print("{}\n", run_json(run).dump(2));
  } else {
    fmt::print("{}", run_text(run));
    if (!run.usable && (samples_file || events_file)) fmt::print("no output file written: the run did not reach its end\n");
  }
  if (!run.usable)
    fmt::print(stderr, "hysim simulate: the run stopped with status {}: {}\n", run.status, run.message);
  exit_code() = run.usable ? exit_ok : exit_run_failed;
}

void add_simulate_command(CLI::App& root) {
  static SimulateArguments args;
  static SimulateOptions opt;
  auto* cmd = root.add_subcommand("simulate", "Simulate a model and report its events");
  cmd->add_option("model", args.model, "Model name (see `hysim list`)")->required();
  opt.solver = cmd->add_option("--solver", args.solver,
                               "event (default; every model but circuits), moreau (inclusion models; circuits, their default), moreau-jean or hybrid "
                               "(mechanical models)")
                   ->check(CLI::IsMember({"event", "moreau", "moreau-jean", "hybrid"}));
  opt.t_end = cmd->add_option("--t-end", args.t_end, "End time, > 0 (default: the model's; see hysim list --params MODEL)")->type_name("T");
  opt.x0 = cmd->add_option("--x0", args.x0, "Initial state, comma-separated, in the model's state order (see hysim list --params MODEL)")
      ->type_name("A,B,...")
      ->allow_extra_args(false);
  cmd->add_option("--param", args.parameters, "Set a model parameter, NAME=VALUE (repeatable; see hysim list --params MODEL)")
      ->type_name("NAME=VALUE")
      ->allow_extra_args(false);
  opt.rtol = cmd->add_option("--rtol", args.rtol, "event: relative tolerance, in (0, 1) (default 1e-8)")->type_name("R");
  opt.atol = cmd->add_option("--atol", args.atol, "event: absolute tolerance, > 0 (default 1e-10)")->type_name("A");
  opt.method = cmd->add_option("--method", args.method, "event: CVODE multistep method, bdf (default) or adams")
                   ->check(CLI::IsMember({"bdf", "adams"}));
  opt.max_jumps = cmd->add_option("--max-jumps", args.max_jumps, "event: stop (status jump_limit, exit 0) after N jumps")->type_name("N");
  opt.max_held_contacts = cmd->add_option("--max-held-contacts", args.max_held_contacts,
                                          "event (mechanical models): stop (status contact_limit) once more than N contacts are held; "
                                          "hybrid: hand over to Moreau-Jean there")
                              ->type_name("N");
  opt.max_steps = cmd->add_option("--max-steps", args.max_steps, "event: give up (status solver_failure, exit 1) after N CVODE steps")
                      ->type_name("N");
  opt.h = cmd->add_option("--h", args.h, "moreau, moreau-jean: step size, > 0 (default 1e-3; a circuit's own, see hysim list)")->type_name("H");
  opt.theta = cmd->add_option("--theta", args.theta, "moreau: theta in [0.5, 1] (default 1; circuits 0.5); moreau-jean: on forces and positions (default 0.5)")
                  ->type_name("THETA");
  opt.gamma = cmd->add_option("--gamma", args.gamma, "moreau-jean: a contact is active when g + gamma h U <= 0, gamma in [0, 1] (default 0.5)")
                  ->type_name("GAMMA");
  opt.law = cmd->add_option("--law", args.law,
                            "moreau, theta < 1: split (default: the theta-rule on the law's continuous part) or implicit "
                            "(the whole law at the step end, as Siconos)")
                ->check(CLI::IsMember({"split", "implicit"}));
  opt.output_interval = cmd->add_option("--output-interval", args.output_interval, "Sample spacing of the --out CSV, >= 0 (0: events and end points only)")
      ->type_name("DT");
  opt.out = cmd->add_option("--out", args.samples_csv, "Write the hybrid arc's samples (t, j, mode, state by name) as CSV")->type_name("FILE");
  opt.events_out = cmd->add_option("--events-out", args.events_csv, "Write the event log (t, j, from, to, guard, state before and after) as CSV")
      ->type_name("FILE");
  cmd->add_flag("--json", args.json, "Print one JSON object on stdout (errors too: {\"status\": \"bad_input\", \"error\": ...})");
  cmd->callback([] { run_simulation(args, opt); });
}

const CommandRegistration simulate_registration{20, &add_simulate_command};

}  // namespace
}  // namespace hysim::cli
