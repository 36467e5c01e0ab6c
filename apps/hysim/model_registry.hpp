#pragma once
// The models `hysim simulate` and `hysim list` know by name. Each entry builds its automaton on
// demand and carries the initial condition and horizon the examples use.
#include <functional>
#include <string>
#include <vector>

#include "hysim/core/hybrid_automaton.hpp"

namespace hysim::cli {

struct HybridModelEntry {
  std::string name;
  std::string description;
  std::function<HybridAutomaton()> build;
  std::string initial_mode;
  Vector initial_state;
  double default_t_end = 1.0;
};

const std::vector<HybridModelEntry>& hybrid_models();
/// nullptr if no model has this name.
const HybridModelEntry* find_hybrid_model(const std::string& name);
/// "a, b, c": for error messages and help texts.
std::string hybrid_model_names();

}  // namespace hysim::cli
