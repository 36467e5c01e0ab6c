#pragma once
// Is a scalar map monotone? Maximal monotone maps are what the Moreau scheme (and the observer
// theory of Doris et al. 2008, Sec. II-B) need; friction laws with a Stribeck effect are not.
//
//   MonotonicityReport r = check_monotonicity(StribeckFriction(models::paper_rotor().friction()));
//   r.monotone;              // false
//   r.most_negative_slope;   // about -0.02086, r.at about +-1.337 rad/s
//
// The check samples branch_slope() on every branch inside [v_min, v_max] (evenly spaced points
// plus points crowding geometrically towards each set-valued point, where slopes such as those of
// F_s sign(v)/(1 + delta|v|) are steepest), refines the smallest sample by golden-section search,
// and checks that each vertical segment joins its neighbouring branches (rho(s-) <= lower end,
// upper end <= rho(s+)).
#include <string>
#include <string_view>

#include "hysim/core/set_valued/diagonal_map.hpp"
#include "hysim/core/set_valued/scalar_set_valued_map.hpp"

namespace hysim {

/// Where and how densely check_monotonicity() samples a map.
struct MonotonicityScan {
  double v_min = -100.0;            ///< Left end of the scanned range of v (finite, < v_max).
  double v_max = 100.0;             ///< Right end of the scanned range of v (finite).
  /// Evenly spaced slope samples on each branch piece inside [v_min, v_max] (>= 3), before the 12 extra samples
  /// crowding towards each set-valued end.
  int samples_per_branch = 20000;
  /// Slopes down to -tolerance count as monotone (rounding in difference-free slopes is far smaller).
  double tolerance = 1e-9;
};

/// The verdict of check_monotonicity() on one scalar map.
struct MonotonicityReport {
  /// True when no slope below -tolerance was found and every vertical segment joins its branches upwards.
  bool monotone = true;
  /// The smallest slope found on any branch (positive for strictly increasing maps, 0 for relays).
  double most_negative_slope = 0.0;
  double at = 0.0;  ///< where it was found
  /// Why the map is not monotone, or a one-line confirmation.
  std::string message;
};

/// Throws ArgumentError if the scan range is empty or has fewer than 3 samples per branch.
MonotonicityReport check_monotonicity(const ScalarSetValuedMap& map, const MonotonicityScan& scan = {});

/// Checks every component of rho and throws ModelError for the first that is not monotone:
/// "<caller>: component i of rho is not monotone (<why>); <needed_by> needs a monotone map: apply a
/// loop transformation first (loop_transform(inclusion) ... with m <= <slope>)". The one refusal
/// of a non-monotone map, for every solver and observer that needs one.
void require_monotone(const DiagonalMap& rho, const MonotonicityScan& scan, std::string_view caller,
                      std::string_view needed_by);

}  // namespace hysim
