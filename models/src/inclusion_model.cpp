#include "hysim/models/inclusion_model.hpp"

#include <fmt/format.h>

#include "hysim/core/input.hpp"
#include "hysim/core/errors.hpp"
#include "hysim/core/set_valued/stick_slip_automaton.hpp"

namespace hysim::models {

void InclusionModel::set_constant_input(Vector u) {
  input = constant_input(std::move(u));
  input_time_scale = 0.0;
}

Vector InclusionModel::input_at(double t) const {
  Vector u = Vector::Zero(inclusion.input_dim());
  if (input) input(t, u);
  return u;
}

HybridAutomaton stick_slip_automaton(const InclusionModel& model) {
  if (model.inclusion.map.dimension() != 1)
    throw ModelError(fmt::format("stick_slip_automaton: '{}' has a map with l = {}; the automaton needs l = 1",
                                 model.name, model.inclusion.map.dimension()));
  return make_stick_slip_automaton(model.inclusion);
}

}  // namespace hysim::models
