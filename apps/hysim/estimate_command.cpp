// `hysim estimate beam|rotor --data LOG.csv`: the paper's observer run online over a logged
// experiment (time, input, measured output, optionally a validation signal), with the estimates
// and their error against the validation signal written out, and the paper's comparisons.
//
//   hysim estimate beam --data beam.csv --spec beam.json --gains paper --out est.csv --compare
//   hysim design rotor --json > gains.json && hysim estimate rotor --data rotor.csv --gains gains.json --json
//   hysim estimate beam --data lab.csv --time time --inputs force --outputs y_mid --validation y_side
//
// A log defect (NaN, a duplicate or decreasing time stamp, a ragged row, a missing column, ...)
// exits 2 with the reader's message naming the line. A non-uniform log is held on a uniform grid
// at its median step, and that is reported. --gains as for every command (paper_gains.hpp): a
// file's certificate is re-checked and a false one refused (exit 2); gains without a certificate
// that fail the LMIs run, reported as not certified.
#include <fmt/format.h>

#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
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

struct EstimateArguments {
  std::string system;
  std::string data;
  std::string spec;
  std::optional<std::string> time;
  std::vector<std::string> inputs, outputs, validation;
  bool inputs_given = false, outputs_given = false, validation_given = false;
  std::string gains = "paper";
  std::string out;
  bool as_json = false;
  bool compare = false;
  std::optional<double> steady_from;
};

int run(const EstimateArguments& args) {
  const PaperSystem system = paper_system_from_string(args.system);
  LogSpec spec = args.spec.empty() ? default_log_spec(system) : LogSpec::from_json_file(args.spec);
  if (args.time) spec.columns.time = *args.time;
  if (args.inputs_given) spec.columns.inputs = args.inputs;
  if (args.outputs_given) spec.columns.outputs = args.outputs;
  if (args.validation_given) spec.columns.validation = args.validation;
  std::unique_ptr<OutputFile> out;
  if (!args.out.empty()) {
    require_distinct_paths({{"--data", args.data}, {"--out", args.out}});
    out = std::make_unique<OutputFile>("--out", args.out);
  }
  const ExperimentLog log = read_experiment_log(args.data, spec);  // LogError (exit 2) names the line
  const ObserverGains gains = load_gains(system, args.gains);
  const LogEstimate est = estimate_on_log(system, log, gains);
  if (out) out->commit([&](std::ostream& o) { o << format_estimates(est.trace, est.state_names, est.validation_names); });

  nlohmann::json j{{"status", "ok"},
                   {"system", args.system},
                   {"data", args.data},
                   {"samples", log.samples()},
                   {"log_report", log.summary.report()},
                   {"sample_period", est.sample_period},
                   {"held_on_uniform_grid", est.held},
                   {"gains", {{"source", gains.source}, {"certified", gains.certified}, {"certificate", gains.certificate}}}};
  if (est.held) j["hold_report"] = est.hold.text();
  if (!args.out.empty()) j["estimates"] = args.out;
  std::string text = log.summary.report();
  if (est.held) text += "held on a uniform grid of step " + fmt::format("{:.6g}", est.sample_period) + " s: " + est.hold.text() + "\n";
  text += fmt::format("gains: {} ({})\n", gains.source, gains.certificate);
  if (log.validation.rows() > 0) {
    nlohmann::json final_error = nlohmann::json::object();
    const Eigen::Index last = est.trace.time.size() - 1;
    for (std::size_t i = 0; i < est.validation_names.size(); ++i) {
      final_error[est.validation_names[i]] = est.trace.validation_error(static_cast<Eigen::Index>(i), last);
      text += fmt::format("final error against {}: {:.4g}\n", est.validation_names[i], est.trace.validation_error(static_cast<Eigen::Index>(i), last));
    }
    j["final_validation_error"] = final_error;
  }
  if (args.compare || args.as_json) {
    if (log.validation.rows() == 0) {
      if (args.compare) throw ArgumentError("--compare needs the log's validation signal (beam y2, rotor x2 x3)");
    } else if (system == PaperSystem::beam) {
      const double from = args.steady_from.value_or(0.5 * (log.time[0] + log.time[log.time.size() - 1]));
      const BeamComparison c = compare_beam(log, est, from);
      j["comparison"] = {{"steady_from", from}, {"max_abs_e_o", c.max_abs_e_o}, {"max_abs_e_m", c.max_abs_e_m}, {"ratio_e_m_over_e_o", c.ratio()},
                         {"paper", "e_o at least 3x smaller than e_m; max |e_o| 2e-5 m against |e_m| 2.2e-4 m on the paper's rig"},
                         {"note", "e_m from the nominal model run open loop on the logged input; if the log came from hysim experiment it is "
                                  "a virtual experiment, not the paper's rig"}};
      text += fmt::format("beam, t >= {:.3g} s: max |e_o| = {:.3g} m (yhat2 - y_m2), max |e_m| = {:.3g} m (y2 - y_m2), e_m / e_o = {:.2f} "
                          "[paper's rig: 2e-5 vs 2.2e-4, >= 3x]\n", from, c.max_abs_e_o, c.max_abs_e_m, c.ratio());
    } else {
      const RotorComparison c = compare_rotor(log, est, gains);
      j["comparison"] = {{"max_ratio_to_bound", c.max_ratio_to_bound}, {"at", c.at}, {"final_squared_error", c.final_squared_error},
                         {"final_bound", c.final_bound}, {"bound", gains.bound.formula},
                         {"first_above_bound", c.first_above_bound}, {"floor_last_quarter", c.floor},
                         {"note", "e = (x1 measured, x2, x3 from filtered differences) - xhat: the sensors' floor is in it; if the log came "
                                  "from hysim experiment it is a virtual experiment, not the paper's rig"}};
      text += fmt::format("rotor: max e'e / bound = {:.3g} at t = {:.3g} s; e'e(end) = {:.3g}, bound(end) = {:.3g}; e'e floor (last quarter) "
                          "{:.3g}; {}\n", c.max_ratio_to_bound, c.at, c.final_squared_error, c.final_bound, c.floor,
                          c.first_above_bound < 0.0 ? std::string("under the bound throughout")
                                                    : fmt::format("above the (nominal, noise-free) bound from t = {:.3g} s: the model error and "
                                                                  "encoder floor, which the bound does not cover", c.first_above_bound));
    }
  }
  if (args.as_json) fmt::print("{}\n", j.dump(2));
  else fmt::print("{}", text);
  return exit_ok;
}

void add_estimate_command(CLI::App& root) {
  auto args = std::make_shared<EstimateArguments>();
  CLI::App* cmd = root.add_subcommand("estimate", "run the paper's observer online over a logged experiment (CSV)");
  cmd->add_option("system", args->system, "beam (PWL observer, y1 in, y2 validation) or rotor (Lur'e observer, x1 in, x2 x3 validation)")
      ->required()
      ->check(CLI::IsMember({"beam", "rotor"}));
  cmd->add_option("--data", args->data, "the log: CSV with a header naming the columns")->required();
  auto* spec = cmd->add_option("--spec", args->spec, "JSON column spec (as hysim experiment --spec-out writes); else the options below");
  cmd->add_option_function<std::string>("--time", [args](const std::string& v) { args->time = v; }, "time column (t)");
  cmd->add_option_function<std::vector<std::string>>("--inputs", [args](const std::vector<std::string>& v) { args->inputs = v; args->inputs_given = true; }, "input column(s) (u)");
  cmd->add_option_function<std::vector<std::string>>("--outputs", [args](const std::vector<std::string>& v) { args->outputs = v; args->outputs_given = true; }, "measured output column (beam y1, rotor x1)");
  cmd->add_option_function<std::vector<std::string>>("--validation", [args](const std::vector<std::string>& v) { args->validation = v; args->validation_given = true; }, "validation column(s) (beam y2, rotor x2 x3)");
  (void)spec;
  cmd->add_option("--gains", args->gains, "paper, designed (LMI synthesis now) or a gains file (docs/gains-file.md), e.g. from `hysim design ... --json` (re-checked)")->capture_default_str();
  cmd->add_option("--out", args->out, "estimates CSV: t, the estimate, e_<validation>");
  cmd->add_flag("--compare", args->compare, "the paper's comparison: beam e_o vs e_m, rotor e'e vs the bound (always in --json)");
  cmd->add_option_function<std::string>("--steady-from", [args](const std::string& v) { args->steady_from = parse_real("--steady-from", v); },
                                        "beam: the comparison's maxima over t >= this (default: the log's second half)");
  cmd->add_flag("--json", args->as_json, "print the result as JSON");
  cmd->callback([args] { exit_code() = run(*args); });
}

const CommandRegistration estimate_registration{61, &add_estimate_command};

}  // namespace
}  // namespace hysim::cli
