#pragma once
// A fixed-step RK4 run of a plant/observer pair for the LMI tests: the tests check what a
// certificate promises (V = e'Pe never increases, e'e stays under the bound), so the integrator
// only has to be accurate, not clever. Both vector fields here are continuous (PWL, or Lur'e with
// a single-valued monotone map), so RK4 with a small step is.
#include <functional>

#include "hysim/core/types.hpp"

namespace hysim::test {

using Field = std::function<Vector(double t, const Vector& z)>;

/// Integrates z' = f(t, z) from z0 over [0, t_end] with n_steps RK4 steps, calling
/// observe(t, z) at t = 0 and after every step.
inline void rk4(const Field& f, Vector z, double t_end, int n_steps, const std::function<void(double, const Vector&)>& observe) {
  const double h = t_end / n_steps;
  double t = 0.0;
  observe(t, z);
  for (int k = 0; k < n_steps; ++k) {
    const Vector k1 = f(t, z);
    const Vector k2 = f(t + 0.5 * h, z + 0.5 * h * k1);
    const Vector k3 = f(t + 0.5 * h, z + 0.5 * h * k2);
    const Vector k4 = f(t + h, z + h * k3);
    z += (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    t = (k + 1) * h;
    observe(t, z);
  }
}

}  // namespace hysim::test
