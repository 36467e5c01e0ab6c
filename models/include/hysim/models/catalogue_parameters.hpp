#pragma once
// The parameters and state of a catalogue model (catalogue.hpp) by name: a table of parameters with
// defaults, units and descriptions, the values one run uses, and the names and units of the state.
// Front ends (the CLI's --param and --x0, later keyword arguments in Python) set values by name and
// print these tables; the model's build function reads them by name.
//
//   const std::vector<ModelParameter> table = {{"gravity", 9.81, "m/s^2", "gravitational acceleration, > 0"}};
//   ParameterValues p(table);                      // the defaults
//   p.set("gravity", 1.62);                        // ArgumentError for an unknown name or a non-finite value
//   p["gravity"];                                  // 1.62
//   describe_states({{"h", "m"}, {"v", "m/s"}});   // "h [m], v [m/s]"
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "hysim/core/types.hpp"

namespace hysim::models {

/// One row of a catalogue model's parameter table: the name front ends set it by, its default, unit and meaning.
struct ModelParameter {
  std::string name;                ///< the key for ParameterValues and --param; unique and non-empty within the table
  double default_value = 0.0;      ///< the value a run uses unless it is set; must be finite
  std::string unit = {};  ///< "" for a dimensionless number
  std::string description = {};    ///< its meaning and admissible range in words, for help texts ("gravitational acceleration, > 0")
};

/// The name and unit of one entry of a catalogue model's state, for --x0, help texts and messages.
struct StateVariable {
  std::string name;       ///< unique and non-empty within the model's states ("h", "vx")
  std::string unit = {};  ///< "" for a dimensionless number
};

/// One value per entry of a parameter table, starting at the defaults. It refers to the table, which
/// must outlive it (the catalogue's entries do: they are never removed).
class ParameterValues {
 public:
  /// Every value at its default_value; keeps a pointer to `table`, which must outlive this object.
  explicit ParameterValues(const std::vector<ModelParameter>& table);
  /// The value of `name`; throws std::logic_error if the table has no such entry (a bug in the
  /// model's build function, not in the user's input).
  double operator[](std::string_view name) const;
  /// The position of `name` in the table, if it is there.
  std::optional<std::size_t> index_of(std::string_view name) const;
  /// Throws ArgumentError for a name the table lacks (listing the valid ones) or a non-finite value.
  void set(std::string_view name, double value);
  /// Throws ArgumentError for a non-finite value, std::out_of_range for an index past the table.
  void set(std::size_t index, double value);
  /// The table these values were made from (the catalogue checks it is the entry's own).
  const std::vector<ModelParameter>& table() const { return *table_; }
  /// The current values, one per table entry and in table order.
  const std::vector<double>& values() const { return values_; }

 private:
  const std::vector<ModelParameter>* table_;
  std::vector<double> values_;
};

/// "h [m], v [m/s]": for help texts and messages.
std::string describe_states(const std::vector<StateVariable>& states);
/// "h = 1 m, v = 0 m/s": a state by name, for messages.
std::string describe_state_values(const std::vector<StateVariable>& states, const Vector& x);
/// "gravity, restitution" (or "none").
std::string parameter_names(const std::vector<ModelParameter>& table);

}  // namespace hysim::models
