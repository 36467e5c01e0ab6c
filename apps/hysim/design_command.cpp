// `hysim design beam|rotor`: LMI synthesis (or, with --verify-paper, verification) of the paper's
// observer gains, with the certificate re-checked in the model's original coordinates
// (hysim/runs/design_report.hpp does the work; Python's hysim.design() calls the same).
//
//   hysim design beam                         # maximise the decay rate alpha, report gains and certificate
//   hysim design rotor --objective gain --nu 0.05 --json
//   hysim design beam --verify-paper          # do the paper's L1, L2 satisfy (4a)-(4b)?
#include <fmt/format.h>

#include <memory>

#include "command_registry.hpp"
#include "hysim/runs/design_report.hpp"
#include "hysim/runs/strict_numbers.hpp"

namespace hysim::cli {

using namespace runs;  // the runs the CLI shares with the Python module

namespace {

struct DesignArguments {
  DesignRequest request;
  bool as_json = false;
};

void add_design_command(CLI::App& root) {
  auto args = std::make_shared<DesignArguments>();
  CLI::App* cmd = root.add_subcommand("design", "LMI synthesis or verification of observer gains for the paper's beam or rotor");
  cmd->add_option("system", args->request.system, "beam (PWL observer, LMIs (4a)-(4b)) or rotor (Lur'e observer, LMI (14))")
      ->required()
      ->check(CLI::IsMember({"beam", "rotor"}));
  cmd->add_option_function<std::string>(
         "--objective",
         [args](const std::string& v) {
           args->request.objective = v;
           args->request.objective_given = true;
         },
         "decay (maximise the coordinate-free decay rate alpha, default), mu or nu (maximise the paper's mu/nu), "
         "gain (minimise the gain for a fixed mu/nu), feasible (any certificate for a fixed mu/nu)")
      ->check(CLI::IsMember({"decay", "mu", "nu", "gain", "feasible"}));
  auto* mu = cmd->add_option_function<std::string>("--mu", [args](const std::string& v) { args->request.mu = parse_real("--mu", v); }, "mu of (4) for gain/feasible (beam)");
  auto* nu = cmd->add_option_function<std::string>("--nu", [args](const std::string& v) { args->request.nu = parse_real("--nu", v); }, "nu of (14) for gain/feasible (rotor)");
  mu->excludes(nu);
  nu->excludes(mu);
  cmd->add_option_function<std::string>("--kappa", [args](const std::string& v) { args->request.kappa = parse_real("--kappa", v); }, "conditioning bound on P in balanced coordinates");
  cmd->add_option_function<std::string>("--gain-bound", [args](const std::string& v) { args->request.gain_bound = parse_real("--gain-bound", v); },
                                   "bound on |P L| in balanced coordinates (decay, feasible)");
  cmd->add_flag("--verify-paper", args->request.verify_paper, "verify the paper's gains instead of synthesising new ones");
  cmd->add_option("--loop-slope", args->request.loop_slope,
                  "rotor: m of the loop transformation, 'exact' (steepest descent of law (18), makes it monotone) or "
                  "'paper' (m = -0.02 as printed, which does not)")
      ->check(CLI::IsMember({"exact", "paper"}))
      ->capture_default_str();
  cmd->add_flag("--solver-output", args->request.solver_output, "let CSDP print its iteration log");
  cmd->add_flag("--json", args->as_json, "print the result as JSON");
  cmd->callback([args] {
    const DesignOutcome d = design_observer(args->request);
    if (args->as_json)
      fmt::print("{}\n", d.json.dump(2));
    else
      fmt::print("{}", d.text);
    exit_code() = d.feasible ? exit_ok : exit_run_failed;
  });
}

const CommandRegistration design_registration{30, &add_design_command};

}  // namespace
}  // namespace hysim::cli
