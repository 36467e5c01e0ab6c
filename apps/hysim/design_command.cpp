// `hysim design beam|rotor`: LMI synthesis (or, with --verify-paper, verification) of the paper's
// observer gains, with the certificate re-checked in the model's original coordinates
// (hysim/runs/design_report.hpp does the work; Python's hysim.design() calls the same).
//
//   hysim design beam                         # maximise the decay rate alpha, report gains and certificate
//   hysim design rotor --objective gain --nu 0.05 --json
//   hysim design beam --verify-paper          # do the paper's L1, L2 satisfy (4a)-(4b)?
//   hysim design fe-beam --modes 12 --compare-sdp --certificate-out cert.json
#include <fmt/format.h>

#include <cmath>
#include <memory>
#include <optional>

#include "command_registry.hpp"
#include "hysim/core/errors.hpp"
#include "output_file.hpp"
#include "hysim/runs/design_report.hpp"
#include "hysim/runs/strict_numbers.hpp"

namespace hysim::cli {

using namespace runs;  // the runs the CLI shares with the Python module

namespace {

struct DesignArguments {
  DesignRequest request;
  bool as_json = false;
  std::string certificate_out;
};

void add_design_command(CLI::App& root) {
  auto args = std::make_shared<DesignArguments>();
  CLI::App* cmd = root.add_subcommand("design", "LMI synthesis or verification of observer gains for the paper's beam or rotor, or the finite-element beam's by the circle criterion");
  cmd->add_option("system", args->request.system,
                  "beam (PWL observer, LMIs (4a)-(4b)), rotor (Lur'e observer, LMI (14)) or fe-beam (the finite-element beam, "
                  "common gain certified without an SDP)")
      ->required()
      ->check(CLI::IsMember({"beam", "rotor", "fe-beam"}));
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
  cmd->add_option_function<std::string>(
      "--modes",
      [args](const std::string& v) {
        const double modes = parse_real("--modes", v);
        if (modes != std::floor(modes) || std::abs(modes) > 1e6) throw ArgumentError(fmt::format("--modes: '{}' is not a whole number of modes", v));
        args->request.modes = static_cast<int>(modes);
      },
      "fe-beam: modes of the modal reduction (2 states each), 1..112 (default 24)");
  cmd->add_flag("--full", args->request.full, "fe-beam: all 112 modes, the 224-state model (in its modal basis)");
  cmd->add_flag("--physical", args->request.physical, "fe-beam with --full: the model in its physical coordinates (w, theta per node)");
  cmd->add_option_function<std::string>("--gain-weight", [args](const std::string& v) { args->request.gain_weight = parse_real("--gain-weight", v); },
                                        "fe-beam: gamma of P L = (gamma/2) C^T in balanced coordinates (default 200)");
  cmd->add_option_function<std::string>("--target-alpha", [args](const std::string& v) { args->request.target_alpha = parse_real("--target-alpha", v); },
                                        "fe-beam: synthesise the gain for this decay rate [1/s] instead of the fastest (smaller gains)");
  cmd->add_flag("--compare-sdp", args->request.compare_sdp, "fe-beam: also CSDP's largest alpha for the same gain (up to 48 states: 190 s there)");
  cmd->add_option("--certificate-out", args->certificate_out, "fe-beam: write A1, A2, C, H, L, P, lambda, alpha as JSON to this file");
  cmd->add_flag("--solver-output", args->request.solver_output, "let CSDP print its iteration log");
  cmd->add_flag("--json", args->as_json, "print the result as JSON");
  cmd->callback([args] {
    if (!args->certificate_out.empty() && args->request.system != "fe-beam")
      throw ArgumentError("--certificate-out belongs to fe-beam");
    std::optional<OutputFile> certificate_file;
    if (!args->certificate_out.empty()) certificate_file.emplace("--certificate-out", args->certificate_out);  // fails now, not after the design
    const DesignOutcome d = design_observer(args->request);
    if (certificate_file) certificate_file->commit([&](std::ostream& o) { o << d.certificate_matrices.dump(1) << "\n"; });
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
