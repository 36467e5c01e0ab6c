#pragma once
// u(t) = u for all t: the input of most inclusion examples (a belt speed, a motor voltage).
//
//   ctx.set_input(constant_input(Vector::Constant(1, 2.0)));   // u = 2 V
#include "hysim/core/context.hpp"

namespace hysim {

inline InputSignal constant_input(Vector u) {
  return [u = std::move(u)](double, VectorRef out) { out = u; };
}

}  // namespace hysim
