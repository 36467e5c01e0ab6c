#pragma once
// Piecewise-linear scalar maps. Their resolvents are computed in closed form (exact up to one
// rounding), so a Moreau step with them involves no iteration at all.
//
//   SignMap relay(-2.0, 2.0);              // 2 sign(v): the relay of xdot in -2 sign(x)
//   Saturation sat(/*gain=*/1.0, /*limit=*/0.5);
//   DeadZone dz(/*half_width=*/0.1, /*slope=*/3.0);
//   IntervalNormalCone cone(0.0, kInfinity);  // complementarity: 0 <= v  _|_  -lambda >= 0
//
// Every constructor throws ModelError naming the bad parameter (NaN, wrong order, non-positive gain).
#include <array>
#include <limits>

#include "hysim/core/set_valued/scalar_set_valued_map.hpp"

namespace hysim {

/// +inf, for an unbounded end of an IntervalNormalCone or an Interval.
inline constexpr double kInfinity = std::numeric_limits<double>::infinity();

/// Relay with bounds: rho(v) = upper for v > 0, lower for v < 0, rho(0) = [lower, upper].
/// SignMap(-1, 1) is sign(v); SignMap(-Fs, Fs) is Coulomb friction.
class SignMap final : public ScalarSetValuedMap {
 public:
  /// The relay with values lower (v < 0) and upper (v > 0). Throws ModelError unless both are finite and lower < upper.
  SignMap(double lower = -1.0, double upper = 1.0);
  /// rho(v) for v < 0, the lower end of rho(0).
  double lower() const { return lower_; }
  /// rho(v) for v > 0, the upper end of rho(0).
  double upper() const { return upper_; }

  std::string describe() const override;
  Interval value(double v) const override;
  std::span<const double> set_valued_points() const override { return points_; }
  double branch_slope(double) const override { return 0.0; }
  BranchValue branch_value_and_slope(double v) const override { return {v > 0.0 ? upper_ : lower_, 0.0}; }
  ResolventPoint resolvent_point(double gamma, double w) const override;

 private:
  double lower_, upper_;
  std::array<double, 1> points_{0.0};
};

/// rho(v) = clamp(gain v, -limit, limit): single-valued, monotone, bounded.
class Saturation final : public ScalarSetValuedMap {
 public:
  /// Slope `gain` at the origin, clamped to [-limit, limit]. Throws ModelError unless both are finite and > 0.
  Saturation(double gain = 1.0, double limit = 1.0);
  std::string describe() const override;
  Interval value(double v) const override;
  std::span<const double> set_valued_points() const override { return {}; }
  double branch_slope(double v) const override;
  BranchValue branch_value_and_slope(double v) const override { return {value(v).lower, branch_slope(v)}; }
  ResolventPoint resolvent_point(double gamma, double w) const override;

 private:
  double gain_, limit_;
};

/// rho(v) = 0 for |v| <= half_width, slope (v - half_width sign v) outside.
class DeadZone final : public ScalarSetValuedMap {
 public:
  /// Zero on [-half_width, half_width], slope `slope` outside. Throws ModelError unless both are finite, half_width >= 0
  /// and slope > 0.
  DeadZone(double half_width = 1.0, double slope = 1.0);
  std::string describe() const override;
  Interval value(double v) const override;
  std::span<const double> set_valued_points() const override { return {}; }
  double branch_slope(double v) const override;
  BranchValue branch_value_and_slope(double v) const override { return {value(v).lower, branch_slope(v)}; }
  ResolventPoint resolvent_point(double gamma, double w) const override;

 private:
  double half_width_, slope_;
};

/// The normal cone of the interval [lower, upper] (one end may be infinite):
/// rho(v) = {0} inside, (-inf, 0] at lower, [0, +inf) at upper, empty outside. Its resolvent is the
/// projection onto [lower, upper] for every gamma. With [0, +inf) it is a complementarity law:
/// lambda in rho(v)  <=>  0 <= v, -lambda >= 0, v lambda = 0.
class IntervalNormalCone final : public ScalarSetValuedMap {
 public:
  /// The normal cone of [lower, upper]. Throws ModelError for a NaN bound, lower >= upper, or both bounds infinite.
  IntervalNormalCone(double lower, double upper);
  std::string describe() const override;
  Interval value(double v) const override;
  std::span<const double> set_valued_points() const override { return {points_.data(), point_count_}; }
  double branch_slope(double) const override { return 0.0; }
  ResolventPoint resolvent_point(double gamma, double w) const override;
  std::string region_name(int region) const override;

 private:
  double lower_, upper_;
  std::array<double, 2> points_{};
  std::size_t point_count_ = 0;
};

}  // namespace hysim
