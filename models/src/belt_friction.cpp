#include "hysim/models/belt_friction.hpp"

#include <fmt/format.h>

#include <cmath>

#include "hysim/core/errors.hpp"

namespace hysim::models {

DecreasingCoulombFriction::DecreasingCoulombFriction(double static_level, double delta)
    : static_level_(static_level), delta_(delta) {
  if (!(static_level > 0.0) || !std::isfinite(static_level))
    throw ModelError(fmt::format("DecreasingCoulombFriction: F_s must be finite and > 0, got {}", static_level));
  if (!(delta >= 0.0) || !std::isfinite(delta))
    throw ModelError(fmt::format("DecreasingCoulombFriction: delta must be finite and >= 0, got {}", delta));
}

std::string DecreasingCoulombFriction::describe() const {
  return fmt::format("friction F(v) = {} sign(v) / (1 + {} |v|), F(0) = [-{}, {}]", static_level_, delta_, static_level_,
                     static_level_);
}

Interval DecreasingCoulombFriction::value(double v) const {
  if (v == 0.0) return {-static_level_, static_level_};
  return Interval::point(std::copysign(static_level_, v) / (1.0 + delta_ * std::abs(v)));
}

double DecreasingCoulombFriction::branch_slope(double v) const {
  const double denominator = 1.0 + delta_ * std::abs(v);
  return -static_level_ * delta_ / (denominator * denominator);
}

InclusionModel belt_friction_model(const BeltFrictionParameters& p) {
  for (double value : {p.mass, p.stiffness, p.belt_velocity, p.static_level, p.delta, p.x0, p.xdot0})
    if (!std::isfinite(value)) throw ModelError("belt_friction_model: every parameter must be finite");
  if (!(p.mass > 0.0)) throw ModelError(fmt::format("belt_friction_model: mass must be > 0, got {}", p.mass));
  InclusionModel model;
  model.name = "belt-friction";
  model.description = fmt::format(
      "mass on a moving belt (Leine et al. 1998): {} xddot + {} x = -F(xdot - {}), F(v) = {} sign(v)/(1 + {}|v|)", p.mass,
      p.stiffness, p.belt_velocity, p.static_level, p.delta);
  Matrix A(2, 2);
  A << 0.0, 1.0, -p.stiffness / p.mass, 0.0;
  Matrix G(2, 1);
  G << 0.0, 1.0 / p.mass;
  Matrix H(1, 2);
  H << 0.0, 1.0;
  model.inclusion.system = LureSystem{.A = A, .B = Matrix::Zero(2, 1), .C = Matrix::Identity(2, 2), .G = G, .H = H,
                            .D = Matrix::Constant(1, 1, -1.0)};
  model.inclusion.map = DecreasingCoulombFriction(p.static_level, p.delta);
  model.set_constant_input(Vector::Constant(1, p.belt_velocity));
  model.x0 = Vector(2);
  model.x0 << p.x0, p.xdot0;
  model.t_end = 20.0;
  return model;
}

}  // namespace hysim::models
