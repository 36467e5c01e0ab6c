#pragma once
// A scalar set-valued map rho : R -> 2^R, the building block of the feedback in a Lur'e
// inclusion xdot in A x + B u - G rho(H x + D u) (eq. 9 of Doris et al. 2008).
//
// The graph of every map here is a continuous curve: single-valued *branches* between finitely
// many *set-valued points* s_1 < ... < s_k, where rho(s_i) is an interval (a vertical segment of
// the graph, e.g. the static friction interval [-Ts, Ts] at zero velocity). A user map implements
// value(), set_valued_points() and branch_slope(); the resolvent, the sampled graph, the phase of
// a point and the least-norm selection come for free. A map whose value and slope share work (the
// tanh of a Stribeck law) also overrides branch_value_and_slope(), the one call the resolvent's
// Newton iteration makes per iterate.
//
//   SignMap relay(-1.0, 1.0);                 // rho(v) = sign(v), rho(0) = [-1, 1]
//   relay.value(0.0);                         // Interval{-1, 1}
//   relay.selection(0.0);                     // 0: the element of least norm
//   double v = relay.resolvent(0.1, 0.05);    // (I + 0.1 rho)^{-1}(0.05) = 0: stuck at the set-valued point
//   relay.region_name(relay.region(v));       // "stick"
#include <limits>
#include <span>
#include <string>
#include <vector>

namespace hysim {

/// A closed interval [lower, upper] of the real line; either end may be infinite. Empty when
/// lower > upper (a point outside the domain of a map).
struct Interval {
  double lower = 0.0;  ///< Left end (may be -inf).
  double upper = 0.0;  ///< Right end (may be +inf).

  /// The degenerate interval [v, v]: rho(v) on a branch.
  static Interval point(double v) { return {v, v}; }
  /// The empty interval [+inf, -inf]: rho outside the map's domain.
  static Interval empty() { return {std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()}; }

  /// True when lower > upper (no element).
  bool is_empty() const { return lower > upper; }
  /// True when lower == upper (a single element, e.g. a branch value).
  bool is_point() const { return lower == upper; }
  /// True when x lies in [lower - tolerance, upper + tolerance].
  bool contains(double x, double tolerance = 0.0) const { return x >= lower - tolerance && x <= upper + tolerance; }
  /// Distance from x to the interval (0 inside; +inf for an empty interval).
  double distance(double x) const {
    if (is_empty()) return std::numeric_limits<double>::infinity();
    if (x < lower) return lower - x;
    if (x > upper) return x - upper;
    return 0.0;
  }
  /// The element of least absolute value (the "minimal section" of the map).
  double least_norm() const;
};

/// rho(v) and d rho / dv at a point v on a branch (branch_value_and_slope()).
struct BranchValue {
  double value = 0.0;  ///< rho(v), equal to value(v).lower.
  double slope = 0.0;  ///< d rho / dv at v.
};

/// A resolvent point v = (I + gamma rho)^{-1}(w) with rho there (resolvent_point()).
struct ResolventPoint {
  double v = 0.0;  ///< The resolvent (I + gamma rho)^{-1}(w).
  /// rho(v): the segment when v is a set-valued point, else the branch value as a point (value(v)
  /// to rounding; see resolvent_point()).
  Interval value;
};

/// One vertex of a sampled graph: the point (v, rho) of the graph.
struct GraphPoint {
  double v = 0.0;    ///< Abscissa: the map's argument.
  double rho = 0.0;  ///< Ordinate: an element of rho(v) (an end of the segment at a set-valued point).
};

/// A scalar set-valued map rho : R -> 2^R, single-valued branches joined at finitely many set-valued points (base of all maps).
class ScalarSetValuedMap {
 public:
  virtual ~ScalarSetValuedMap() = default;

  /// What the map is, with its parameters, e.g. "sign(v) with rho(0) = [-1, 1]" (for messages).
  virtual std::string describe() const = 0;
  /// rho(v): a point on a branch, an interval (possibly unbounded) at a set-valued point, or empty
  /// outside the map's domain.
  virtual Interval value(double v) const = 0;
  /// The set-valued points s_1 < ... < s_k, sorted (empty for a single-valued map).
  virtual std::span<const double> set_valued_points() const = 0;
  /// d rho / dv on a branch. `v` is never a set-valued point.
  virtual double branch_slope(double v) const = 0;
  /// value(v).lower and branch_slope(v) in one call, for v not a set-valued point: what the default
  /// resolvent evaluates once per Newton iterate. The default makes the two calls; a map overrides
  /// it when they share work. The value must be value(v).lower exactly (the resolvent's root is
  /// that of v + gamma value(v)); the slope may differ from branch_slope(v) by rounding.
  virtual BranchValue branch_value_and_slope(double v) const { return {value(v).lower, branch_slope(v)}; }

  /// The resolvent (I + gamma rho)^{-1}(w) for gamma > 0: the unique v with w in v + gamma rho(v).
  /// Requires rho monotone. resolvent_point(gamma, w).v.
  double resolvent(double gamma, double w) const { return resolvent_point(gamma, w).v; }
  /// The resolvent point together with rho there, so that a step solver can check its multiplier
  /// against rho(v) without evaluating the law again. The default locates w against the vertical
  /// segments of the graph (returning s_i and rho(s_i) exactly when w hits one, which is what keeps
  /// a stuck velocity at exactly zero) and otherwise solves v + gamma rho(v) = w on the branch by
  /// Newton's method safeguarded with a bisection bracket; the branch value it returns is the last
  /// evaluated one carried along the slope over the final Newton step (a few ulps of v), which
  /// matches value(v) to rounding. Piecewise-linear maps override it with the closed form and
  /// value(v) itself.
  virtual ResolventPoint resolvent_point(double gamma, double w) const;

  /// Name of a region (see region()): for one set-valued point "slip-", "stick", "slip+"; for none
  /// "smooth"; otherwise "branch0", "point0", "branch1", ... Maps may give better names.
  virtual std::string region_name(int region) const;

  /// The element of least norm of rho(v) (a single-valued selection; rho(v) itself where it is single-valued).
  double selection(double v) const { return value(v).least_norm(); }
  /// True when v is exactly one of set_valued_points() (no tolerance).
  bool is_set_valued_at(double v) const;
  /// Where v lies: region 2i is the branch below s_{i+1} (above s_i), region 2i+1 is the point s_{i+1}.
  /// Odd regions are "stick" phases (the multiplier is inside a set value), even ones "slip" phases.
  int region(double v) const;
  /// Number of regions, 2k + 1 for k set-valued points: region() returns values in [0, region_count()).
  int region_count() const { return 2 * static_cast<int>(set_valued_points().size()) + 1; }
  /// True for an odd region, i.e. a set-valued point (a "stick" phase).
  static bool is_stick_region(int region) { return region % 2 == 1; }
  /// The initial-phase rule every paradigm shares (make_moreau_state, the contact solver, the
  /// stick/slip automata through their invariants): a state in `region` whose multiplier would
  /// have to be `required` to hold v where it is. On a branch, that region. On a set-valued point
  /// s_i, the point itself (stick) if required lies in rho(s_i) = [lo, hi], ends included;
  /// otherwise the branch v moves into once the multiplier stops at the nearer end: above
  /// (region + 1) if required > hi, below (region - 1) if required < lo (for H G > 0, which every
  /// paradigm requires of a sticking contact). Throws ArgumentError for a region outside
  /// [0, region_count()).
  int phase_region(int region, double required) const;
  /// phase_region(region(v), required): the region a run started at v enters.
  int initial_region(double v, double required) const { return phase_region(region(v), required); }

  /// A Clarke generalized derivative of w -> resolvent(gamma, w): 0 where the resolvent sits on a
  /// set-valued point with w strictly inside its segment, 1 / (1 + gamma rho'(v)) on a branch.
  /// This is what a semismooth Newton solve of the coupled (l > 1) step problem needs.
  double resolvent_derivative(double gamma, double w) const { return resolvent_derivative(gamma, w, resolvent(gamma, w)); }
  /// The same when v = resolvent(gamma, w) is already known (a Newton solve that has just resolved
  /// w): no second resolvent.
  double resolvent_derivative(double gamma, double w, double v) const;

  /// The graph on [v_min, v_max], `samples` evenly spaced points plus both ends of every vertical
  /// segment, ordered by v (for plots). Throws ArgumentError if v_min >= v_max or samples < 2.
  std::vector<GraphPoint> graph(double v_min, double v_max, int samples) const;

 protected:
  /// The branch value at v (v not a set-valued point): value(v).lower.
  double branch_value(double v) const { return value(v).lower; }
};

}  // namespace hysim
