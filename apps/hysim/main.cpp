// hysim: simulate hybrid and non-smooth systems and design observers for them.
//
// Exit codes (also in `hysim --help`): 0 success (for simulate also a Zeno stop or the jump limit,
// findings about the model); 1 the computation ran but did not succeed (a failed run, gains not
// certified, an infeasible design); 2 bad input (unknown command, option, model or parameter, a
// malformed or meaningless number, an unwritable output path), reported before any work is done.
// With --json anywhere on the command line an error is also one JSON object on stdout:
//   {"status": "bad_input", "error": "...", "exit_code": 2}
#include <fmt/format.h>

#include <algorithm>
#include <exception>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <string_view>

#include "command_registry.hpp"
#include "hysim/experiments/output_file.hpp"

namespace {

using namespace hysim::cli;

std::string command_names(const CLI::App& app) {
  std::string names;
  for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; }))
    names += fmt::format("{}{}", names.empty() ? "" : ", ", sub->get_name());
  return names;
}

bool is_command(const CLI::App& app, std::string_view word) {
  for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; }))
    if (sub->get_name() == word) return true;
  return false;
}

// The subcommand the arguments name (the first word that is one), or "" if none.
std::string named_command(const CLI::App& app, int argc, char** argv) {
  for (int i = 1; i < argc; ++i)
    if (is_command(app, argv[i])) return argv[i];
  return "";
}

// CLI11 says "A subcommand is required" for `hysim frobnicate`; name the word instead.
void require_known_command(const CLI::App& app, int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    const std::string_view arg = argv[i];
    if (arg == "-h" || arg == "--help") return;
    if (arg == "--json") continue;  // it belongs after the command, but it already says how to report errors
    if (arg.starts_with('-'))
      throw std::invalid_argument(fmt::format("unknown option '{}' before the command (hysim COMMAND [OPTIONS]; commands: {})", arg,
                                              command_names(app)));
    if (!is_command(app, arg))
      throw std::invalid_argument(fmt::format("unknown command '{}' (commands: {})", arg, command_names(app)));
    return;
  }
  throw std::invalid_argument(fmt::format("no command given (commands: {}; hysim --help shows them)", command_names(app)));
}

int report_error(bool json, int code, std::string_view status, const std::string& message) {
  fmt::print(stderr, "hysim: error: {}\n", message);
  if (json) fmt::print("{}\n", nlohmann::json{{"status", status}, {"error", message}, {"exit_code", code}}.dump(2));
  return code;
}

}  // namespace

int main(int argc, char** argv) {
  // Ctrl-C, SIGTERM, SIGHUP during a run: the output files reserved so far leave no temporaries.
  hysim::experiments::remove_output_temporaries_on_signals();
  const bool json = std::any_of(argv + 1, argv + argc, [](const char* a) { return std::string_view(a) == "--json"; });
  // Named "hysim" whatever the path it is run by, so usage lines read the same everywhere (docs/cli.md).
  CLI::App app{"hysim - hybrid and non-smooth dynamical systems: simulation and observer design", "hysim"};
  app.require_subcommand(1);
  app.footer(
      "Exit codes:\n"
      "  0  success (simulate: also a Zeno stop or the jump limit, reported in the status)\n"
      "  1  the computation ran but did not succeed: a failed run (no output file is written), gains not\n"
      "     certified, an infeasible design\n"
      "  2  bad input: unknown command, option, model or parameter, a malformed or meaningless number,\n"
      "     an option that does not apply, an unusable output path; nothing is run\n"
      "With --json, an error is also a JSON object on stdout: {\"status\": \"bad_input\", \"error\": \"...\"}");
  add_registered_commands(app);
  std::string command;
  try {
    command = named_command(app, argc, argv);
    require_known_command(app, argc, argv);
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == static_cast<int>(CLI::ExitCodes::Success)) return app.exit(e);  // --help
    std::string message = e.what();
    if (message == "A subcommand is required") message = fmt::format("no command given (commands: {})", command_names(app));
    const std::string where = command.empty() ? std::string("hysim") : fmt::format("hysim {}", command);
    return report_error(json, exit_bad_input, "bad_input", fmt::format("{}: {} (see {} --help)", where, message, where));
  } catch (const std::invalid_argument& e) {
    // ArgumentError, ModelError: models and options validate themselves and name the culprit.
    return report_error(json, exit_bad_input, "bad_input", command.empty() ? e.what() : fmt::format("hysim {}: {}", command, e.what()));
  } catch (const std::exception& e) {
    return report_error(json, exit_run_failed, "error", command.empty() ? e.what() : fmt::format("hysim {}: {}", command, e.what()));
  }
  return exit_code();
}
