#pragma once
// Subcommands of the `hysim` tool register themselves, so adding one is adding one file:
//
//   void add_design_command(CLI::App& root) { auto* cmd = root.add_subcommand("design", "..."); ... }
//   static const hysim::cli::CommandRegistration design_registration{30, &add_design_command};
//
// `order` fixes where the subcommand appears in `hysim --help` (smaller first).
#include <CLI/CLI.hpp>

namespace hysim::cli {

using CommandFactory = void (*)(CLI::App& root);

struct CommandRegistration {
  CommandRegistration(int order, CommandFactory factory);
};

/// Adds every registered subcommand to `root`, in increasing order.
void add_registered_commands(CLI::App& root);

/// A subcommand's callback stores its exit code here; main() returns it.
int& exit_code();

/// Exit codes shared by all subcommands.
inline constexpr int exit_ok = 0;
inline constexpr int exit_run_failed = 1;  ///< the computation ran but did not succeed (status says why)
inline constexpr int exit_bad_input = 2;   ///< invalid arguments or model

}  // namespace hysim::cli
