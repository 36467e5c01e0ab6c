// hysim graph <model>: the mode graph in Graphviz DOT (pipe into `dot -Tpng`).
#include <fmt/format.h>

#include "command_registry.hpp"
#include "hysim/core/errors.hpp"
#include "inclusion_runs.hpp"
#include "model_arguments.hpp"

namespace hysim::cli {
namespace {

void add_graph_command(CLI::App& root) {
  auto* cmd = root.add_subcommand("graph", "Print a model's mode graph in Graphviz DOT");
  static std::string model;
  cmd->add_option("model", model, "Model name (see `hysim list`)")->required();
  cmd->callback([] {
    if (const InclusionModelEntry* inclusion = models::find_inclusion_model(model)) {
      // The stick/slip automaton that `hysim simulate <model> --solver event` runs.
      const models::InclusionModel m = inclusion->model(inclusion->defaults());
      fmt::print("{}", stick_slip_automaton_of(m).to_dot(m.name));
      return;
    }
    const HybridModelEntry* entry = models::find_hybrid_model(model);
    if (!entry)
      throw ArgumentError(fmt::format("unknown model '{}' (models: {})", model, models::model_names()));
    fmt::print("{}", entry->automaton(entry->defaults()).to_dot(entry->name));
  });
}

const CommandRegistration graph_registration{40, &add_graph_command};

}  // namespace
}  // namespace hysim::cli
