#include "command_registry.hpp"

#include <algorithm>
#include <utility>
#include <vector>

namespace hysim::cli {
namespace {

// Function-local static: registrations run during static initialisation of other files.
std::vector<std::pair<int, CommandFactory>>& registry() {
  static std::vector<std::pair<int, CommandFactory>> commands;
  return commands;
}

}  // namespace

CommandRegistration::CommandRegistration(int order, CommandFactory factory) { registry().emplace_back(order, factory); }

int& exit_code() {
  static int code = 0;
  return code;
}

void add_registered_commands(CLI::App& root) {
  auto commands = registry();
  std::stable_sort(commands.begin(), commands.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  for (const auto& [order, factory] : commands) factory(root);
}

}  // namespace hysim::cli
