#include "hysim/models/relay.hpp"

#include <fmt/format.h>

#include <cmath>

#include "hysim/core/errors.hpp"
#include "hysim/core/set_valued/piecewise_linear_maps.hpp"

namespace hysim::models {

InclusionModel relay_model(const RelayParameters& p) {
  if (!(p.a > 0.0) || !std::isfinite(p.a)) throw ModelError(fmt::format("relay_model: a must be finite and > 0, got {}", p.a));
  if (!(std::abs(p.b) < p.a)) throw ModelError(fmt::format("relay_model: need |b| < a for the state to stick at 0, got a = {}, b = {}", p.a, p.b));
  if (!std::isfinite(p.x0)) throw ModelError(fmt::format("relay_model: x0 = {} is not finite", p.x0));
  InclusionModel model;
  model.name = "relay";
  model.description = fmt::format("xdot in -{} sign(x) + {}: finite-time convergence to 0", p.a, p.b);
  model.inclusion.system = LureSystem{.A = Matrix::Zero(1, 1), .B = Matrix::Ones(1, 1), .C = Matrix::Ones(1, 1),
                            .G = Matrix::Constant(1, 1, p.a), .H = Matrix::Ones(1, 1)};
  model.inclusion.map = SignMap(-1.0, 1.0);
  model.set_constant_input(Vector::Constant(1, p.b));
  model.x0 = Vector::Constant(1, p.x0);
  model.t_end = 2.0 * relay_arrival_time(p) + 1.0;
  return model;
}

double relay_arrival_time(const RelayParameters& p) {
  if (p.x0 == 0.0) return 0.0;
  return std::abs(p.x0) / (p.a - p.b * (p.x0 > 0.0 ? 1.0 : -1.0));
}

}  // namespace hysim::models
