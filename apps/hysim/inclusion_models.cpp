#include "arc_json.hpp"
#include "inclusion_models.hpp"

#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "command_registry.hpp"
#include "hysim/core/errors.hpp"
#include "hysim/core/set_valued/loop_transformation.hpp"
#include "hysim/core/set_valued/stick_slip_automaton.hpp"
#include "hysim/models/belt_friction.hpp"
#include "hysim/models/relay.hpp"
#include "hysim/solvers/event_driven.hpp"
#include "hysim/solvers/moreau.hpp"

namespace hysim::cli {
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

void write_file(const std::string& path, const std::function<void(std::ostream&)>& writer) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error(fmt::format("cannot write '{}'", path));
  writer(out);
}

std::vector<double> as_vector(const Vector& x) { return std::vector<double>(x.data(), x.data() + x.size()); }

nlohmann::json loop_transformation_json(const LoopTransformation& lt) {
  nlohmann::json out = nlohmann::json::array();
  for (std::size_t i = 0; i < lt.original.size(); ++i)
    out.push_back({{"most_negative_slope", lt.original[i].most_negative_slope},
                   {"at", lt.original[i].at},
                   {"m", lt.m[static_cast<Eigen::Index>(i)]},
                   {"transformed_monotone", lt.transformed[i].monotone}});
  return out;
}

void finish(const InclusionRunArguments& args, const HybridArc& arc, nlohmann::json out, const std::string& report) {
  if (!args.samples_csv.empty()) write_file(args.samples_csv, [&](std::ostream& o) { arc.write_csv(o); });
  if (!args.events_csv.empty()) write_file(args.events_csv, [&](std::ostream& o) { arc.write_events_csv(o); });
  if (args.json) {
    out["events"] = events_json(arc);
    fmt::print("{}\n", out.dump(2));
  } else {
    fmt::print(stderr, "{}\n", report);
  }
}

void run_moreau(const InclusionRunArguments& args, const models::InclusionModel& model) {
  const LoopTransformation lt = loop_transform(model.system, model.map);
  MoreauOptions options;
  options.t_end = args.t_end >= 0.0 ? args.t_end : model.t_end;
  options.h = args.h;
  options.theta = args.theta;
  // Samples are kept only when they are written (--out); otherwise events only, so memory stays
  // bounded by the number of phase changes however long the run.
  int every = 0;
  if (!args.samples_csv.empty())
    every = args.output_interval > 0.0 && args.h > 0.0 ? std::max(1, static_cast<int>(std::lround(args.output_interval / args.h))) : 1;
  MoreauState state = make_moreau_state(lt.system, lt.map, model.x0, 0.0, model.input);
  HybridArc arc;
  ArcRecorder recorder(arc, lt.map, lt.system.state_dim(), every);
  MoreauStepper stepper(lt.system, lt.map, options);
  recorder.reserve(every > 0 ? std::max(0L, std::lround((options.t_end - state.t) / options.h)) + 1 : 0, 256);
  const MoreauSummary summary = stepper.advance_to(options.t_end, state, recorder);
  nlohmann::json out = {{"model", model.name},
                        {"solver", "moreau"},
                        {"h", summary.h_used},
                        {"theta", summary.theta_used},
                        {"status", std::string(to_string(summary.termination))},
                        {"message", summary.message},
                        {"t_final", summary.t_final},
                        {"final_mode", lt.map.phase_name(state.regions)},
                        {"final_state", as_vector(state.x)},
                        {"jumps", summary.phase_changes},
                        {"steps", summary.steps},
                        {"stick_steps", summary.stick_steps},
                        {"max_step_residual", summary.max_step_residual},
                        {"wall_time_s", summary.wall_time_s},
                        {"loop_transformation", loop_transformation_json(lt)},
                        {"phases", phases_json(arc, [&](ModeId q) { return recorder.is_stick_mode(q); })}};
  finish(args, arc, std::move(out), lt.report() + summary.full_report());
  exit_code() = summary.ok() ? exit_ok : exit_run_failed;
}

void run_event_driven(const InclusionRunArguments& args, const models::InclusionModel& model) {
  if (model.map.dimension() != 1)
    throw ArgumentError(fmt::format("hysim simulate: --solver event needs a scalar map; '{}' has l = {}", model.name,
                                    model.map.dimension()));
  const HybridAutomaton automaton = models::stick_slip_automaton(model);
  Context ctx = automaton.make_context(model.x0, 0.0, model.input);  // the mode follows from x0
  EventDrivenOptions options;
  options.t_end = args.t_end >= 0.0 ? args.t_end : model.t_end;
  options.rtol = args.rtol;
  options.atol = args.atol;
  options.method = args.method == "adams" ? MultistepMethod::adams : MultistepMethod::bdf;
  options.output_interval = args.output_interval;
  HybridArc arc;
  const EventDrivenSummary summary = simulate_event_driven(automaton, ctx, options, arc);
  nlohmann::json out = {{"model", model.name},
                        {"solver", "event"},
                        {"rtol", args.rtol},
                        {"method", std::string(to_string(summary.method_used))},
                        {"status", std::string(to_string(summary.termination))},
                        {"message", summary.message},
                        {"t_final", summary.t_final},
                        {"final_mode", automaton.mode(ctx.mode()).name},
                        {"final_state", as_vector(ctx.state())},
                        {"jumps", summary.jumps},
                        {"steps", summary.steps},
                        {"wall_time_s", summary.wall_time_s},
                        {"phases", phases_json(arc, [&](ModeId q) { return automaton.mode(q).name == "stick"; })}};
  finish(args, arc, std::move(out), summary.full_report());
  exit_code() = summary.ok() ? exit_ok : exit_run_failed;
}

}  // namespace

const std::vector<InclusionModelEntry>& inclusion_models() {
  static const std::vector<InclusionModelEntry> entries = {
      {"belt-friction",
       "mass on a moving belt (Leine et al. 1998), F(v) = sign(v)/(1 + 3|v|): stick-slip; not monotone (loop-transformed)",
       [] { return models::belt_friction_model(); }},
      {"relay", "xdot in -sign(x) + 0.5 from x = 1: reaches 0 at t = 2 and sticks", [] { return models::relay_model(); }},
  };
  return entries;
}

const InclusionModelEntry* find_inclusion_model(const std::string& name) {
  for (const auto& entry : inclusion_models())
    if (entry.name == name) return &entry;
  return nullptr;
}

std::string inclusion_model_names() {
  std::string names;
  for (const auto& entry : inclusion_models()) names += (names.empty() ? "" : ", ") + entry.name;
  return names;
}

void run_inclusion_simulation(const InclusionRunArguments& arguments, const InclusionModelEntry& entry) {
  const models::InclusionModel model = entry.build();
  if (arguments.solver == "moreau") return run_moreau(arguments, model);
  if (arguments.solver == "event") return run_event_driven(arguments, model);
  throw ArgumentError(fmt::format("hysim simulate: unknown solver '{}' (solvers: event, moreau)", arguments.solver));
}

}  // namespace hysim::cli
