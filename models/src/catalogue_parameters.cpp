#include "hysim/models/catalogue_parameters.hpp"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

#include "hysim/core/errors.hpp"

namespace hysim::models {

ParameterValues::ParameterValues(const std::vector<ModelParameter>& table) : table_(&table) {
  for (const ModelParameter& p : table) values_.push_back(p.default_value);
}

std::optional<std::size_t> ParameterValues::index_of(std::string_view name) const {
  for (std::size_t i = 0; i < table_->size(); ++i)
    if ((*table_)[i].name == name) return i;
  return std::nullopt;
}

double ParameterValues::operator[](std::string_view name) const {
  if (const auto i = index_of(name)) return values_[*i];
  throw std::logic_error(fmt::format("model catalogue: no parameter '{}' (parameters: {})", name, parameter_names(*table_)));
}

void ParameterValues::set(std::string_view name, double value) {
  const auto i = index_of(name);
  if (!i) throw ArgumentError(fmt::format("no parameter '{}' (parameters: {})", name, parameter_names(*table_)));
  set(*i, value);
}

void ParameterValues::set(std::size_t index, double value) {
  if (!std::isfinite(value))
    throw ArgumentError(fmt::format("parameter '{}' = {} is not a finite number", table_->at(index).name, value));
  values_.at(index) = value;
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

std::string describe_state_values(const std::vector<StateVariable>& states, const Vector& x) {
  std::string out;
  for (Eigen::Index k = 0; k < x.size(); ++k) {
    const auto i = static_cast<std::size_t>(k);
    const std::string name = i < states.size() ? states[i].name : fmt::format("x[{}]", k);
    const std::string unit = i < states.size() && !states[i].unit.empty() ? " " + states[i].unit : "";
    out += fmt::format("{}{} = {}{}", out.empty() ? "" : ", ", name, x[k], unit);
  }
  return out;
}

}  // namespace hysim::models
