#pragma once
// Set-valued dry friction with a Stribeck (negative damping) branch: law (18) of Doris et al. 2008,
//
//   T(v) = (Ts + T1 (1 - 2/(1 + e^{w1|v|})) + T2 (1 - 2/(1 + e^{w2|v|}))) sign(v) + b v,  v != 0,
//   T(0) = [-Ts, Ts].
//
// (1 - 2/(1 + e^x) = tanh(x/2), which is how it is evaluated.) With the identified parameters of
// Table I the law is NOT monotone (T2 < 0 makes the friction drop with speed); check_monotonicity()
// finds the most negative slope and loop_transform() removes it.
//
//   StribeckFriction paper(models::paper_rotor().friction());  // Table I (hysim/models/paper_rotor.hpp)
//   paper.value(0.0);          // [-0.1642, 0.1642]
//   paper.branch_slope(1.34);  // about -0.0209 (negative: not monotone)
#include <array>

#include "hysim/core/set_valued/scalar_set_valued_map.hpp"

namespace hysim {

/// The six parameters Ts, T1, T2, w1, w2, b of the Stribeck law (18) (the paper's units: torques in Nm).
struct StribeckParameters {
  double static_level = 0.0;  ///< Ts > 0: the static friction interval is [-Ts, Ts]
  double T1 = 0.0;            ///< Level of the first tanh term, reached as w1 |v| grows [Nm]; any sign
  double T2 = 0.0;            ///< Level of the second tanh term [Nm]; negative for a Stribeck drop (Table I: T2 < 0)
  double w1 = 0.0;            ///< [s/rad] >= 0
  double w2 = 0.0;            ///< [s/rad] >= 0
  double viscous = 0.0;       ///< b [Nms/rad]
};

/// Dry friction with Stribeck branches, law (18): rho(0) = [-Ts, Ts], tanh terms and viscous b v elsewhere (may be non-monotone).
class StribeckFriction final : public ScalarSetValuedMap {
 public:
  /// Throws ModelError if a parameter is not finite, Ts <= 0 or w1, w2 < 0.
  explicit StribeckFriction(const StribeckParameters& parameters);
  /// The parameters the law was made with (a copy kept by the map).
  const StribeckParameters& parameters() const { return p_; }

  std::string describe() const override;
  Interval value(double v) const override;
  std::span<const double> set_valued_points() const override { return points_; }
  double branch_slope(double v) const override;
  /// The value and the slope from the same two tanh (the slope as (w/2)(1 - tanh)(1 + tanh), equal
  /// to branch_slope()'s sech^2 to rounding).
  BranchValue branch_value_and_slope(double v) const override;

 private:
  StribeckParameters p_;
  std::array<double, 1> points_{0.0};
};

}  // namespace hysim
