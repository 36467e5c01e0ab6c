// The model catalogue (catalogue.hpp): one registry for every kind of model, created with the
// built-in models on first use.
#include "hysim/models/catalogue.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "catalogue_built_in.hpp"
#include "hysim/core/errors.hpp"

namespace hysim::models {
namespace {

struct Catalogue {
  std::deque<HybridModelEntry> hybrid;
  std::deque<InclusionModelEntry> inclusion;
  std::deque<MechanicalModelEntry> mechanical;
  std::deque<ComplementarityModelEntry> complementarity;
};

[[noreturn]] void refuse_entry(std::string_view kind, std::string_view name, const std::string& why) {
  throw ModelError(fmt::format("register_{}_model: '{}': {}", kind, name, why));
}

template <class Entries>
std::string names_of(const Entries& entries) {
  std::string names;
  for (const auto& e : entries) names += (names.empty() ? "" : ", ") + e.name;
  return names;
}

std::string all_names(const Catalogue& c) {
  std::string names;
  for (const std::string& part : {names_of(c.hybrid), names_of(c.inclusion), names_of(c.mechanical), names_of(c.complementarity)})
    if (!part.empty()) names += (names.empty() ? "" : ", ") + part;
  return names;
}

bool catalogue_has(const Catalogue& c, std::string_view name) {
  for (const auto& e : c.hybrid)
    if (e.name == name) return true;
  for (const auto& e : c.inclusion)
    if (e.name == name) return true;
  for (const auto& e : c.mechanical)
    if (e.name == name) return true;
  for (const auto& e : c.complementarity)
    if (e.name == name) return true;
  return false;
}

// What both kinds of entry must satisfy before they join the catalogue.
void check_common_entry_fields(const Catalogue& c, std::string_view kind, const std::string& name,
                               const std::vector<ModelParameter>& parameters, const std::vector<StateVariable>& states,
                               bool has_build) {
  if (name.empty()) refuse_entry(kind, name, "the name is empty");
  // Names are command-line words and are listed comma-separated in messages.
  if (name.find_first_of(" \t\n\r,") != std::string::npos || name.front() == '-')
    refuse_entry(kind, name, "a name must not contain spaces or commas, nor start with '-'");
  if (catalogue_has(c, name))
    refuse_entry(kind, name, fmt::format("the catalogue already has a model of this name (models: {})", all_names(c)));
  if (!has_build) refuse_entry(kind, name, "no build function");
  if (states.empty()) refuse_entry(kind, name, "no states (name each entry of the state, with its unit)");
  std::set<std::string> seen;
  for (const StateVariable& s : states) {
    if (s.name.empty()) refuse_entry(kind, name, "a state entry has no name");
    if (!seen.insert(s.name).second) refuse_entry(kind, name, fmt::format("the state entry '{}' is named twice", s.name));
  }
  seen.clear();
  for (const ModelParameter& p : parameters) {
    if (p.name.empty()) refuse_entry(kind, name, "a parameter has no name");
    if (!seen.insert(p.name).second) refuse_entry(kind, name, fmt::format("the parameter '{}' is named twice", p.name));
    if (!std::isfinite(p.default_value))
      refuse_entry(kind, name, fmt::format("the default of parameter '{}' is {}, not a finite number", p.name, p.default_value));
  }
}

void check_values_belong_to(std::string_view model, const std::vector<ModelParameter>& table, const ParameterValues& values) {
  if (&values.table() != &table)
    throw ModelError(fmt::format("{}: the parameter values were made from another table (use the entry's defaults())", model));
}

// The checks of register_hybrid_model / register_inclusion_model, applied to the built-in models too.
const HybridModelEntry& add_hybrid(Catalogue& c, HybridModelEntry entry) {
  constexpr std::string_view kind = "hybrid";
  check_common_entry_fields(c, kind, entry.name, entry.parameters, entry.states, static_cast<bool>(entry.build));
  if (entry.initial_state.size() != static_cast<Eigen::Index>(entry.states.size()))
    refuse_entry(kind, entry.name, fmt::format("the initial state has {} entries, the states {} ({})", entry.initial_state.size(),
                                               entry.states.size(), describe_states(entry.states)));
  if (!entry.initial_state.allFinite()) refuse_entry(kind, entry.name, "the initial state is not finite");
  if (!(entry.default_t_end > 0.0 && std::isfinite(entry.default_t_end)))
    refuse_entry(kind, entry.name, fmt::format("default_t_end = {} must be > 0 and finite (runs start at t = 0)", entry.default_t_end));
  c.hybrid.push_back(std::move(entry));
  return c.hybrid.back();
}

const InclusionModelEntry& add_inclusion(Catalogue& c, InclusionModelEntry entry) {
  check_common_entry_fields(c, "inclusion", entry.name, entry.parameters, entry.states, static_cast<bool>(entry.build));
  c.inclusion.push_back(std::move(entry));
  return c.inclusion.back();
}

// The state names come with the built model: its size can depend on the parameters (the
// cradle's number of balls), so the defaults are built once to check them.
const MechanicalModelEntry& add_mechanical(Catalogue& c, MechanicalModelEntry entry) {
  constexpr std::string_view kind = "mechanical";
  if (!entry.build) refuse_entry(kind, entry.name, "no build function");
  MechanicalModel defaults;
  try {
    defaults = entry.build(ParameterValues(entry.parameters));
  } catch (const std::exception& e) {
    refuse_entry(kind, entry.name, fmt::format("the defaults do not build: {}", e.what()));
  }
  check_common_entry_fields(c, kind, entry.name, entry.parameters, defaults.states, true);
  c.mechanical.push_back(std::move(entry));
  const MechanicalModelEntry& added = c.mechanical.back();
  try {
    (void)added.model(added.defaults());
  } catch (const ModelError& e) {
    c.mechanical.pop_back();
    throw ModelError(fmt::format("register_mechanical_model: {}", e.what()));
  }
  return added;
}

// As add_mechanical: the state names come with the built model.
const ComplementarityModelEntry& add_complementarity(Catalogue& c, ComplementarityModelEntry entry) {
  constexpr std::string_view kind = "complementarity";
  if (!entry.build) refuse_entry(kind, entry.name, "no build function");
  ComplementarityModel defaults;
  try {
    defaults = entry.build(ParameterValues(entry.parameters));
  } catch (const std::exception& e) {
    refuse_entry(kind, entry.name, fmt::format("the defaults do not build: {}", e.what()));
  }
  check_common_entry_fields(c, kind, entry.name, entry.parameters, defaults.states, true);
  c.complementarity.push_back(std::move(entry));
  const ComplementarityModelEntry& added = c.complementarity.back();
  try {
    (void)added.model(added.defaults());
  } catch (const ModelError& e) {
    c.complementarity.pop_back();
    throw ModelError(fmt::format("register_complementarity_model: {}", e.what()));
  }
  return added;
}

Catalogue& the_catalogue() {
  // A function-local static: built on first use, so registration from anywhere at any time after
  // main has started (or from another static initialiser) finds it constructed.
  static Catalogue catalogue = [] {
    Catalogue c;
    for (HybridModelEntry& e : built_in_hybrid_models()) add_hybrid(c, std::move(e));
    for (InclusionModelEntry& e : built_in_inclusion_models()) add_inclusion(c, std::move(e));
    for (MechanicalModelEntry& e : built_in_mechanical_models()) add_mechanical(c, std::move(e));
    for (ComplementarityModelEntry& e : built_in_complementarity_models()) add_complementarity(c, std::move(e));
    return c;
  }();
  return catalogue;
}

}  // namespace

HybridAutomaton HybridModelEntry::automaton(const ParameterValues& values) const {
  check_values_belong_to(name, parameters, values);
  HybridAutomaton a = build(values);
  if (a.state_dim() != static_cast<int>(states.size()))
    throw ModelError(fmt::format("{}: the automaton's state has {} entries but the catalogue entry names {} ({})", name,
                                 a.state_dim(), states.size(), describe_states(states)));
  return a;
}

Context HybridModelEntry::make_context(const HybridAutomaton& automaton, const ParameterValues& values, const Vector& x0) const {
  if (x0.size() != static_cast<Eigen::Index>(states.size()))
    throw ArgumentError(fmt::format("{}: the initial state has {} entries, the model's state {} ({})", name, x0.size(), states.size(),
                                    describe_states(states)));
  if (!x0.allFinite())
    throw ArgumentError(fmt::format("{}: the initial state {} is not finite", name, describe_state_values(states, x0)));
  const auto with_parameters = [&] {
    std::string text;
    for (std::size_t i = 0; i < parameters.size(); ++i)
      text += fmt::format("{}{} = {}", text.empty() ? "" : ", ", parameters[i].name, values.values()[i]);
    return text.empty() ? std::string() : fmt::format(", with {}", text);
  };
  // Only an overlap (several modes admit x0) starts in overlap_mode, and only if that mode is one
  // of them; every other case is make_context's own verdict.
  const std::vector<ModeId> admissible = automaton.admissible_modes(0.0, x0);
  if (admissible.size() > 1 && !overlap_mode.empty()) {
    const ModeId overlap = automaton.mode_id(overlap_mode);
    if (std::find(admissible.begin(), admissible.end(), overlap) != admissible.end())
      return automaton.make_context(overlap_mode, x0);  // a hysteresis band
  }
  try {
    return automaton.make_context(x0);
  } catch (const ModelError& several) {
    throw ModelError(fmt::format("{}: the initial state {} is admitted by several modes and the entry names none of them "
                                 "to start in there (HybridModelEntry::overlap_mode){}\n{}",
                                 name, describe_state_values(states, x0), with_parameters(), several.what()));
  } catch (const ArgumentError& none) {
    throw ArgumentError(fmt::format("{}: the initial state {} is not one the model allows{}{}\n{}", name,
                                    describe_state_values(states, x0), allowed_states.empty() ? "" : ": " + allowed_states,
                                    with_parameters(), none.what()));
  }
}

InclusionModel InclusionModelEntry::model(const ParameterValues& values) const {
  check_values_belong_to(name, parameters, values);
  InclusionModel m = build(values);
  if (m.inclusion.state_dim() != static_cast<int>(states.size()) || m.x0.size() != static_cast<Eigen::Index>(states.size()))
    throw ModelError(fmt::format("{}: the inclusion's state has {} entries (x0: {}) but the catalogue entry names {} ({})", name,
                                 m.inclusion.state_dim(), m.x0.size(), states.size(), describe_states(states)));
  return m;
}

MechanicalModel MechanicalModelEntry::model(const ParameterValues& values) const {
  check_values_belong_to(name, parameters, values);
  MechanicalModel m = build(values);
  if (m.lagrangian) m.lagrangian->check_at(0.0, m.q0, m.v0);
  else m.system.validate();
  const Eigen::Index n = m.dofs();
  if (static_cast<Eigen::Index>(m.states.size()) != 2 * n || m.q0.size() != n || m.v0.size() != n)
    throw ModelError(fmt::format("{}: the system has {} dofs but the model names {} state entries (needs {}), q0 has {} and v0 {} entries",
                                 name, n, m.states.size(), 2 * n, m.q0.size(), m.v0.size()));
  if (!(m.t_end > 0.0 && std::isfinite(m.t_end))) throw ModelError(fmt::format("{}: t_end = {} must be > 0 and finite", name, m.t_end));
  return m;
}

ComplementarityModel ComplementarityModelEntry::model(const ParameterValues& values) const {
  check_values_belong_to(name, parameters, values);
  ComplementarityModel m = build(values);
  m.system.validate();
  const Eigen::Index n = m.system.state_dim();
  if (static_cast<Eigen::Index>(m.states.size()) != n || m.x0.size() != n)
    throw ModelError(fmt::format("{}: the system has {} states but the model names {} state entries and x0 has {}", name, n,
                                 m.states.size(), m.x0.size()));
  if (!(m.t_end > 0.0 && std::isfinite(m.t_end))) throw ModelError(fmt::format("{}: t_end = {} must be > 0 and finite", name, m.t_end));
  if (!(m.h > 0.0 && std::isfinite(m.h))) throw ModelError(fmt::format("{}: the default step h = {} must be > 0 and finite", name, m.h));
  return m;
}

const ComplementarityModelEntry& register_complementarity_model(ComplementarityModelEntry entry) {
  return add_complementarity(the_catalogue(), std::move(entry));
}

const MechanicalModelEntry& register_mechanical_model(MechanicalModelEntry entry) {
  return add_mechanical(the_catalogue(), std::move(entry));
}

const HybridModelEntry& register_hybrid_model(HybridModelEntry entry) { return add_hybrid(the_catalogue(), std::move(entry)); }

const InclusionModelEntry& register_inclusion_model(InclusionModelEntry entry) {
  return add_inclusion(the_catalogue(), std::move(entry));
}

const std::deque<HybridModelEntry>& hybrid_models() { return the_catalogue().hybrid; }
const std::deque<InclusionModelEntry>& inclusion_models() { return the_catalogue().inclusion; }
const std::deque<MechanicalModelEntry>& mechanical_models() { return the_catalogue().mechanical; }

const std::deque<ComplementarityModelEntry>& complementarity_models() { return the_catalogue().complementarity; }

const ComplementarityModelEntry* find_complementarity_model(std::string_view name) {
  for (const auto& e : complementarity_models())
    if (e.name == name) return &e;
  return nullptr;
}

const MechanicalModelEntry* find_mechanical_model(std::string_view name) {
  for (const auto& e : mechanical_models())
    if (e.name == name) return &e;
  return nullptr;
}

const HybridModelEntry* find_hybrid_model(std::string_view name) {
  for (const auto& e : hybrid_models())
    if (e.name == name) return &e;
  return nullptr;
}

const InclusionModelEntry* find_inclusion_model(std::string_view name) {
  for (const auto& e : inclusion_models())
    if (e.name == name) return &e;
  return nullptr;
}

std::string hybrid_model_names() { return names_of(hybrid_models()); }
std::string inclusion_model_names() { return names_of(inclusion_models()); }
std::string mechanical_model_names() { return names_of(mechanical_models()); }
std::string complementarity_model_names() { return names_of(complementarity_models()); }

std::string model_names() { return all_names(the_catalogue()); }

}  // namespace hysim::models
