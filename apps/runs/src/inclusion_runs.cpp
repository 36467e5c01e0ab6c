#include "hysim/runs/inclusion_runs.hpp"

#include <fmt/format.h>

#include <climits>
#include <cmath>
#include <nlohmann/json.hpp>

#include "hysim/core/errors.hpp"
#include "hysim/core/set_valued/loop_transformation.hpp"
#include "hysim/core/set_valued/stick_slip_automaton.hpp"
#include "hysim/solvers/event_driven.hpp"
#include "hysim/solvers/moreau.hpp"

namespace hysim::runs {
namespace {

// Consecutive stretches of one mode between events, each tagged stick or slip.
nlohmann::json phases_json(const HybridArc& arc, const std::function<bool(ModeId)>& is_stick) {
  nlohmann::json phases = nlohmann::json::array();
  if (arc.empty()) return phases;
  double start = arc.time(0);
  ModeId mode = arc.mode(0);
  auto close = [&](double end) {
    phases.push_back({{"kind", is_stick(mode) ? "stick" : "slip"}, {"mode", arc.mode_names()[mode]}, {"t_start", start}, {"t_end", end}});
  };
  for (const EventRecord& e : arc.events()) {
    close(e.time);
    start = e.time;
    mode = e.to;
  }
  close(arc.time(arc.size() - 1));
  return phases;
}

nlohmann::json loop_transformation_json(const LoopTransformation& lt) {
  nlohmann::json out = nlohmann::json::array();
  for (std::size_t i = 0; i < lt.original.size(); ++i)
    out.push_back({{"most_negative_slope", lt.original[i].most_negative_slope},
                   {"at", lt.original[i].at},
                   {"m", lt.m[static_cast<Eigen::Index>(i)]},
                   {"transformed_monotone", lt.transformed[i].monotone}});
  return out;
}

}  // namespace

EventDrivenOptions event_driven_options(const SimulateRequest& request, double default_t_end) {
  EventDrivenOptions options;
  options.t_end = request.t_end.value_or(default_t_end);
  options.rtol = request.rtol;
  options.atol = request.atol;
  options.method = request.method == "adams" ? MultistepMethod::adams : MultistepMethod::bdf;
  options.output_interval = request.output_interval;
  if (request.samples_wanted && request.output_interval > 0.0) refuse_too_many_samples(options.t_end / request.output_interval);
  if (request.max_jumps) options.max_jumps = *request.max_jumps;
  if (request.max_steps) options.max_steps = *request.max_steps;
  options.progress = progress_of(request, options.t_end, "jumps");
  options.progress_interval_s = request.progress_interval_s;
  return options;
}

std::function<void(double, long, long)> progress_of(const SimulateRequest& request, double t_end, const char* events) {
  if (request.progress) return request.progress;
  return [t_end, events](double t, long count, long steps) {
    fmt::print(stderr, "hysim simulate: t = {:.6g} of {:.6g} ({:.0f}%), {} {}, {} steps\n", t, t_end, 100.0 * t / t_end, count, events,
               steps);
  };
}

void refuse_too_many_samples(double samples) {
  if (samples > max_recorded_samples)
    throw ArgumentError(fmt::format("--out would record {:.3g} samples (the limit is {:.0e}, about {:.1f} GB for a small state); "
                                    "set a coarser --output-interval",
                                    samples, max_recorded_samples, max_recorded_samples * 48e-9));
}

SteppedRecording stepped_recording(const SimulateRequest& request, double t_end, double h, long max_steps, const char* scheme) {
  SteppedRecording r;
  r.steps = std::ceil(t_end / h);
  if (!(r.steps <= static_cast<double>(max_steps)))
    throw ArgumentError(fmt::format("--t-end {} with --h {} needs {:.3g} {} steps; the limit is {}", t_end, h, r.steps, scheme, max_steps));
  if (!request.samples_wanted) return r;
  r.record_every = request.output_interval > 0.0 ? static_cast<int>(std::clamp(std::round(request.output_interval / h), 1.0, double(INT_MAX))) : 1;
  refuse_too_many_samples(r.steps / r.record_every);
  return r;
}

namespace {

RunReport run_moreau(const models::InclusionModel& model, const SimulateRequest& request) {
  const LoopTransformation lt = loop_transform(model.inclusion);
  MoreauOptions options;
  options.t_end = request.t_end.value_or(model.t_end);
  options.h = request.h.value_or(1e-3);
  options.theta = request.theta.value_or(1.0);
  options.law = request.law;
  options.progress = progress_of(request, options.t_end, "jumps");
  options.progress_interval_s = request.progress_interval_s;
  const SteppedRecording recording = stepped_recording(request, options.t_end, options.h, options.max_steps, "Moreau");
  const double steps_needed = recording.steps;
  const int every = recording.record_every;
  MoreauState state = make_moreau_state(lt.inclusion, model.x0, 0.0, model.input, model.input_time_scale);
  RunReport run;
  ArcRecorder recorder(run.arc, lt.inclusion.map, lt.inclusion.state_dim(), every);
  if (every > 0) recorder.reserve(static_cast<std::size_t>(steps_needed / every) + 2, 256);
  MoreauStepper stepper(lt.inclusion, options);
  const MoreauSummary summary = stepper.advance_to(options.t_end, state, recorder);
  run.solver = "moreau";
  run.solver_text = fmt::format("Moreau time-stepping (h = {}, theta = {}{})", summary.h_used, summary.theta_used,
                                summary.theta_used < 1.0 && summary.law_used == MoreauLaw::implicit ? ", whole law implicit" : "");
  run.status = std::string(to_string(summary.termination));
  run.message = summary.message;
  run.usable = summary.ok();
  run.t_final = summary.t_final;
  run.final_mode = lt.inclusion.map.phase_name(state.regions);
  run.final_state = state.x;
  run.jumps = summary.jumps;
  run.steps = summary.steps;
  run.wall_time_s = summary.wall_time_s;
  run.solver_figures = {{"stick steps", std::to_string(summary.stick_steps)},
                        {"residual", fmt::format("{:.3g} (largest one-step residual)", summary.max_step_residual)}};
  if (!lt.m.isZero()) run.solver_figures.emplace_back("loop slope", fmt::format("m = {:.9g} (loop transformation)", lt.m[0]));
  run.extra = {{"h", summary.h_used},
               {"theta", summary.theta_used},
               {"law", std::string(to_string(summary.law_used))},
               {"stick_steps", summary.stick_steps},
               {"max_step_residual", summary.max_step_residual},
               {"loop_transformation", loop_transformation_json(lt)},
               {"phases", phases_json(run.arc, [&](ModeId q) { return recorder.is_stick_mode(q); })}};
  return run;
}

RunReport run_event_driven(const models::InclusionModel& model, const SimulateRequest& request) {
  const HybridAutomaton automaton = stick_slip_automaton_of(model);
  Context ctx = automaton.make_context(model.x0, 0.0, model.input, model.input_time_scale);  // the mode follows from x0
  const EventDrivenOptions options = event_driven_options(request, model.t_end);
  RunReport run;
  const EventDrivenSummary summary = simulate_event_driven(automaton, ctx, options, run.arc);
  fill_event_driven_report(run, summary, automaton, ctx, request.rtol, request.atol);
  run.extra["phases"] = phases_json(run.arc, [&](ModeId q) { return automaton.mode(q).name == "stick"; });
  return run;
}

}  // namespace

HybridAutomaton stick_slip_automaton_of(const models::InclusionModel& model) {
  if (model.inclusion.map.dimension() != 1)
    throw ArgumentError(fmt::format("--solver event needs a scalar map; '{}' has l = {}", model.name,
                                    model.inclusion.map.dimension()));
  return models::stick_slip_automaton(model);
}

RunReport run_inclusion(const models::InclusionModel& model, const SimulateRequest& request) {
  return request.solver == "moreau" ? run_moreau(model, request) : run_event_driven(model, request);
}

RunReport run_inclusion_model(const InclusionModelEntry& entry, const ParameterValues& parameters, const SimulateRequest& request) {
  models::InclusionModel model = entry.model(parameters);
  if (request.x0) model.x0 = *request.x0;
  RunReport run = run_inclusion(model, request);
  run.model = entry.name;
  run.states = entry.states;
  run.parameter_table = entry.parameters;
  run.parameters = parameters.values();
  run.initial_state = model.x0;
  return run;
}

}  // namespace hysim::runs
