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
#include "output_file.hpp"
#include "hysim/runs/simulate.hpp"

namespace hysim::cli {

using namespace runs;  // the runs the CLI shares with the Python module
namespace {

// What the user typed: the run's arguments as text (runs::SimulateInput), and the output files.
struct SimulateArguments {
  runs::SimulateInput input;
  std::string samples_csv, events_csv;
  bool json = false;
};

struct SimulateOptions {
  CLI::Option *out, *events_out;
};

// An option whose text the input keeps only if it is given (numbers are converted strictly by
// runs::plan_simulation once the model, and so which options apply, is known).
CLI::Option* text_option(CLI::App* cmd, const std::string& name, std::optional<std::string>& field, const std::string& help) {
  return cmd->add_option_function<std::string>(name, [&field](const std::string& v) { field = v; }, help);
}

void run_simulation(SimulateArguments& args, const SimulateOptions& opt) {
  args.input.samples_wanted = opt.out->count() > 0;
  const runs::SimulatePlan plan = runs::plan_simulation(args.input);

  // The output paths are checked, and the files reserved, before the run.
  std::vector<std::pair<std::string, std::string>> paths;
  if (opt.out->count()) paths.emplace_back("--out", args.samples_csv);
  if (opt.events_out->count()) paths.emplace_back("--events-out", args.events_csv);
  require_distinct_paths(paths);
  std::optional<OutputFile> samples_file, events_file;
  if (opt.out->count()) samples_file.emplace("--out", args.samples_csv);
  if (opt.events_out->count()) events_file.emplace("--events-out", args.events_csv);

  const runs::RunReport run = runs::run_simulation(plan);

  if (run.usable) {
    if (samples_file) samples_file->commit([&](std::ostream& o) { runs::write_samples_csv(o, run.arc, run.states); });
    if (events_file) events_file->commit([&](std::ostream& o) { runs::write_events_csv(o, run.arc, run.states); });
  }
  if (args.json) {
    fmt::print("{}\n", runs::run_json(run).dump(2));
  } else {
    fmt::print("{}", runs::run_text(run));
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
  cmd->add_option("model", args.input.model, "Model name (see `hysim list`)")->required();
  text_option(cmd, "--solver", args.input.solver,
                               "event (default; every model but circuits), moreau (inclusion models; circuits, their default), moreau-jean or hybrid "
                               "(mechanical models)")
                   ->check(CLI::IsMember({"event", "moreau", "moreau-jean", "hybrid"}));
  text_option(cmd, "--t-end", args.input.t_end, "End time, > 0 (default: the model's; see hysim list --params MODEL)")->type_name("T");
  text_option(cmd, "--x0", args.input.x0, "Initial state, comma-separated, in the model's state order (see hysim list --params MODEL)")
      ->type_name("A,B,...")
      ->allow_extra_args(false);
  cmd->add_option("--param", args.input.parameters, "Set a model parameter, NAME=VALUE (repeatable; see hysim list --params MODEL)")
      ->type_name("NAME=VALUE")
      ->allow_extra_args(false);
  text_option(cmd, "--rtol", args.input.rtol, "event: relative tolerance, in (0, 1) (default 1e-8)")->type_name("R");
  text_option(cmd, "--atol", args.input.atol, "event: absolute tolerance, > 0 (default 1e-10)")->type_name("A");
  text_option(cmd, "--method", args.input.method, "event: CVODE multistep method, bdf (default) or adams")
                   ->check(CLI::IsMember({"bdf", "adams"}));
  text_option(cmd, "--max-jumps", args.input.max_jumps, "event: stop (status jump_limit, exit 0) after N jumps")->type_name("N");
  text_option(cmd, "--max-held-contacts", args.input.max_held_contacts,
                                          "event (mechanical models): stop (status contact_limit) once more than N contacts are held; "
                                          "hybrid: hand over to Moreau-Jean there")
                              ->type_name("N");
  text_option(cmd, "--max-steps", args.input.max_steps, "event: give up (status solver_failure, exit 1) after N CVODE steps")
                      ->type_name("N");
  text_option(cmd, "--h", args.input.h, "moreau, moreau-jean: step size, > 0 (default 1e-3; a circuit's own, see hysim list)")->type_name("H");
  text_option(cmd, "--theta", args.input.theta, "moreau: theta in [0.5, 1] (default 1; circuits 0.5); moreau-jean: on forces and positions (default 0.5)")
                  ->type_name("THETA");
  text_option(cmd, "--gamma", args.input.gamma, "moreau-jean: a contact is active when g + gamma h U <= 0, gamma in [0, 1] (default 0.5)")
                  ->type_name("GAMMA");
  text_option(cmd, "--law", args.input.law,
                            "moreau, theta < 1: split (default: the theta-rule on the law's continuous part) or implicit "
                            "(the whole law at the step end, as Siconos)")
                ->check(CLI::IsMember({"split", "implicit"}));
  text_option(cmd, "--output-interval", args.input.output_interval, "Sample spacing of the --out CSV, >= 0 (0: events and end points only)")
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
