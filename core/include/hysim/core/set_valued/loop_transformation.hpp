#pragma once
// Loop transformation (Doris et al. 2008, Sec. IV-A): a map rho whose slope is bounded below by
// m < 0 is replaced by the monotone rho~(v) = rho(v) - m v, and the linear part absorbs m v:
//
//   -G rho(Hx + Du) = -G rho~(Hx + Du) - G M (Hx + Du)   =>   A~ = A - G M H,  B~ = B - G M D,
//
// M = diag(m_1, ..., m_l). The solution x(t) is the same.
//
//   LoopTransformation lt = loop_transform(belt.inclusion);
//   lt.m[0];                // about -3 for F(v) = sign(v)/(1 + 3|v|): the slope found at v -> 0
//   simulate_moreau(lt.inclusion, state, options, arc);
//   fmt::print("{}\n", lt.report());
//
// The m used is the most negative slope found minus a small margin (so rounding in the numerical
// minimum cannot leave rho~ slightly decreasing); pass LoopTransformOptions::m to impose your own
// (e.g. the paper's -0.02) and read lt.transformed[i].monotone to see whether it suffices.
#include <optional>
#include <string>
#include <vector>

#include "hysim/core/lure_inclusion.hpp"
#include "hysim/core/set_valued/diagonal_map.hpp"
#include "hysim/core/set_valued/monotonicity.hpp"

namespace hysim {

/// rho~(v) = rho(v) - m v.
class LoopTransformedMap final : public ScalarSetValuedMap {
 public:
  /// Wraps (and shares) `original`. Throws ModelError if it is null or m is not finite.
  LoopTransformedMap(std::shared_ptr<const ScalarSetValuedMap> original, double m);
  /// The slope m subtracted from the original map (m <= 0 for a loop transformation).
  double m() const { return m_; }
  /// The untransformed map rho; its set-valued points and region names are this map's too.
  const ScalarSetValuedMap& original() const { return *original_; }

  std::string describe() const override;
  Interval value(double v) const override;
  std::span<const double> set_valued_points() const override { return original_->set_valued_points(); }
  double branch_slope(double v) const override { return original_->branch_slope(v) - m_; }
  BranchValue branch_value_and_slope(double v) const override {
    const BranchValue o = original_->branch_value_and_slope(v);
    return {o.value - m_ * v, o.slope - m_};
  }
  ResolventPoint resolvent_point(double gamma, double w) const override;
  std::string region_name(int region) const override { return original_->region_name(region); }

 private:
  std::shared_ptr<const ScalarSetValuedMap> original_;
  double m_;
};

/// How loop_transform() chooses m: imposed, or from a monotonicity scan of each component.
struct LoopTransformOptions {
  /// Impose m (one entry per component) instead of computing it.
  std::optional<Vector> m = std::nullopt;
  /// m = most_negative_slope - relative_margin * max(1, |most_negative_slope|).
  double relative_margin = 1e-6;
  MonotonicityScan scan = {};  ///< Sampling of each map by check_monotonicity(), for both rho and rho~.
};

/// The result of loop_transform(): the transformed inclusion, the m used and the monotonicity of rho and rho~.
struct LoopTransformation {
  /// A~, B~ (C, G, H, D unchanged) and rho~ (components with m_i = 0 are the original maps).
  LureInclusion inclusion;
  Vector m;           ///< per component; 0 where the component was already monotone
  std::vector<MonotonicityReport> original;     ///< per component, of rho
  std::vector<MonotonicityReport> transformed;  ///< per component, of rho~
  /// True when every transformed component rho~_i was found monotone.
  bool monotone() const;
  /// Several lines: per component the slope found, the m used and whether rho~ is monotone.
  std::string report() const;
};

/// Throws ModelError as inclusion.validate() does, ArgumentError if an imposed m has the wrong
/// size or is not finite.
LoopTransformation loop_transform(const LureInclusion& inclusion, const LoopTransformOptions& options = {});

}  // namespace hysim
