#include "model_parameters.hpp"

#include <fmt/format.h>

#include <stdexcept>

#include "hysim/core/errors.hpp"
#include "strict_numbers.hpp"

namespace hysim::cli {

ParameterValues::ParameterValues(const std::vector<ModelParameter>& table) : table_(&table) {
  for (const ModelParameter& p : table) values_.push_back(p.default_value);
}

double ParameterValues::operator[](std::string_view name) const {
  for (std::size_t i = 0; i < table_->size(); ++i)
    if ((*table_)[i].name == name) return values_[i];
  throw std::logic_error(fmt::format("model registry: no parameter '{}'", name));
}

std::string parameter_names(const std::vector<ModelParameter>& table) {
  std::string names;
  for (const ModelParameter& p : table) names += fmt::format("{}{}", names.empty() ? "" : ", ", p.name);
  return names.empty() ? "none" : names;
}

std::string describe_states(const std::vector<StateVariable>& states) {
  std::string out;
  for (const StateVariable& s : states)
    out += fmt::format("{}{}", out.empty() ? "" : ", ", s.unit.empty() ? s.name : fmt::format("{} [{}]", s.name, s.unit));
  return out;
}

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
    std::size_t index = table.size();
    for (std::size_t i = 0; i < table.size(); ++i)
      if (table[i].name == name) index = i;
    if (index == table.size())
      throw ArgumentError(fmt::format("--param: {} has no parameter '{}' (parameters of {}: {})", model, name, model,
                                      parameter_names(table)));
    if (given[index]) throw ArgumentError(fmt::format("--param: parameter '{}' is given twice", name));
    given[index] = true;
    values.set(index, parse_real(fmt::format("--param {}", name), std::string_view(assignment).substr(eq + 1)));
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

}  // namespace hysim::cli
