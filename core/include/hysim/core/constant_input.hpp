#pragma once
// u(t) = u for all t: the input of most inclusion examples (a belt speed, a motor voltage).
//
//   ctx.set_input(constant_input(Vector::Constant(1, 2.0)));   // u = 2 V
//
// The signal holds a ConstantInput, so a solver can recognise it (InputSignal::target) and read
// u once instead of calling the signal at every flow and guard evaluation.
#include <utility>

#include "hysim/core/context.hpp"

namespace hysim {

struct ConstantInput {
  Vector value;
  void operator()(double, VectorRef out) const { out = value; }
};

inline InputSignal constant_input(Vector u) { return ConstantInput{std::move(u)}; }

}  // namespace hysim
