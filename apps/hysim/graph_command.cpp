// hysim graph <model>: the mode graph in Graphviz DOT (pipe into `dot -Tpng`).
#include <fmt/format.h>

#include "command_registry.hpp"
#include "hysim/core/errors.hpp"
#include "inclusion_models.hpp"
#include "model_registry.hpp"

namespace hysim::cli {
namespace {

void add_graph_command(CLI::App& root) {
  auto* cmd = root.add_subcommand("graph", "Print a model's mode graph in Graphviz DOT");
  static std::string model;
  cmd->add_option("model", model, "Model name (see `hysim list`)")->required();
  cmd->callback([] {
    if (const InclusionModelEntry* inclusion = find_inclusion_model(model)) {
      // The stick/slip automaton that `hysim simulate <model> --solver event` runs.
      const models::InclusionModel m = inclusion->build(ParameterValues(inclusion->parameters));
      fmt::print("{}", stick_slip_automaton_of(m).to_dot(m.name));
      return;
    }
    const HybridModelEntry* entry = find_hybrid_model(model);
    if (!entry)
      throw ArgumentError(fmt::format("unknown model '{}' (models: {}, {})", model, hybrid_model_names(), inclusion_model_names()));
    fmt::print("{}", entry->build(ParameterValues(entry->parameters)).to_dot(entry->name));
  });
}

const CommandRegistration graph_registration{40, &add_graph_command};

}  // namespace
}  // namespace hysim::cli
