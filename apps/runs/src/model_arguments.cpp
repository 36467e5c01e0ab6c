#include "hysim/runs/model_arguments.hpp"

#include <fmt/format.h>

#include "hysim/core/errors.hpp"
#include "hysim/runs/strict_numbers.hpp"

namespace hysim::runs {

ParameterValues parse_parameter_assignments(std::string_view model, const std::vector<ModelParameter>& table,
                                            const std::vector<std::string>& assignments) {
  ParameterValues values(table);
  std::vector<bool> given(table.size(), false);
  for (const std::string& assignment : assignments) {
    const std::size_t eq = assignment.find('=');
    if (eq == std::string::npos)
      throw ArgumentError(fmt::format("--param '{}': expected NAME=VALUE (parameters of {}: {})", assignment, model,
                                      parameter_names(table)));
    const std::string name = assignment.substr(0, eq);
    const auto index = values.index_of(name);
    if (!index)
      throw ArgumentError(fmt::format("--param: {} has no parameter '{}' (parameters of {}: {})", model, name, model,
                                      parameter_names(table)));
    if (given[*index]) throw ArgumentError(fmt::format("--param: parameter '{}' is given twice", name));
    given[*index] = true;
    values.set(*index, parse_real(fmt::format("--param {}", name), std::string_view(assignment).substr(eq + 1)));
  }
  return values;
}

Vector parse_initial_state(std::string_view model, const std::vector<StateVariable>& states, std::string_view text) {
  const Vector x0 = parse_real_list("--x0", text);
  if (x0.size() != static_cast<Eigen::Index>(states.size()))
    throw ArgumentError(fmt::format("--x0: {} has {} state entries ({}), got {}", model, states.size(), describe_states(states),
                                    x0.size()));
  return x0;
}

}  // namespace hysim::runs
