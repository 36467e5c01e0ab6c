#include "hysim/core/set_valued/stribeck_friction.hpp"

#include <fmt/format.h>

#include <cmath>

#include "hysim/core/errors.hpp"

namespace hysim {

StribeckFriction::StribeckFriction(const StribeckParameters& p) : p_(p) {
  const std::pair<const char*, double> all[] = {{"static_level", p.static_level}, {"T1", p.T1}, {"T2", p.T2},
                                                {"w1", p.w1}, {"w2", p.w2}, {"viscous", p.viscous}};
  for (const auto& [name, value] : all)
    if (!std::isfinite(value)) throw ModelError(fmt::format("StribeckFriction: {} = {} is not finite", name, value));
  if (!(p.static_level > 0.0))
    throw ModelError(fmt::format("StribeckFriction: static_level Ts must be > 0 (rho(0) = [-Ts, Ts]), got {}", p.static_level));
  if (p.w1 < 0.0 || p.w2 < 0.0)
    throw ModelError(fmt::format("StribeckFriction: w1 and w2 must be >= 0, got w1 = {}, w2 = {}", p.w1, p.w2));
}

std::string StribeckFriction::describe() const {
  return fmt::format("Stribeck friction (Ts = {}, T1 = {}, T2 = {}, w1 = {}, w2 = {}, b = {})", p_.static_level, p_.T1,
                     p_.T2, p_.w1, p_.w2, p_.viscous);
}

Interval StribeckFriction::value(double v) const {
  if (v == 0.0) return {-p_.static_level, p_.static_level};
  const double speed = std::abs(v);
  // 1 - 2/(1 + e^x) = tanh(x/2): the same function without overflow of e^x for large speeds.
  const double level = p_.static_level + p_.T1 * std::tanh(0.5 * p_.w1 * speed) + p_.T2 * std::tanh(0.5 * p_.w2 * speed);
  // level * sign(v), not copysign: with Table I, Ts + T1 + T2 < 0, so the level itself turns negative
  // at high speed (about 30 rad/s), where the viscous term b v dominates.
  return Interval::point((v > 0.0 ? level : -level) + p_.viscous * v);
}

double StribeckFriction::branch_slope(double v) const {
  // d/dv tanh(w|v|/2) sign(v) = (w/2) sech^2(w v/2), even in v.
  auto sech2 = [](double x) {
    const double c = std::cosh(x);
    return std::isfinite(c) ? 1.0 / (c * c) : 0.0;
  };
  return 0.5 * p_.T1 * p_.w1 * sech2(0.5 * p_.w1 * v) + 0.5 * p_.T2 * p_.w2 * sech2(0.5 * p_.w2 * v) + p_.viscous;
}

BranchValue StribeckFriction::branch_value_and_slope(double v) const {
  // The same arithmetic as value() for the value (the resolvent's root depends on it to the last
  // bit); sech^2(x) = (1 - tanh x)(1 + tanh x) for the slope. At v = 0 (never asked: a set-valued
  // point) this is value(0).lower's -Ts.
  const double speed = std::abs(v);
  const double t1 = std::tanh(0.5 * p_.w1 * speed), t2 = std::tanh(0.5 * p_.w2 * speed);
  const double level = p_.static_level + p_.T1 * t1 + p_.T2 * t2;
  return {(v > 0.0 ? level : -level) + p_.viscous * v,
          0.5 * p_.T1 * p_.w1 * ((1.0 - t1) * (1.0 + t1)) + 0.5 * p_.T2 * p_.w2 * ((1.0 - t2) * (1.0 + t2)) + p_.viscous};
}

}  // namespace hysim
