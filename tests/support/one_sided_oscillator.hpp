#pragma once
// The test suite's smallest bimodal PWL system: a one-sided spring, stiffer when x1 <= 0, like the
// paper's beam in miniature (x = [position, velocity], input a force, output the position).
#include "hysim/core/piecewise_linear_system.hpp"

namespace hysim::test {

inline BimodalPwlSystem one_sided_oscillator() {
  BimodalPwlSystem s;
  s.A1 = (Matrix(2, 2) << 0.0, 1.0, -4.0, -0.2).finished();
  s.A2 = (Matrix(2, 2) << 0.0, 1.0, -1.0, -0.2).finished();
  s.B = (Matrix(2, 1) << 0.0, 1.0).finished();
  s.C = (Matrix(1, 2) << 1.0, 0.0).finished();
  s.H = (Vector(2) << 1.0, 0.0).finished();
  return s;
}

}  // namespace hysim::test
