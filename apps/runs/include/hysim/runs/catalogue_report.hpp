#pragma once
// The model catalogue as the front ends show it (Python's hysim.models()): for each model its
// name, kind, description, the solvers that run it (the first the default), its parameters with
// defaults and units, its state names and units, default initial state and end time.
//
//   for (const auto& m : catalogue_json()) fmt::print("{} ({})\n", m["name"], m["kind"]);
#include <nlohmann/json.hpp>

namespace hysim::runs {

/// An array with one object per model: {name, kind, description, solvers, parameters: [{name,
/// default, unit, description}], states: [{name, unit}], x0, t_end}.
nlohmann::json catalogue_json();

}  // namespace hysim::runs
