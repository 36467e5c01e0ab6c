// hysim observe beam|rotor [--mode monolithic|sampled] [--h H] [--t-end T] [--gains paper|designed|FILE.json]
//                          [--out DIR] [--json]
// One of the paper's observer experiments (Fig. 3: beam, Fig. 6: rotor), run one of two ways; the
// figures and the findings (where the framework disagrees with the paper) on stdout, the CSVs in DIR.
//
//   hysim observe beam --mode sampled --h 1e-4 --json
//   hysim observe rotor --gains designed --out out/
#include <fmt/format.h>

#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>

#include "command_registry.hpp"
#include "hysim/core/errors.hpp"
#include "hysim/experiments/output_file.hpp"
#include "hysim/runs/observe_report.hpp"
#include "hysim/runs/strict_numbers.hpp"

namespace hysim::cli {

using namespace runs;  // the runs the CLI shares with the Python module
namespace {

struct ObserveArguments {
  ObserveRequest request;
  std::string system;
  std::string mode = "monolithic";
  std::string out;
  bool json = false;
};

void print_text(const nlohmann::json& j) {
  for (const auto& [key, value] : j.items()) {
    if (key == "findings") continue;
    fmt::print("{:<26} {}\n", key, value.dump());
  }
  for (const auto& f : j["findings"]) fmt::print("finding: {}\n", f.get<std::string>());
}

void add_observe_command(CLI::App& root) {
  auto args = std::make_shared<ObserveArguments>();
  auto* cmd = root.add_subcommand("observe", "Run the paper's observer experiment for the beam (Fig. 3) or the rotor (Fig. 6)");
  cmd->add_option("system", args->system, "beam or rotor")->required();
  cmd->add_option("--mode", args->mode,
                  "monolithic (plant and observer as one system: event-driven product for the beam, Moreau for the "
                  "rotor) or sampled (plant event-driven, observer stepped every --h)")
      ->capture_default_str();
  cmd->add_option_function<std::string>("--h", [args](const std::string& v) { args->request.h = parse_real("--h", v); },
                                        "observer sample period (sampled), Moreau step (rotor monolithic), output interval "
                                        "(beam monolithic); default 1e-4 (beam), 1e-3 (rotor)");
  cmd->add_option_function<std::string>("--t-end", [args](const std::string& v) { args->request.t_end = parse_real("--t-end", v); },
                                        "end time [s]; default 2 (beam), 10 (rotor), as in the paper");
  cmd->add_option("--gains", args->request.gains,
                  "paper (as printed), designed (certified by hysim's LMI design) or a gains file (docs/gains-file.md), "
                  "e.g. the output of hysim design --json")
      ->capture_default_str();
  cmd->add_option("--out", args->out, "directory for the CSV of the run");
  cmd->add_flag("--json", args->json, "print the result as JSON");
  cmd->callback([args] {
    if (args->mode != "monolithic" && args->mode != "sampled")
      throw ArgumentError(fmt::format("--mode: '{}' is neither monolithic nor sampled", args->mode));
    args->request.integration = args->mode == "sampled" ? ObserverIntegration::sampled : ObserverIntegration::monolithic;
    args->request.system = experiments::paper_system_from_string(args->system);
    args->request.validate();
    if (!args->out.empty()) experiments::prepare_output_directory("--out", args->out);
    const std::string csv = args->out.empty() ? "" : (std::filesystem::path(args->out) /
                                                      fmt::format("{}_{}.csv", args->system, args->mode)).string();
    nlohmann::json j;
    if (args->request.system == PaperSystem::beam) {
      const BeamOutcome o = run_beam(args->request);
      if (!csv.empty()) write_beam_csv(csv, o);
      j = beam_json(o);
    } else {
      const RotorOutcome o = run_rotor(args->request);
      if (!csv.empty()) write_rotor_csv(csv, o);
      j = rotor_json(o);
    }
    if (!csv.empty()) j["csv"] = csv;
    if (args->json)
      fmt::print("{}\n", j.dump(2));
    else
      print_text(j);
    exit_code() = exit_ok;
  });
}

const CommandRegistration observe_registration{40, &add_observe_command};

}  // namespace
}  // namespace hysim::cli
