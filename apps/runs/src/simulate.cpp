#include "hysim/runs/simulate.hpp"

#include <fmt/format.h>

#include <string_view>

#include "hysim/core/errors.hpp"
#include "hysim/runs/complementarity_runs.hpp"
#include "hysim/core/lure_inclusion.hpp"
#include "hysim/runs/inclusion_runs.hpp"
#include "hysim/runs/mechanical_runs.hpp"
#include "hysim/runs/strict_numbers.hpp"
#include "hysim/solvers/event_driven.hpp"

namespace hysim::runs {

const char* kind_name(ModelKind kind) {
  switch (kind) {
    case ModelKind::hybrid: return "hybrid automaton";
    case ModelKind::inclusion: return "differential inclusion";
    case ModelKind::mechanical: return "mechanical model";
    case ModelKind::complementarity: return "complementarity system";
  }
  return "model";
}

namespace {

// An option of the input by its command-line name, for the checks and their messages.
struct Option {
  std::string_view name;
  const std::optional<std::string>* value;
  bool given() const { return value->has_value(); }
  const std::string& text() const { return **value; }
};

struct Options {
  explicit Options(const SimulateInput& in)
      : solver{"--solver", &in.solver}, t_end{"--t-end", &in.t_end}, x0{"--x0", &in.x0}, rtol{"--rtol", &in.rtol}, atol{"--atol", &in.atol},
        method{"--method", &in.method}, h{"--h", &in.h}, theta{"--theta", &in.theta}, gamma{"--gamma", &in.gamma}, law{"--law", &in.law},
        output_interval{"--output-interval", &in.output_interval}, max_jumps{"--max-jumps", &in.max_jumps},
        max_steps{"--max-steps", &in.max_steps}, max_held_contacts{"--max-held-contacts", &in.max_held_contacts} {}
  Option solver, t_end, x0, rtol, atol, method, h, theta, gamma, law, output_interval, max_jumps, max_steps, max_held_contacts;
};

void refuse_if_given(const Option& option, const std::string& why) {
  if (option.given()) throw ArgumentError(fmt::format("{} does not apply: {}", option.name, why));
}

// The words an option takes, checked here as well as by CLI11, since Python passes them too.
void require_one_of(const Option& option, std::initializer_list<std::string_view> words) {
  if (!option.given()) return;
  for (std::string_view w : words)
    if (option.text() == w) return;
  std::string list;
  for (std::string_view w : words) list += fmt::format("{}{}", list.empty() ? "" : ", ", w);
  throw ArgumentError(fmt::format("{}: '{}' is not one of {}", option.name, option.text(), list));
}

double positive(const Option& option, const std::string& text) {
  const double value = parse_real(option.name, text);
  if (!(value > 0.0)) throw ArgumentError(fmt::format("{}: must be > 0, got {}", option.name, text));
  return value;
}

double theta_in_range(const std::string& text) {
  const double theta = parse_real("--theta", text);
  if (!(theta >= 0.5 && theta <= 1.0)) throw ArgumentError(fmt::format("--theta: must be in [0.5, 1], got {}", text));
  return theta;
}

// Converts and checks the arguments for this model; throws ArgumentError naming the first problem.
SimulateRequest make_request(const SimulateInput& in, ModelKind kind, const std::vector<StateVariable>& states,
                             const std::string& moreau_jean_only) {
  const Options opt(in);
  SimulateRequest request;
  request.solver = in.solver.value_or("event");
  if (!moreau_jean_only.empty()) {
    // Friction at a contact, or a nonlinear description: Moreau–Jean is the one strategy that
    // simulates it, and the default.
    if (in.solver.has_value() && *in.solver != "moreau-jean")
      throw ArgumentError(fmt::format("--solver {}: {}: use --solver moreau-jean (the default for it)", *in.solver, moreau_jean_only));
    request.solver = "moreau-jean";
  }
  if (kind == ModelKind::complementarity) {
    // A circuit has one paradigm, time-stepping: it is the default, and --solver event is refused.
    if (in.solver.has_value() && *in.solver != "moreau")
      throw ArgumentError(fmt::format("--solver {}: '{}' is a complementarity system (a circuit with ideal diodes), which runs by "
                                      "time-stepping only: use --solver moreau (the default for it)",
                                      *in.solver, in.model));
    request.solver = "moreau";
  }
  if (kind != ModelKind::inclusion && kind != ModelKind::complementarity && request.solver == "moreau")
    throw ArgumentError(fmt::format("--solver moreau needs a differential inclusion ({}) or a complementarity system ({}); '{}' is a {}{}",
                                    models::inclusion_model_names(), models::complementarity_model_names(), in.model, kind_name(kind),
                                    kind == ModelKind::mechanical ? ": use --solver moreau-jean" : ""));
  if (kind != ModelKind::mechanical && (request.solver == "moreau-jean" || request.solver == "hybrid"))
    throw ArgumentError(fmt::format("--solver {} needs a mechanical model ({}); '{}' is a {}", request.solver, models::mechanical_model_names(),
                                    in.model, kind_name(kind)));
  const bool stepping = request.solver == "moreau" || request.solver == "moreau-jean";
  if (request.solver == "hybrid") {
    // Both paradigms run: CVODE's options and the Moreau–Jean scheme's apply.
    refuse_if_given(opt.law, "it sets the Moreau scheme of an inclusion, and --solver hybrid runs a mechanical model");
    if (in.h.has_value()) request.h = positive(opt.h, *in.h);
    if (in.theta.has_value()) request.theta = theta_in_range(*in.theta);
    if (in.gamma.has_value()) {
      request.gamma = parse_real("--gamma", *in.gamma);
      if (!(request.gamma >= 0.0 && request.gamma <= 1.0)) throw ArgumentError(fmt::format("--gamma: must be in [0, 1], got {}", *in.gamma));
    }
  }
  if (stepping) {
    const std::string why = fmt::format("it sets CVODE, and --solver {} runs time-stepping", request.solver);
    for (const Option* o : {&opt.rtol, &opt.atol, &opt.method, &opt.max_jumps, &opt.max_steps}) refuse_if_given(*o, why);
    if (in.h.has_value()) request.h = positive(opt.h, *in.h);
    if (in.theta.has_value()) request.theta = theta_in_range(*in.theta);
    if (kind == ModelKind::complementarity) {
      refuse_if_given(opt.gamma, "it sets Moreau-Jean's contact activation, and this is a complementarity system");
      refuse_if_given(opt.law, "it sets where the Moreau scheme of an inclusion puts its set-valued law; a complementarity step is "
                               "implicit in the multipliers");
    } else if (request.solver == "moreau") {
      refuse_if_given(opt.gamma, "it sets Moreau-Jean's contact activation, and --solver moreau runs an inclusion");
      if (in.law.has_value()) request.law = *in.law == "implicit" ? MoreauLaw::implicit : MoreauLaw::split;
    } else {
      refuse_if_given(opt.law, "it sets the Moreau scheme of an inclusion, and --solver moreau-jean runs a mechanical model");
      if (in.gamma.has_value()) {
        request.gamma = parse_real("--gamma", *in.gamma);
        if (!(request.gamma >= 0.0 && request.gamma <= 1.0)) throw ArgumentError(fmt::format("--gamma: must be in [0, 1], got {}", *in.gamma));
      }
    }
  } else {
    const std::string why = kind == ModelKind::inclusion    ? "it sets the Moreau scheme, and this run is event-driven (--solver event; add --solver moreau)"
                            : kind == ModelKind::mechanical ? "it sets the Moreau-Jean scheme, and this run is event-driven (--solver event; add --solver moreau-jean)"
                                                            : "it sets the Moreau scheme, and a hybrid automaton runs event-driven";
    if (request.solver != "hybrid")
      for (const Option* o : {&opt.h, &opt.theta, &opt.gamma, &opt.law}) refuse_if_given(*o, why);
    if (in.rtol.has_value()) {
      request.rtol = positive(opt.rtol, *in.rtol);
      if (!(request.rtol < 1.0)) throw ArgumentError(fmt::format("--rtol: must be in (0, 1), got {}", *in.rtol));
    }
    if (in.atol.has_value()) request.atol = positive(opt.atol, *in.atol);
    if (in.method.has_value()) request.method = *in.method;
    if (in.max_jumps.has_value()) request.max_jumps = parse_count("--max-jumps", *in.max_jumps);
    if (in.max_steps.has_value()) {
      request.max_steps = parse_count("--max-steps", *in.max_steps);
      if (*request.max_steps < 1) throw ArgumentError("--max-steps: must be >= 1, got 0");
    }
  }
  if (in.max_held_contacts.has_value()) {
    if (kind != ModelKind::mechanical || (request.solver != "event" && request.solver != "hybrid"))
      throw ArgumentError(fmt::format("--max-held-contacts does not apply: it stops the event-driven impact solver (--solver event, or hands "
                                      "over to Moreau-Jean with --solver hybrid) on a mechanical model; this run is {} on a {}",
                                      request.solver, kind_name(kind)));
    const long n = parse_count("--max-held-contacts", *in.max_held_contacts);
    if (n < 1 || n > 1000000) throw ArgumentError(fmt::format("--max-held-contacts: must be in [1, 1e6], got {}", *in.max_held_contacts));
    request.max_held_contacts = static_cast<int>(n);
  }
  if (in.t_end.has_value()) {
    // Runs start at t = 0: an end time must lie after it.
    const double t_end = parse_real("--t-end", *in.t_end);
    if (!(t_end > 0.0)) throw ArgumentError(fmt::format("--t-end: the run starts at t = 0, so the end time must be > 0, got {}", *in.t_end));
    request.t_end = t_end;
  }
  if (in.output_interval.has_value()) {
    request.output_interval = parse_real("--output-interval", *in.output_interval);
    if (request.output_interval < 0.0)
      throw ArgumentError(fmt::format("--output-interval: must be >= 0 (0: events only), got {}", *in.output_interval));
  }
  if (in.x0.has_value()) request.x0 = parse_initial_state(in.model, states, *in.x0);
  request.samples_wanted = in.samples_wanted;
  return request;
}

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

}  // namespace

SimulatePlan plan_simulation(const SimulateInput& in) {
  const Options opt(in);
  require_one_of(opt.solver, {"event", "moreau", "moreau-jean", "hybrid"});
  require_one_of(opt.method, {"bdf", "adams"});
  require_one_of(opt.law, {"split", "implicit"});
  const InclusionModelEntry* inclusion = models::find_inclusion_model(in.model);
  const HybridModelEntry* hybrid = models::find_hybrid_model(in.model);
  const models::MechanicalModelEntry* mechanical = models::find_mechanical_model(in.model);
  const models::ComplementarityModelEntry* circuit = models::find_complementarity_model(in.model);
  if (!inclusion && !hybrid && !mechanical && !circuit)
    throw ArgumentError(fmt::format("unknown model '{}' (models: {})", in.model, models::model_names()));
  const std::vector<ModelParameter>& table = inclusion    ? inclusion->parameters
                                             : hybrid     ? hybrid->parameters
                                             : mechanical ? mechanical->parameters
                                                          : circuit->parameters;
  ParameterValues parameters = parse_parameter_assignments(in.model, table, in.parameters);
  const ModelKind kind = inclusion    ? ModelKind::inclusion
                         : hybrid     ? ModelKind::hybrid
                         : mechanical ? ModelKind::mechanical
                                      : ModelKind::complementarity;
  // A mechanical model's or circuit's state names come with the built model (the cradle's number
  // of balls depends on a parameter).
  std::vector<StateVariable> states = inclusion    ? inclusion->states
                                      : hybrid     ? hybrid->states
                                      : mechanical ? mechanical->model(parameters).states
                                                   : circuit->model(parameters).states;
  const std::string moreau_jean_only = mechanical ? mechanical->model(parameters).moreau_jean_only() : std::string();
  SimulateRequest request = make_request(in, kind, states, moreau_jean_only);
  return SimulatePlan{kind, hybrid, inclusion, mechanical, circuit, std::move(parameters), std::move(request), std::move(states)};
}

RunReport run_simulation(const SimulatePlan& plan) {
  switch (plan.kind) {
    case ModelKind::inclusion: return run_inclusion_model(*plan.inclusion, plan.parameters, plan.request);
    case ModelKind::hybrid: return run_hybrid_model(*plan.hybrid, plan.parameters, plan.request);
    case ModelKind::mechanical: return run_mechanical_model(*plan.mechanical, plan.parameters, plan.request);
    case ModelKind::complementarity: return run_complementarity_model(*plan.circuit, plan.parameters, plan.request);
  }
  throw std::logic_error("run_simulation: unknown model kind");
}

UserAutomatonStart start_user_automaton(const HybridAutomaton& automaton, const std::string& name, const std::vector<StateVariable>& states,
                                        const SimulateInput& input, double default_t_end,
                                        std::function<void(double, long, long)> progress, double progress_interval_s,
                                        const std::string& initial_mode, InputSignal signal, double input_time_scale) {
  if (!input.x0) throw ArgumentError(fmt::format("--x0: {} needs an initial state ({})", name, models::describe_states(states)));
  if (static_cast<int>(states.size()) != automaton.state_dim())
    throw ArgumentError(fmt::format("{}: {} state names for a state of dimension {}", name, states.size(), automaton.state_dim()));
  if (input.solver && *input.solver != "event")
    throw ArgumentError(fmt::format("--solver {}: a hybrid automaton runs event-driven (--solver event)", *input.solver));
  SimulateRequest request = make_request(input, ModelKind::hybrid, states, "");
  request.progress = std::move(progress);
  request.progress_interval_s = progress_interval_s;
  const Vector x0 = *request.x0;
  if (!initial_mode.empty()) {
    try {
      (void)automaton.mode_id(initial_mode);
    } catch (const std::invalid_argument& e) {
      throw ArgumentError(fmt::format("mode: {}: {}", name, e.what()));
    }
  }
  Context ctx = [&] {
    try {
      return initial_mode.empty() ? automaton.make_context(x0, 0.0, signal, input_time_scale)
                                  : automaton.make_context(initial_mode, x0, 0.0, signal, input_time_scale);
    } catch (const std::invalid_argument& e) {
      throw ArgumentError(fmt::format("--x0: {}: {}", name, e.what()));
    }
  }();
  EventDrivenOptions options = event_driven_options(request, default_t_end);
  return UserAutomatonStart{std::move(ctx), std::move(options), std::move(request)};
}

RunReport user_automaton_report(const HybridAutomaton& automaton, const std::string& name, const std::vector<StateVariable>& states,
                                const UserAutomatonStart& start, const EventDrivenSummary& summary, const Context& ctx, HybridArc arc) {
  RunReport run;
  run.arc = std::move(arc);
  run.model = name;
  fill_event_driven_report(run, summary, automaton, ctx, start.request.rtol, start.request.atol);
  run.states = states;
  run.initial_state = *start.request.x0;
  return run;
}

RunReport run_user_inclusion(const models::InclusionModel& model, const std::vector<StateVariable>& states, const SimulateInput& input,
                             std::function<void(double, long, long)> progress, double progress_interval_s) {
  if (!input.x0) throw ArgumentError(fmt::format("--x0: {} needs an initial state ({})", model.name, models::describe_states(states)));
  if (static_cast<int>(states.size()) != model.inclusion.state_dim())
    throw ArgumentError(fmt::format("{}: {} state names for a state of dimension {}", model.name, states.size(), model.inclusion.state_dim()));
  SimulateInput in = input;
  if (!in.solver) in.solver = "moreau";
  SimulateRequest request = make_request(in, ModelKind::inclusion, states, "");
  request.progress = std::move(progress);
  request.progress_interval_s = progress_interval_s;
  models::InclusionModel run_model = model;
  run_model.x0 = *request.x0;
  RunReport run = run_inclusion(run_model, request);
  run.model = model.name;
  run.states = states;
  run.initial_state = run_model.x0;
  return run;
}

RunReport run_user_mechanical(const models::MechanicalModel& model, const SimulateInput& input,
                              std::function<void(double, long, long)> progress, double progress_interval_s) {
  if (!input.x0) throw ArgumentError(fmt::format("--x0: {} needs an initial state ({})", model.name, models::describe_states(model.states)));
  SimulateRequest request = make_request(input, ModelKind::mechanical, model.states, model.moreau_jean_only());
  request.progress = std::move(progress);
  request.progress_interval_s = progress_interval_s;
  // The catalogue's runner takes an entry: one without parameters that builds this model.
  const models::MechanicalModelEntry entry{.name = model.name, .build = [model](const ParameterValues&) { return model; }};
  return run_mechanical_model(entry, entry.defaults(), request);
}

}  // namespace hysim::runs
