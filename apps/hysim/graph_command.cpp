// hysim graph <model>: the mode graph in Graphviz DOT (pipe into `dot -Tpng`).
#include <fmt/format.h>

#include "command_registry.hpp"
#include "hysim/core/errors.hpp"
#include "hysim/core/mechanics/contact_phase.hpp"
#include "hysim/runs/inclusion_runs.hpp"
#include "hysim/runs/model_arguments.hpp"

namespace hysim::cli {

using namespace runs;  // the runs the CLI shares with the Python module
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
    if (const models::MechanicalModelEntry* mechanical = models::find_mechanical_model(model)) {
      // Phases are per contact (the solvers never enumerate their combinations): one small graph
      // per contact, with the event labels both paradigms use.
      const models::MechanicalModel m = mechanical->model(mechanical->defaults());
      std::string dot = fmt::format("digraph \"{}\" {{\n  // per-contact phases; a run's mode is their combination\n", mechanical->name);
      for (int i = 0; i < m.contacts(); ++i) {
        const std::string c = m.contact_name(i);
        dot += fmt::format("  subgraph \"cluster_{0}\" {{\n    label = \"{0}\";\n    \"{0}/free\" [label = \"free\"];\n"
                           "    \"{0}/contact\" [label = \"contact\"];\n"
                           "    \"{0}/free\" -> \"{0}/free\" [label = \"{1}\"];\n"
                           "    \"{0}/free\" -> \"{0}/contact\" [label = \"{2}\"];\n"
                           "    \"{0}/contact\" -> \"{0}/free\" [label = \"{3}\"];\n  }}\n",
                           c, contact_event_label(m.contacts(), c, ContactEvent::impact), contact_event_label(m.contacts(), c, ContactEvent::closes),
                           contact_event_label(m.contacts(), c, ContactEvent::opens));
        if (m.friction_of(i) > 0.0) {
          // With friction a held contact sticks ("contact") or slides ("slip").
          dot.resize(dot.size() - 4);  // reopen the cluster ("  }\n")
          dot += fmt::format("    \"{0}/slip\" [label = \"slip (mu = {1:g})\"];\n", c, m.friction_of(i));
          for (const auto& [from, to] : {std::pair{ContactPhase::contact, ContactPhase::slip}, {ContactPhase::slip, ContactPhase::contact},
                                         {ContactPhase::free, ContactPhase::slip}, {ContactPhase::slip, ContactPhase::free}})
            dot += fmt::format("    \"{0}/{1}\" -> \"{0}/{2}\" [label = \"{3}\"];\n", c, to_string(from), to_string(to),
                               contact_transition_label(m.contacts(), c, from, to));
          dot += "  }\n";
        }
      }
      fmt::print("{}}}\n", dot);
      return;
    }
    if (const models::ComplementarityModelEntry* circuit = models::find_complementarity_model(model)) {
      // As for contacts: each pair switches on its own, a run's mode is the set of pairs on.
      const models::ComplementarityModel m = circuit->model(circuit->defaults());
      std::string dot = fmt::format("digraph \"{}\" {{\n  // per-pair phases; a run's mode is the set of pairs that are on\n", circuit->name);
      for (int i = 0; i < m.system.pair_count(); ++i)
        dot += fmt::format("  subgraph \"cluster_{0}\" {{\n    label = \"{0}\";\n    \"{0}/off\" [label = \"off\"];\n"
                           "    \"{0}/on\" [label = \"on\"];\n"
                           "    \"{0}/off\" -> \"{0}/on\" [label = \"{1}\"];\n"
                           "    \"{0}/on\" -> \"{0}/off\" [label = \"{2}\"];\n  }}\n",
                           m.system.pair_name(i), m.system.switch_label(i, true), m.system.switch_label(i, false));
      fmt::print("{}}}\n", dot);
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
