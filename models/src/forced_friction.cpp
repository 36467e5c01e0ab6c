#include "hysim/models/forced_friction.hpp"

#include <fmt/format.h>

#include <cmath>
#include <utility>

#include "hysim/core/errors.hpp"
#include "hysim/core/set_valued/piecewise_linear_maps.hpp"

namespace hysim::models {

InclusionModel forced_friction_model(const ForcedFrictionParameters& p) {
  const std::pair<const char*, double> values[] = {{"k", p.k},   {"c", p.c},         {"Fc", p.Fc},     {"F0", p.F0},
                                                   {"omega", p.omega}, {"x0", p.x0}, {"xdot0", p.xdot0}};
  for (const auto& [name, value] : values)
    if (!std::isfinite(value)) throw ModelError(fmt::format("forced_friction_model: {} = {} is not finite", name, value));
  if (p.k < 0.0) throw ModelError(fmt::format("forced_friction_model: k = {} must be >= 0", p.k));
  if (p.c < 0.0) throw ModelError(fmt::format("forced_friction_model: c = {} must be >= 0", p.c));
  if (!(p.Fc > 0.0)) throw ModelError(fmt::format("forced_friction_model: Fc = {} must be > 0", p.Fc));
  if (!(p.omega > 0.0)) throw ModelError(fmt::format("forced_friction_model: omega = {} must be > 0", p.omega));

  InclusionModel model;
  model.name = "forced-friction";
  model.description = fmt::format("x'' + {} x + {} x' + {} Sign(x') ∋ {} sin({} t): forced oscillator with Coulomb friction",
                                  p.k, p.c, p.Fc, p.F0, p.omega);
  Matrix A(2, 2);
  A << 0.0, 1.0, -p.k, -p.c;
  Matrix B(2, 1);
  B << 0.0, 1.0;
  Matrix G(2, 1);
  G << 0.0, p.Fc;
  Matrix H(1, 2);
  H << 0.0, 1.0;
  model.inclusion.system = LureSystem{.A = A, .B = B, .C = Matrix::Identity(2, 2), .G = G, .H = H};
  model.inclusion.map = SignMap(-1.0, 1.0);
  model.input = [F0 = p.F0, omega = p.omega](double t, VectorRef u) { u[0] = F0 * std::sin(omega * t); };
  model.input_time_scale = 1.0 / p.omega;
  model.x0 = Vector(2);
  model.x0 << p.x0, p.xdot0;
  model.t_end = 20.0;
  return model;
}

}  // namespace hysim::models
