// hysim list: the models the other subcommands accept.
#include <fmt/format.h>

#include "command_registry.hpp"
#include "inclusion_models.hpp"
#include "model_registry.hpp"

namespace hysim::cli {
namespace {

void add_list_command(CLI::App& root) {
  auto* cmd = root.add_subcommand("list", "List the available models");
  cmd->callback([] {
    fmt::print("Hybrid automata (hysim simulate <model> --solver event):\n");
    for (const auto& m : hybrid_models()) {
      const auto ha = m.build();
      fmt::print("  {:<16} {} [{} modes, {} transitions, n = {}]\n", m.name, m.description, ha.mode_count(),
                 ha.transition_count(), ha.state_dim());
    }
    fmt::print("Differential inclusions (hysim simulate <model> --solver moreau|event):\n");
    for (const auto& m : inclusion_models()) {
      const auto model = m.build();
      fmt::print("  {:<16} {} [n = {}, l = {}]\n", m.name, m.description, model.system.state_dim(), model.map.dimension());
    }
  });
}

const CommandRegistration list_registration{10, &add_list_command};

}  // namespace
}  // namespace hysim::cli
