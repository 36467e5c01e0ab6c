// `hysim experiment beam|rotor`: a VIRTUAL experiment - the framework's event-driven simulation of
// the paper's plant with seeded parameter perturbations and modelled sensors - written as a log
// (and its column spec) that `hysim estimate` reads like a lab's.
//
//   hysim experiment beam --out beam.csv --spec-out beam.json --perturb K_r=2 --perturb k_nl=5 --seed 7
//   hysim experiment rotor --out rotor.csv --rate 1000 --resolution 1e-3 --t-end 10
#include <fmt/format.h>

#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "command_registry.hpp"
#include "hysim/core/errors.hpp"
#include "hysim/experiments/paper_experiments.hpp"
#include "output_file.hpp"
#include "hysim/runs/strict_numbers.hpp"

namespace hysim::cli {

using namespace runs;  // the runs the CLI shares with the Python module
namespace {

using namespace hysim::experiments;

struct ExperimentArguments {
  std::string system;
  std::string out;
  std::string spec_out;
  VirtualExperimentOptions options;
  std::vector<std::string> perturb;
  bool as_json = false;
};

std::pair<std::string, double> parse_perturbation(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    throw ArgumentError(fmt::format("--perturb: '{}' is not NAME=PERCENT (e.g. K_r=2)", text));
  const double percent = parse_real("--perturb " + text.substr(0, eq), text.substr(eq + 1));
  if (percent < 0.0 || percent >= 100.0)
    throw ArgumentError(fmt::format("--perturb {}: {} % must lie in [0, 100) (a parameter never changes sign)", text.substr(0, eq), percent));
  return {text.substr(0, eq), percent};
}

int run(ExperimentArguments& args) {
  args.options.system = paper_system_from_string(args.system);
  for (const std::string& p : args.perturb) args.options.perturb.push_back(parse_perturbation(p));
  (void)args.options.resolved();  // bad options before the output files are reserved
  std::vector<std::pair<std::string, std::string>> paths{{"--out", args.out}};
  if (!args.spec_out.empty()) paths.emplace_back("--spec-out", args.spec_out);
  require_distinct_paths(paths);
  OutputFile log_file("--out", args.out);
  std::unique_ptr<OutputFile> spec_file;
  if (!args.spec_out.empty()) spec_file = std::make_unique<OutputFile>("--spec-out", args.spec_out);
  const VirtualExperiment run = run_virtual_experiment(args.options);
  const std::string text = format_experiment_log(run.log);
  log_file.commit([&](std::ostream& o) { o << text; });
  if (spec_file) spec_file->commit([&](std::ostream& o) { o << run.spec.to_json() << "\n"; });
  if (args.as_json) {
    nlohmann::json perturbed = nlohmann::json::array();
    for (const auto& p : run.perturbation.parameters)
      perturbed.push_back({{"name", p.name}, {"bound_percent", p.bound_percent}, {"deviation_percent", p.deviation_percent}});
    const auto& o = run.options;
    nlohmann::json j{{"status", "ok"},
                     {"virtual", true},
                     {"note", "a virtual experiment: the framework's simulation of the perturbed model, not the paper's rig"},
                     {"system", args.system},
                     {"log", args.out},
                     {"samples", run.log.samples()},
                     {"t_end", o.t_end.value()},
                     {"rate_hz", o.rate_hz.value()},
                     {"noise_std", o.noise_std.value()},
                     {"resolution", o.resolution.value()},
                     {"seed", o.seed},
                     {"perturbation", perturbed}};
    if (!args.spec_out.empty()) j["spec"] = args.spec_out;
    fmt::print("{}\n", j.dump(2));
  } else {
    fmt::print("{}", run.description());
    fmt::print("wrote {} samples to {}{}\n", run.log.samples(), args.out, args.spec_out.empty() ? "" : " (spec: " + args.spec_out + ")");
  }
  return exit_ok;
}

void add_experiment_command(CLI::App& root) {
  auto args = std::make_shared<ExperimentArguments>();
  CLI::App* cmd = root.add_subcommand("experiment", "a virtual experiment on the paper's beam or rotor, written as a log for `hysim estimate`");
  cmd->add_option("system", args->system, "beam or rotor")->required()->check(CLI::IsMember({"beam", "rotor"}));
  cmd->add_option("--out", args->out, "the log (CSV)")->required();
  cmd->add_option("--spec-out", args->spec_out, "the log's column spec (JSON, for hysim estimate --spec)");
  // Values out of range (a rate or duration of 0, a negative noise) are refused by resolved(),
  // never replaced by the defaults: an option not given is what takes the default.
  cmd->add_option_function<std::string>("--rate", [args](const std::string& v) { args->options.rate_hz = parse_real("--rate", v); },
                                        "sensor rate in Hz, > 0 (beam 10000, rotor 1000)");
  cmd->add_option_function<std::string>("--noise", [args](const std::string& v) { args->options.noise_std = parse_real("--noise", v); },
                                        "additive Gaussian sensor noise, standard deviation >= 0 (beam 1e-6 m, rotor 0)");
  cmd->add_option_function<std::string>("--resolution", [args](const std::string& v) { args->options.resolution = parse_real("--resolution", v); },
                                        "quantisation step >= 0 (rotor encoders 1e-3 rad; beam none); 0: none");
  cmd->add_option("--perturb", args->perturb,
                  "NAME=PCT: the plant's parameter NAME scaled by up to +-PCT % (seeded; beam: M_r K_r B_r k_nl; rotor: J_u k_m b_up "
                  "k_theta J_l T_sl T_1 T_2 w_1 w_2 b_l); repeatable");
  cmd->add_option_function<std::string>("--seed", [args](const std::string& v) { args->options.seed = static_cast<std::uint64_t>(parse_count("--seed", v)); },
                                        "seed of the perturbation and the noise (2008)");
  cmd->add_option_function<std::string>("--t-end", [args](const std::string& v) { args->options.t_end = parse_real("--t-end", v); },
                                        "duration in s, > 0 (beam 1, rotor 10)");
  cmd->add_flag("--json", args->as_json, "print a JSON summary");
  cmd->callback([args] { exit_code() = run(*args); });
}

const CommandRegistration experiment_registration{60, &add_experiment_command};

}  // namespace
}  // namespace hysim::cli
