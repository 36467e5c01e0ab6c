#pragma once
// The hybrid automata `hysim simulate` and `hysim list` know by name, with their parameters, the
// names and units of their states, a default initial state and horizon:
//
//   const HybridModelEntry* ball = find_hybrid_model("bouncing-ball");
//   ParameterValues p = parse_parameter_assignments(ball->name, ball->parameters, {"restitution=0.5"});
//   HybridAutomaton automaton = ball->build(p);
//   std::string mode = ball->initial_mode(p, ball->initial_state);   // "flight"
#include <functional>
#include <string>
#include <vector>

#include "hysim/core/hybrid_automaton.hpp"
#include "model_parameters.hpp"

namespace hysim::cli {

struct HybridModelEntry {
  std::string name;
  std::string description;
  std::vector<ModelParameter> parameters;
  std::vector<StateVariable> states;
  /// Throws ModelError for parameter values the model refuses.
  std::function<HybridAutomaton(const ParameterValues&)> build;
  /// The mode a run from x0 starts in; throws ArgumentError if x0 is not a state the model allows
  /// (a ball below the floor, a point outside the box).
  std::function<std::string(const ParameterValues&, const Vector& x0)> initial_mode;
  Vector initial_state;
  double default_t_end = 1.0;
};

const std::vector<HybridModelEntry>& hybrid_models();
/// nullptr if no model has this name.
const HybridModelEntry* find_hybrid_model(const std::string& name);
/// "a, b, c": for error messages and help texts.
std::string hybrid_model_names();

}  // namespace hysim::cli
