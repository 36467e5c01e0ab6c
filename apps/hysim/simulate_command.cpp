// hysim simulate <model>: one run of a model, as a summary on stderr, CSV files, or JSON on stdout.
#include <fmt/format.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "arc_json.hpp"
#include "command_registry.hpp"
#include "hysim/solvers/event_driven.hpp"
#include "inclusion_models.hpp"
#include "model_registry.hpp"

namespace hysim::cli {
namespace {

struct SimulateArguments {
  std::string model;
  std::string solver = "event";
  double t_end = -1.0;  // < 0: the model's default
  double rtol = 1e-8;
  double atol = 1e-10;
  double h = 1e-3;       // Moreau step (inclusion models)
  double theta = 1.0;    // Moreau theta (inclusion models)
  std::string method = "bdf";
  double output_interval = 0.0;
  std::string samples_csv;
  std::string events_csv;
  bool json = false;
};


void write_file(const std::string& path, const std::function<void(std::ostream&)>& writer) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error(fmt::format("cannot write '{}'", path));
  writer(out);
}

void run_event_driven(const SimulateArguments& args, const HybridModelEntry& entry) {
  const HybridAutomaton automaton = entry.build();
  Context ctx = automaton.make_context(entry.initial_mode, entry.initial_state);
  EventDrivenOptions opt;
  opt.t_end = args.t_end >= 0.0 ? args.t_end : entry.default_t_end;
  opt.rtol = args.rtol;
  opt.atol = args.atol;
  opt.method = args.method == "adams" ? MultistepMethod::adams : MultistepMethod::bdf;
  opt.output_interval = args.output_interval;
  opt.progress = [t_end = opt.t_end](double t, long jumps, long steps) {
    fmt::print(stderr, "hysim simulate: t = {:.6g} of {:.6g} ({:.0f}%), {} jumps, {} steps\n", t, t_end,
               100.0 * t / t_end, jumps, steps);
  };
  HybridArc arc;
  const EventDrivenSummary summary = simulate_event_driven(automaton, ctx, opt, arc);

  if (!args.samples_csv.empty()) write_file(args.samples_csv, [&](std::ostream& o) { arc.write_csv(o); });
  if (!args.events_csv.empty()) write_file(args.events_csv, [&](std::ostream& o) { arc.write_events_csv(o); });
  if (args.json) {
    nlohmann::json out = {{"model", entry.name},
                          {"solver", "event"},
                          {"method", std::string(to_string(summary.method_used))},
                          {"status", std::string(to_string(summary.termination))},
                          {"message", summary.message},
                          {"t_final", summary.t_final},
                          {"final_mode", automaton.mode(ctx.mode()).name},
                          {"final_state", std::vector<double>(ctx.state().data(), ctx.state().data() + ctx.state().size())},
                          {"jumps", summary.jumps},
                          {"steps", summary.steps},
                          {"interior_crossings", summary.interior_crossings},
                          {"wall_time_s", summary.wall_time_s},
                          {"events", events_json(arc)}};
    fmt::print("{}\n", out.dump(2));
  } else {
    fmt::print(stderr, "{}", summary.full_report());
  }
  // Zeno is a finding about the model, reported as such; only failures are errors.
  const bool usable = summary.termination == Termination::reached_end_time || summary.termination == Termination::zeno ||
                      summary.termination == Termination::jump_limit;
  exit_code() = usable ? exit_ok : exit_run_failed;
}

void add_simulate_command(CLI::App& root) {
  static SimulateArguments args;
  auto* cmd = root.add_subcommand("simulate", "Simulate a model and report its events");
  cmd->add_option("model", args.model, "Model name (see `hysim list`)")->required();
  cmd->add_option("--solver", args.solver, "Simulation paradigm (moreau: inclusion models only)")
      ->check(CLI::IsMember({"event", "moreau"}))
      ->capture_default_str();
  cmd->add_option("--h", args.h, "Moreau step size (inclusion models)")->capture_default_str();
  cmd->add_option("--theta", args.theta, "Moreau theta in [0.5, 1] (inclusion models)")->capture_default_str();
  cmd->add_option("--t-end", args.t_end, "End time (default: the model's)");
  cmd->add_option("--rtol", args.rtol, "Relative tolerance")->capture_default_str();
  cmd->add_option("--atol", args.atol, "Absolute tolerance")->capture_default_str();
  cmd->add_option("--method", args.method, "CVODE multistep method")->check(CLI::IsMember({"bdf", "adams"}))->capture_default_str();
  cmd->add_option("--output-interval", args.output_interval, "Sample spacing of the CSV output (0: events only)");
  cmd->add_option("--out", args.samples_csv, "Write the hybrid arc samples (t, j, mode, x) as CSV");
  cmd->add_option("--events-out", args.events_csv, "Write the event log as CSV");
  cmd->add_flag("--json", args.json, "Print one JSON object on stdout");
  cmd->callback([] {
    if (const InclusionModelEntry* inclusion = find_inclusion_model(args.model)) {
      run_inclusion_simulation({.solver = args.solver, .t_end = args.t_end, .h = args.h, .theta = args.theta,
                                .rtol = args.rtol, .atol = args.atol, .method = args.method, .output_interval = args.output_interval,
                                .samples_csv = args.samples_csv, .events_csv = args.events_csv, .json = args.json},
                               *inclusion);
      return;
    }
    const HybridModelEntry* entry = find_hybrid_model(args.model);
    if (!entry) {
      fmt::print(stderr, "hysim simulate: unknown model '{}' (models: {}, {})\n", args.model, hybrid_model_names(),
                 inclusion_model_names());
      exit_code() = exit_bad_input;
      return;
    }
    if (args.solver == "moreau") {
      fmt::print(stderr, "hysim simulate: --solver moreau needs a differential inclusion ({}); '{}' is a hybrid automaton\n",
                 inclusion_model_names(), args.model);
      exit_code() = exit_bad_input;
      return;
    }
    run_event_driven(args, *entry);
  });
}

const CommandRegistration simulate_registration{20, &add_simulate_command};

}  // namespace
}  // namespace hysim::cli
