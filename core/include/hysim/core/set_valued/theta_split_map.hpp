#pragma once
// The split a theta-scheme needs to earn its order on a set-valued law: rho = sigma + phi, with
//
//   sigma  piecewise constant, carrying the jumps of rho at its set-valued points s_1 < ... < s_k
//          (sigma = rho(s_1).lower below s_1, and rises by the length of rho(s_j) at each s_j;
//          sigma(s_j) is that vertical segment);
//   phi    = rho - sigma, single-valued and continuous (Lipschitz where rho's branches are).
//
// For Stribeck friction sigma is Ts Sign(v) and phi the smooth remainder (T1, T2 and viscous
// terms, and -m v after a loop transformation); for a relay phi is 0; for a single-valued map
// sigma is 0 and phi is the map.
//
// A Moreau step that is fully implicit in rho is first order whatever theta is. Treating sigma
// implicitly (that is where stick phases are exact) and phi by the theta-rule,
//
//   x_{k+1} = x_k + h (theta f_{k+1} + (1 - theta) f_k) - h G lambda,   f = A x + B u - G phi(H x + D u),
//   lambda in sigma(v_{k+1}),
//
// makes theta = 1/2 second order between switches. The implicit part of that step is the map
// ThetaSplitMap = sigma + theta phi = theta rho + (1 - theta) sigma, whose resolvent the step
// problem takes; smooth_part() gives phi for the explicit part. It is monotone when rho is
// (sigma is non-decreasing, and phi has rho's slopes away from the points).
//
//   auto law = std::make_shared<const StribeckFriction>(parameters);
//   ThetaSplitMap half(law, 0.5);
//   half.smooth_part(0.3);     // rho(0.3) - Ts
//   half.value(0.0);           // [-Ts, Ts]: the jump part sticks exactly as rho does
//
// Applies to maps whose set values are bounded (friction, relays, single-valued maps); a normal
// cone, whose set values are half-lines, has no finite jump part: splittable() is false and the
// constructor throws ModelError.
#include <memory>
#include <vector>

#include "hysim/core/set_valued/scalar_set_valued_map.hpp"

namespace hysim {

/// The implicit part sigma + theta phi = theta rho + (1 - theta) sigma of a theta-step on rho = sigma (jumps) + phi (smooth).
class ThetaSplitMap final : public ScalarSetValuedMap {
 public:
  /// Throws ModelError if `original` is null or not splittable(), or theta is outside [0, 1].
  ThetaSplitMap(std::shared_ptr<const ScalarSetValuedMap> original, double theta);
  /// True if every set value of `map` is a bounded interval (so the jump part is finite).
  static bool splittable(const ScalarSetValuedMap& map);

  /// The map rho that is split; its set-valued points and region names are this map's too.
  const ScalarSetValuedMap& original() const { return *original_; }
  /// The weight of the smooth part phi in this map, in [0, 1] (1: the original map itself).
  double theta() const { return theta_; }
  /// phi(v) = rho(v) - sigma(v): single-valued everywhere, set-valued points included.
  double smooth_part(double v) const;
  /// sigma(v): a point between set-valued points, the segment rho(s_j) - phi(s_j) at s_j.
  Interval jump_part(double v) const;

  std::string describe() const override;
  Interval value(double v) const override;
  std::span<const double> set_valued_points() const override { return original_->set_valued_points(); }
  double branch_slope(double v) const override { return theta_ * original_->branch_slope(v); }
  BranchValue branch_value_and_slope(double v) const override;
  /// Through the original's resolvent: on a branch sigma is constant (see the .cpp).
  ResolventPoint resolvent_point(double gamma, double w) const override;
  std::string region_name(int region) const override { return original_->region_name(region); }

 private:
  // theta rho + (1 - theta) sigma(v) for rho = original().value(v).
  Interval combined_value(const Interval& rho, double v) const;

  std::shared_ptr<const ScalarSetValuedMap> original_;
  double theta_;
  // sigma just below each set-valued point and just above the last one: levels_[j] for
  // s_j < v < s_{j+1} (levels_[0] below s_1).
  std::vector<double> levels_;
};

}  // namespace hysim
