// hysim list [--params MODEL]: the models the other subcommands accept; with --params, one
// model's parameters (defaults and units), state, default initial state and horizon.
#include <fmt/format.h>

#include "command_registry.hpp"
#include "hysim/core/errors.hpp"
#include "hysim/runs/model_arguments.hpp"

namespace hysim::cli {

using namespace runs;  // the runs the CLI shares with the Python module
namespace {

void print_model_details(const std::string& name, const std::string& kind, const std::vector<ModelParameter>& parameters,
                         const std::vector<StateVariable>& states, const Vector& x0, double t_end, const std::string& modes) {
  fmt::print("{} ({})\n", name, kind);
  fmt::print("parameters (--param NAME=VALUE):\n");
  if (parameters.empty()) fmt::print("  none\n");
  for (const ModelParameter& p : parameters)
    fmt::print("  {:<14} = {:<8g} {:<7} {}\n", p.name, p.default_value, p.unit.empty() ? "-" : p.unit, p.description);
  fmt::print("state (--x0):\n");
  for (std::size_t k = 0; k < states.size(); ++k)
    fmt::print("  {:<14} = {:<8g} {}\n", states[k].name, x0[static_cast<Eigen::Index>(k)], states[k].unit.empty() ? "-" : states[k].unit);
  fmt::print("end time (--t-end): {:g}\n", t_end);
  fmt::print("modes: {}\n", modes);
}

void print_parameters(const std::string& name) {
  if (const HybridModelEntry* entry = models::find_hybrid_model(name)) {
    const auto automaton = entry->automaton(entry->defaults());
    std::string modes;
    for (const auto& m : automaton.mode_names()) modes += fmt::format("{}{}", modes.empty() ? "" : ", ", m);
    print_model_details(entry->name, "hybrid automaton; --solver event", entry->parameters, entry->states, entry->initial_state,
                        entry->default_t_end, modes);
    return;
  }
  if (const InclusionModelEntry* entry = models::find_inclusion_model(name)) {
    const models::InclusionModel model = entry->model(entry->defaults());
    print_model_details(entry->name, "differential inclusion; --solver event or moreau", entry->parameters, entry->states, model.x0,
                        model.t_end, "stick, slip+, slip- (the phases of the set-valued law)");
    return;
  }
  if (const models::MechanicalModelEntry* entry = models::find_mechanical_model(name)) {
    const models::MechanicalModel model = entry->model(entry->defaults());
    const bool friction = !model.lagrangian && model.system.has_friction();
    print_model_details(entry->name,
                        friction           ? "mechanical model with friction; --solver moreau-jean"
                        : model.lagrangian ? "nonlinear Lagrangian model; --solver moreau-jean"
                                           : "mechanical model; --solver event, moreau-jean or hybrid",
                        entry->parameters, model.states, model.x0(), model.t_end,
                        friction ? fmt::format("free, contact (sticking), slip per contact ({} contacts; events: impact, free->contact, "
                                               "contact->free, contact->slip, slip->contact, free->slip, slip->free)",
                                               model.contacts())
                                 : fmt::format("free, contact per contact ({} contacts; events: impact, free->contact, contact->free)",
                                               model.contacts()));
    return;
  }
  if (const models::ComplementarityModelEntry* entry = models::find_complementarity_model(name)) {
    const models::ComplementarityModel model = entry->model(entry->defaults());
    std::string pairs;
    for (int i = 0; i < model.system.pair_count(); ++i) pairs += (i ? ", " : "") + model.system.pair_name(i);
    print_model_details(entry->name, fmt::format("complementarity system; --solver moreau, default step --h {:g}", model.h), entry->parameters,
                        model.states, model.x0, model.t_end,
                        fmt::format("the sets of pairs that are on, \"off\" for none (pairs: {}; events: <pair>:off->on, <pair>:on->off)", pairs));
    return;
  }
  throw ArgumentError(fmt::format("--params: unknown model '{}' (models: {})", name, models::model_names()));
}

void add_list_command(CLI::App& root) {
  static std::string params_of;
  auto* cmd = root.add_subcommand("list", "List the available models (--params MODEL: its parameters, state and defaults)");
  auto* params = cmd->add_option("--params", params_of, "Show this model's parameters with defaults and units")->type_name("MODEL");
  cmd->callback([params] {
    if (params->count()) return print_parameters(params_of);
    fmt::print("Hybrid automata (hysim simulate <model>):\n");
    for (const auto& m : models::hybrid_models()) {
      const auto ha = m.automaton(m.defaults());
      fmt::print("  {:<19} {} [{} modes, {} transitions, state {}]\n", m.name, m.description, ha.mode_count(), ha.transition_count(),
                 describe_states(m.states));
    }
    fmt::print("Differential inclusions (hysim simulate <model> --solver moreau|event):\n");
    for (const auto& m : models::inclusion_models()) {
      const auto model = m.model(m.defaults());
      fmt::print("  {:<19} {} [state {}, l = {}]\n", m.name, m.description, describe_states(m.states), model.inclusion.map.dimension());
    }
    fmt::print("Mechanical models with impacts (hysim simulate <model> --solver event|moreau-jean):\n");
    for (const auto& m : models::mechanical_models()) {
      const auto model = m.model(m.defaults());
      fmt::print("  {:<19} {} [{} dofs, {} contacts{}]\n", m.name, m.description, model.dofs(), model.contacts(),
                 model.lagrangian                 ? ", nonlinear: moreau-jean only"
                 : model.system.has_friction()   ? ", friction: moreau-jean only"
                                                  : "");
    }
    fmt::print("Complementarity systems, circuits with ideal diodes (hysim simulate <model>, time-stepping):\n");
    for (const auto& m : models::complementarity_models()) {
      const auto model = m.model(m.defaults());
      fmt::print("  {:<19} {} [state {}, {} pairs]\n", m.name, m.description, describe_states(model.states), model.system.pair_count());
    }
    fmt::print("hysim list --params MODEL shows a model's parameters, defaults and units.\n");
  });
}

const CommandRegistration list_registration{10, &add_list_command};

}  // namespace
}  // namespace hysim::cli
