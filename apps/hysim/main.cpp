// hysim: simulate hybrid and non-smooth systems and design observers for them.
#include <fmt/format.h>

#include <exception>

#include "command_registry.hpp"

int main(int argc, char** argv) {
  CLI::App app{"hysim - hybrid and non-smooth dynamical systems: simulation and observer design"};
  app.require_subcommand(1);
  hysim::cli::add_registered_commands(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const std::exception& e) {
    // Models and options validate themselves and throw with a message naming the culprit.
    fmt::print(stderr, "hysim: error: {}\n", e.what());
    return hysim::cli::exit_bad_input;
  }
  return hysim::cli::exit_code();
}
