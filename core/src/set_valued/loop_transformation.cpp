#include "hysim/core/set_valued/loop_transformation.hpp"

#include <fmt/format.h>

#include <cmath>

#include "hysim/core/errors.hpp"

namespace hysim {

LoopTransformedMap::LoopTransformedMap(std::shared_ptr<const ScalarSetValuedMap> original, double m)
    : original_(std::move(original)), m_(m) {
  if (!original_) throw ModelError("LoopTransformedMap: the original map is a null pointer");
  if (!std::isfinite(m)) throw ModelError(fmt::format("LoopTransformedMap: m = {} is not finite", m));
}

std::string LoopTransformedMap::describe() const { return fmt::format("[{}] - ({}) v", original_->describe(), m_); }

Interval LoopTransformedMap::value(double v) const {
  const Interval y = original_->value(v);
  if (y.is_empty()) return y;
  return {y.lower - m_ * v, y.upper - m_ * v};
}

ResolventPoint LoopTransformedMap::resolvent_point(double gamma, double w) const {
  // v + gamma (rho(v) - m v) = w  <=>  v + g rho(v) = w / c  with c = 1 - gamma m, g = gamma / c:
  // the original's resolvent (its closed form, or the generic one without this wrapper's
  // indirection) whenever c > 0, which m <= 0 (every loop transformation of a friction law) gives.
  const double c = 1.0 - gamma * m_;
  if (c > 0.0 && std::isfinite(gamma) && gamma > 0.0) {
    const ResolventPoint o = original_->resolvent_point(gamma / c, w / c);
    return {o.v, {o.value.lower - m_ * o.v, o.value.upper - m_ * o.v}};  // from the original's rho(v), as value() forms it
  }
  return ScalarSetValuedMap::resolvent_point(gamma, w);
}

bool LoopTransformation::monotone() const {
  for (const auto& r : transformed)
    if (!r.monotone) return false;
  return true;
}

std::string LoopTransformation::report() const {
  std::string out;
  for (std::size_t i = 0; i < original.size(); ++i)
    out += fmt::format("component {}: most negative slope {:.9g} at v = {:.9g}; m = {:.9g}; transformed map {}\n", i,
                       original[i].most_negative_slope, original[i].at, m[static_cast<Eigen::Index>(i)],
                       transformed[i].monotone ? "is monotone"
                                               : fmt::format("is NOT monotone (slope {:.9g} at v = {:.9g})",
                                                             transformed[i].most_negative_slope, transformed[i].at));
  return out;
}

LoopTransformation loop_transform(const LureInclusion& inclusion, const LoopTransformOptions& options) {
  inclusion.validate();
  const LureSystem& system = inclusion.system;
  const DiagonalMap& map = inclusion.map;
  const int l = system.multiplier_dim();
  if (options.m) {
    if (options.m->size() != l)
      throw ArgumentError(fmt::format("loop_transform: m has {} entries, need one per component (l = {})", options.m->size(), l));
    for (int i = 0; i < l; ++i)
      if (!std::isfinite((*options.m)[i])) throw ArgumentError(fmt::format("loop_transform: m[{}] = {} is not finite", i, (*options.m)[i]));
  }
  if (!(options.relative_margin >= 0.0) || !std::isfinite(options.relative_margin))
    throw ArgumentError(fmt::format("loop_transform: relative_margin must be finite and >= 0, got {}", options.relative_margin));

  LoopTransformation out;
  out.m = Vector::Zero(l);
  std::vector<std::shared_ptr<const ScalarSetValuedMap>> components;
  for (int i = 0; i < l; ++i) {
    out.original.push_back(check_monotonicity(map.component(i), options.scan));
    const double slope = out.original.back().most_negative_slope;
    double m = 0.0;
    if (options.m) {
      m = (*options.m)[i];
    } else if (!out.original.back().monotone) {
      m = slope - options.relative_margin * std::max(1.0, std::abs(slope));
    }
    out.m[i] = m;
    components.push_back(m == 0.0 ? map.component_ptr(i) : std::make_shared<const LoopTransformedMap>(map.component_ptr(i), m));
    out.transformed.push_back(check_monotonicity(*components.back(), options.scan));
  }
  out.inclusion.map = DiagonalMap(std::move(components));

  const Matrix GM = system.G * out.m.asDiagonal();
  LureSystem& transformed = out.inclusion.system;
  transformed = system;
  transformed.A = system.A - GM * system.H;
  if (system.D.size() != 0) transformed.B = system.B - GM * system.D;
  return out;
}

}  // namespace hysim
