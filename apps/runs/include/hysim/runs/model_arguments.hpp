#pragma once
// The command line's words for a catalogue model (hysim/models/catalogue.hpp): --param NAME=VALUE
// (repeatable) and --x0 a,b,..., parsed strictly and checked against the model's tables, with
// messages that name the option.
//
//   const HybridModelEntry* ball = find_hybrid_model("bouncing-ball");
//   ParameterValues p = parse_parameter_assignments(ball->name, ball->parameters, {"gravity=1.62"});
//   p["gravity"];                                                         // 1.62
//   Vector x0 = parse_initial_state(ball->name, ball->states, "2,0");     // (2, 0)
#include <string>
#include <string_view>
#include <vector>

#include "hysim/core/types.hpp"
#include "hysim/models/catalogue.hpp"

namespace hysim::runs {

using models::HybridModelEntry;
using models::InclusionModelEntry;
using models::ModelParameter;
using models::ParameterValues;
using models::StateVariable;
using models::describe_states;
using models::parameter_names;

/// Applies "name=value" assignments to the defaults. Throws ArgumentError for an unknown name
/// (listing the valid ones), a name given twice, or a value that is not a finite number.
ParameterValues parse_parameter_assignments(std::string_view model, const std::vector<ModelParameter>& table,
                                            const std::vector<std::string>& assignments);

/// "a,b,..." as the model's state. Throws ArgumentError naming the expected entries on a wrong
/// count or a value that is not a finite number.
Vector parse_initial_state(std::string_view model, const std::vector<StateVariable>& states, std::string_view text);

}  // namespace hysim::runs
