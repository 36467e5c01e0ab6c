#pragma once
// The catalogue of models known by name: hybrid automata, Lur'e differential inclusions,
// mechanical systems with impacts and linear complementarity systems (circuits), each with its
// parameters, the names and units of its state, a default initial state and horizon.
// `hysim list` / `hysim simulate` (and any other front end) read it; a user's model joins it by
// one call, without editing the front end:
//
//   register_hybrid_model({.name = "tank",
//                          .description = "a tank filled below 1 m and drained above 2 m",
//                          .parameters = {{"inflow", 0.5, "m/s", "level rise while filling, > 0"}},
//                          .states = {{"level", "m"}},
//                          .build = [](const ParameterValues& p) { return my_tank(p["inflow"]); },
//                          .initial_state = Vector::Constant(1, 0.0),
//                          .default_t_end = 20.0});
//
//   const HybridModelEntry* tank = find_hybrid_model("tank");
//   ParameterValues p = tank->defaults();
//   p.set("inflow", 0.8);
//   HybridAutomaton automaton = tank->automaton(p);
//   Context ctx = tank->make_context(automaton, p, tank->initial_state);   // the mode from the state
//
// Registration is an explicit call (at start-up, in main or a module's init function), not a
// static object in some translation unit: the linker drops an unreferenced object file of a static
// library together with its static initialisers, and their order across files is unspecified. The
// built-in models are added when the catalogue is first used. Registering is not synchronised with
// readers: register before threads that read the catalogue start. Entries are never removed, so
// the references and pointers handed out stay valid.
#include <deque>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "hysim/core/context.hpp"
#include "hysim/core/hybrid_automaton.hpp"
#include "hysim/models/catalogue_parameters.hpp"
#include "hysim/models/inclusion_model.hpp"
#include "hysim/models/complementarity_model.hpp"
#include "hysim/models/mechanical_model.hpp"

namespace hysim::models {

/// A hybrid automaton of the catalogue: its parameter table, state names, build function, default initial state and horizon.
struct HybridModelEntry {
  std::string name;  ///< unique across the catalogue; no spaces or commas, not starting with '-'
  std::string description = {};  ///< one line for `hysim list` and the catalogue report: what the model is and does
  std::vector<ModelParameter> parameters = {};  ///< the parameter table that defaults() and build() use
  std::vector<StateVariable> states = {};       ///< name and unit of each state entry; as many as the automaton's state_dim()
  /// The automaton for these parameter values; throws ModelError for values the model refuses.
  std::function<HybridAutomaton(const ParameterValues&)> build = {};
  Vector initial_state = {};   ///< the x0 of a run that gives none; states.size() finite entries
  double default_t_end = 1.0;  ///< the horizon of a run that gives none (runs start at t = 0); > 0 and finite
  /// What an initial state must satisfy, in words, for the message that refuses one the modes'
  /// invariants exclude ("h >= 0: the ball cannot start below the floor"). Optional.
  std::string allowed_states = {};
  /// Where the invariants of several modes hold at x0 (a hysteresis band: the state alone does not
  /// say whether the heater is on), a run starts in this mode. Empty: such an x0 is refused.
  std::string overlap_mode = {};

  /// The parameter values at their defaults.
  ParameterValues defaults() const { return ParameterValues(parameters); }
  /// build(values), checked: the values must be of this entry's table and the automaton's state
  /// must have states.size() entries (ModelError otherwise).
  HybridAutomaton automaton(const ParameterValues& values) const;
  /// The context of a run of `automaton` (from automaton(values)) from x0 at t = 0. The initial
  /// mode follows from x0 (HybridAutomaton::make_context(x0)), or is overlap_mode where several
  /// modes admit x0. Throws ArgumentError naming the model, x0 by state name, allowed_states and
  /// each mode's violated invariant if no mode admits x0.
  Context make_context(const HybridAutomaton& automaton, const ParameterValues& values, const Vector& x0) const;
};

/// A Lur'e differential inclusion of the catalogue: its parameter table, state names and build function.
struct InclusionModelEntry {
  std::string name;  ///< unique across the catalogue; no spaces or commas, not starting with '-'
  std::string description = {};  ///< one line for `hysim list` and the catalogue report: what the model is and does
  std::vector<ModelParameter> parameters = {};  ///< not the initial state: that is InclusionModel::x0
  std::vector<StateVariable> states = {};       ///< name and unit of each state entry; as many as the inclusion's state_dim()
  /// The inclusion, with its own default initial state and horizon (InclusionModel::x0, t_end);
  /// throws ModelError for values the model refuses.
  std::function<InclusionModel(const ParameterValues&)> build = {};

  /// The parameter values at their defaults.
  ParameterValues defaults() const { return ParameterValues(parameters); }
  /// build(values), checked as HybridModelEntry::automaton checks.
  InclusionModel model(const ParameterValues& values) const;
};

/// A mechanical system with impacts or friction of the catalogue: its parameter table and build function.
struct MechanicalModelEntry {
  std::string name;  ///< unique across the catalogue; no spaces or commas, not starting with '-'
  std::string description = {};  ///< one line for `hysim list` and the catalogue report: what the model is and does
  std::vector<ModelParameter> parameters = {};  ///< the parameter table that defaults() and build() use
  /// The mechanical model (its system, input, initial state, horizon and state names) for these
  /// values; throws ModelError for values the model refuses.
  std::function<MechanicalModel(const ParameterValues&)> build = {};
  /// What an initial state must satisfy, in words ("h >= 0: the ball cannot start below the floor").
  std::string allowed_states = {};

  /// The parameter values at their defaults.
  ParameterValues defaults() const { return ParameterValues(parameters); }
  /// build(values), checked: the values must be of this entry's table, and the model's states,
  /// q0 and v0 must have the system's sizes (2 n, n, n; ModelError otherwise).
  MechanicalModel model(const ParameterValues& values) const;
};

/// A linear complementarity system (a circuit with ideal diodes) of the catalogue: its parameter table and build function.
struct ComplementarityModelEntry {
  std::string name;  ///< unique across the catalogue; no spaces or commas, not starting with '-'
  std::string description = {};  ///< one line for `hysim list` and the catalogue report: what the model is and does
  std::vector<ModelParameter> parameters = {};  ///< the parameter table that defaults() and build() use
  /// The complementarity system (with its input, initial state, horizon, default step and state
  /// names) for these values; throws ModelError for values the model refuses.
  std::function<ComplementarityModel(const ParameterValues&)> build = {};

  /// The parameter values at their defaults.
  ParameterValues defaults() const { return ParameterValues(parameters); }
  /// build(values), checked: the values must be of this entry's table, and the model's states and
  /// x0 must have the system's size (ModelError otherwise).
  ComplementarityModel model(const ParameterValues& values) const;
};

/// Adds a model to the catalogue and returns its entry there. Throws ModelError, naming the
/// entry and the problem, for a name already in the catalogue (of either kind), an empty or
/// malformed name, no build function, no states, unnamed or repeated parameters or states, a
/// non-finite default, an initial state of the wrong size or not finite, or a default_t_end that
/// is not > 0.
const HybridModelEntry& register_hybrid_model(HybridModelEntry entry);
/// Adds a Lur'e inclusion to the catalogue, with register_hybrid_model's checks of the name, build function, states and
/// parameters (it has no initial state or horizon of its own to check).
const InclusionModelEntry& register_inclusion_model(InclusionModelEntry entry);
/// Adds a mechanical model to the catalogue: builds it at the defaults and checks the entry as register_hybrid_model does,
/// with the built model's states, and the model as MechanicalModelEntry::model does (ModelError otherwise).
const MechanicalModelEntry& register_mechanical_model(MechanicalModelEntry entry);
/// Adds a complementarity system to the catalogue: builds it at the defaults and checks the entry as
/// register_mechanical_model does, and the model as ComplementarityModelEntry::model does (ModelError otherwise).
const ComplementarityModelEntry& register_complementarity_model(ComplementarityModelEntry entry);

/// Every hybrid automaton of the catalogue: the built-in ones first, then in registration order.
const std::deque<HybridModelEntry>& hybrid_models();
/// Every Lur'e inclusion of the catalogue: the built-in ones first, then in registration order.
const std::deque<InclusionModelEntry>& inclusion_models();
/// Every mechanical model of the catalogue: the built-in ones first, then in registration order.
const std::deque<MechanicalModelEntry>& mechanical_models();
/// Every complementarity system of the catalogue: the built-in ones first, then in registration order.
const std::deque<ComplementarityModelEntry>& complementarity_models();
/// nullptr if the catalogue has no model of this kind with this name.
const HybridModelEntry* find_hybrid_model(std::string_view name);
/// The Lur'e inclusion of this name; nullptr if the catalogue has none.
const InclusionModelEntry* find_inclusion_model(std::string_view name);
/// The mechanical model of this name; nullptr if the catalogue has none.
const MechanicalModelEntry* find_mechanical_model(std::string_view name);
/// The complementarity system of this name; nullptr if the catalogue has none.
const ComplementarityModelEntry* find_complementarity_model(std::string_view name);

/// "a, b, c": for error messages and help texts.
std::string hybrid_model_names();
/// The Lur'e inclusions' names, comma-separated, in catalogue order.
std::string inclusion_model_names();
/// The mechanical models' names, comma-separated, in catalogue order.
std::string mechanical_model_names();
/// The complementarity systems' names, comma-separated, in catalogue order.
std::string complementarity_model_names();
/// Hybrid automata, inclusions, mechanical models, then complementarity systems:
/// "thermostat, ..., relay, bouncing-ball, ..., diode-bridge, ...".
std::string model_names();

}  // namespace hysim::models
