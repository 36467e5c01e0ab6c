#pragma once
// What the command line knows about a model beyond how to build it: its parameters (settable with
// --param NAME=VALUE, listed by `hysim list --params MODEL`) and the names and units of its state
// (set with --x0 a,b,...; used as CSV column names and JSON keys).
//
//   const std::vector<ModelParameter> table = {{"gravity", 9.81, "m/s^2", "gravitational acceleration"}};
//   ParameterValues p = parse_parameter_assignments("bouncing-ball", table, {"gravity=1.62"});
//   p["gravity"];                                                      // 1.62
//   Vector x0 = parse_initial_state("bouncing-ball", {{"h", "m"}, {"v", "m/s"}}, "2,0");
#include <string>
#include <string_view>
#include <vector>

#include "hysim/core/types.hpp"

namespace hysim::cli {

struct ModelParameter {
  std::string name;
  double default_value = 0.0;
  std::string unit;  ///< "" for a dimensionless number
  std::string description;
};

struct StateVariable {
  std::string name;
  std::string unit;  ///< "" for a dimensionless number
};

/// One value per entry of a parameter table, starting at the defaults.
class ParameterValues {
 public:
  explicit ParameterValues(const std::vector<ModelParameter>& table);
  /// The value of `name`; throws std::logic_error if the table has no such entry (a registry bug).
  double operator[](std::string_view name) const;
  const std::vector<ModelParameter>& table() const { return *table_; }
  const std::vector<double>& values() const { return values_; }
  void set(std::size_t index, double value) { values_.at(index) = value; }

 private:
  const std::vector<ModelParameter>* table_;
  std::vector<double> values_;
};

/// Applies "name=value" assignments to the defaults. Throws ArgumentError for an unknown name
/// (listing the valid ones), a name given twice, or a value that is not a finite number.
ParameterValues parse_parameter_assignments(std::string_view model, const std::vector<ModelParameter>& table,
                                            const std::vector<std::string>& assignments);

/// "a,b,..." as the model's state. Throws ArgumentError naming the expected entries on a wrong
/// count or a value that is not a finite number.
Vector parse_initial_state(std::string_view model, const std::vector<StateVariable>& states, std::string_view text);

/// "h [m], v [m/s]": for help texts and messages.
std::string describe_states(const std::vector<StateVariable>& states);
/// "gravity, restitution" (or "none").
std::string parameter_names(const std::vector<ModelParameter>& table);

}  // namespace hysim::cli
