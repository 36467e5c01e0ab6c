#include "hysim/core/set_valued/scalar_set_valued_map.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "hysim/core/errors.hpp"

namespace hysim {

double Interval::least_norm() const {
  if (lower > 0.0) return lower;
  if (upper < 0.0) return upper;
  return is_empty() ? std::numeric_limits<double>::quiet_NaN() : 0.0;
}

bool ScalarSetValuedMap::is_set_valued_at(double v) const {
  const auto points = set_valued_points();
  return std::binary_search(points.begin(), points.end(), v);
}

int ScalarSetValuedMap::region(double v) const {
  const auto points = set_valued_points();
  const auto it = std::lower_bound(points.begin(), points.end(), v);
  const int below = static_cast<int>(it - points.begin());  // set-valued points < v
  if (it != points.end() && *it == v) return 2 * below + 1;
  return 2 * below;
}

int ScalarSetValuedMap::phase_region(int region, double required) const {
  if (region < 0 || region >= region_count())
    throw ArgumentError(fmt::format("phase_region of {}: region {} is outside [0, {}); pass region(v) of a v of this map",
                                    describe(), region, region_count()));
  if (!is_stick_region(region)) return region;
  const Interval set = value(set_valued_points()[static_cast<std::size_t>(region / 2)]);
  if (required > set.upper) return region + 1;
  if (required < set.lower) return region - 1;
  return region;
}

std::string ScalarSetValuedMap::region_name(int region) const {
  const int k = static_cast<int>(set_valued_points().size());
  if (region < 0 || region > 2 * k) return fmt::format("region{}", region);
  if (k == 0) return "smooth";
  if (k == 1) return region == 0 ? "slip-" : region == 1 ? "stick" : "slip+";
  return region % 2 == 0 ? fmt::format("branch{}", region / 2) : fmt::format("point{}", region / 2);
}

namespace {

// Opens an unbounded side of the resolvent's bracket [a, b] by doubling steps away from its
// finite end. Only a bisection needs it: Newton from below the root on an increasing function
// moves right and tightens a (from above, left and tightens b), so a finite bracket is usually
// built on the way. Out of line and by value: the Newton loop keeps a and b in registers.
struct ResolventBracket {
  double a, b;
};

[[gnu::noinline]] ResolventBracket close_resolvent_bracket(const ScalarSetValuedMap& map, double gamma, double w, double a,
                                                           double b) {
  auto excess = [&](double v) { return v + gamma * map.value(v).lower - w; };  // increasing in v
  double step = 1.0 + std::abs(w);
  if (std::isinf(b)) {
    double probe = a + step;
    for (double g = excess(probe); g < 0.0; g = excess(probe)) {
      a = probe;
      step *= 2.0;
      probe = a + step;
      if (!std::isfinite(probe)) throw ModelError(fmt::format("resolvent of {}: no solution for w = {}", map.describe(), w));
    }
    b = probe;
  }
  if (std::isinf(a)) {
    double probe = b - step;
    for (double g = excess(probe); g > 0.0; g = excess(probe)) {
      b = probe;
      step *= 2.0;
      probe = b - step;
      if (!std::isfinite(probe)) throw ModelError(fmt::format("resolvent of {}: no solution for w = {}", map.describe(), w));
    }
    a = probe;
  }
  return {a, b};
}

}  // namespace

ResolventPoint ScalarSetValuedMap::resolvent_point(double gamma, double w) const {
  if (!(gamma > 0.0) || !std::isfinite(gamma))
    throw ArgumentError(fmt::format("resolvent of {}: gamma must be finite and > 0, got {}", describe(), gamma));
  if (!std::isfinite(w)) throw ArgumentError(fmt::format("resolvent of {}: argument w = {} is not finite", describe(), w));

  // v + gamma rho(v) is increasing with vertical segments [s + gamma lo, s + gamma hi] at the
  // set-valued points. Find the segment w hits, or the branch (left, right) it lies over.
  constexpr double inf = std::numeric_limits<double>::infinity();
  double left = -inf, right = inf;
  for (double s : set_valued_points()) {
    const Interval set = value(s);
    if (w < s + gamma * set.lower) {
      right = s;
      break;
    }
    if (w <= s + gamma * set.upper) return {s, set};
    left = s;
  }

  double a = left, b = right;
  // The Newton start: one Newton step from w itself (for the small gamma of a time step w is
  // within gamma |rho(w)| of the root, so the step lands within O(gamma^2) of it), taken when w is
  // on the branch; it also moves the bracket's end to w.
  double guess = std::numeric_limits<double>::quiet_NaN();
  if (std::isinf(a) && std::isinf(b)) {
    const BranchValue at = branch_value_and_slope(w);
    const double g = w + gamma * at.value - w;
    if (g == 0.0) return {w, Interval::point(at.value)};
    (g > 0.0 ? b : a) = w;
    const double derivative = 1.0 + gamma * at.slope;
    guess = derivative > 0.0 ? w - g / derivative : w - g;
  } else if (w > a && w < b) {
    const BranchValue at = branch_value_and_slope(w);
    const double g = w + gamma * at.value - w;
    if (g == 0.0) return {w, Interval::point(at.value)};
    (g < 0.0 ? a : b) = w;
    const double derivative = 1.0 + gamma * at.slope;
    if (derivative > 0.0) guess = w - g / derivative;
  }
  // Newton from that start or, if it leaves the bracket, the bracket's middle. A Newton step
  // leaving the bracket (or a non-positive derivative, which a monotone map cannot have but a
  // slightly non-monotone one can) bisects. One evaluation of the law per iterate
  // (branch_value_and_slope).
  double v;
  if (guess > a && guess < b) {
    v = guess;
  } else {
    const ResolventBracket closed = close_resolvent_bracket(*this, gamma, w, a, b);
    a = closed.a, b = closed.b;
    v = 0.5 * (a + b);
  }
  constexpr double eps = std::numeric_limits<double>::epsilon();
  for (int iteration = 0; iteration < 200; ++iteration) {
    const BranchValue at = branch_value_and_slope(v);
    const double g = v + gamma * at.value - w;
    if (g == 0.0) return {v, Interval::point(at.value)};
    (g < 0.0 ? a : b) = v;
    const double derivative = 1.0 + gamma * at.slope;
    double next = v - g / derivative;
    if (!(derivative > 0.0) || !(next > a && next < b)) {
      const ResolventBracket closed = close_resolvent_bracket(*this, gamma, w, a, b);
      a = closed.a, b = closed.b;
      next = 0.5 * (a + b);
    }
    // Converged. The law at next is at's value moved along the slope: the second-order term is of
    // the order of (4 eps v)^2, far below the rounding of an evaluation, so no evaluation is spent on it.
    if (std::abs(next - v) <= 4.0 * eps * std::max(std::abs(v), 1e-300))
      return {next, Interval::point(at.value + at.slope * (next - v))};
    if (std::isfinite(b - a) && b - a <= 4.0 * eps * std::max(std::abs(a), std::abs(b))) {
      const double middle = 0.5 * (a + b);
      return {middle, value(middle)};
    }
    v = next;
  }
  return {v, value(v)};  // 200 steps with bisection fallback halve any double bracket to its last bits
}

double ScalarSetValuedMap::resolvent_derivative(double gamma, double w, double v) const {
  // One evaluation of the law: the slope where the resolvent sits (v is given, not solved for again).
  if (is_set_valued_at(v)) {
    const Interval set = value(v);
    if (w > v + gamma * set.lower && w < v + gamma * set.upper) return 0.0;
    // On the edge of a segment: take the adjacent branch's derivative (an element of the Clarke
    // Jacobian); that side is where w moves the resolvent.
    const double side = (w >= v + gamma * set.upper) ? 1.0 : -1.0;
    const double nearby = v + side * 1e-9 * std::max(1.0, std::abs(v));
    return 1.0 / (1.0 + gamma * branch_slope(nearby));
  }
  return 1.0 / (1.0 + gamma * branch_slope(v));
}

std::vector<GraphPoint> ScalarSetValuedMap::graph(double v_min, double v_max, int samples) const {
  if (!(v_min < v_max) || !std::isfinite(v_min) || !std::isfinite(v_max))
    throw ArgumentError(fmt::format("graph of {}: need finite v_min < v_max, got [{}, {}]", describe(), v_min, v_max));
  if (samples < 2) throw ArgumentError(fmt::format("graph of {}: need at least 2 samples, got {}", describe(), samples));
  std::vector<GraphPoint> out;
  out.reserve(static_cast<std::size_t>(samples) + 2 * set_valued_points().size());
  auto points = set_valued_points();
  auto next_point = points.begin();
  for (int i = 0; i < samples; ++i) {
    const double v = v_min + (v_max - v_min) * i / (samples - 1);
    for (; next_point != points.end() && *next_point <= v; ++next_point) {
      if (*next_point < v_min) continue;
      const Interval set = value(*next_point);
      // Unbounded segments (normal cones) are drawn up to the graph's extent.
      const double extent = 1.0 + std::abs(v_max - v_min);
      out.push_back({*next_point, std::isfinite(set.lower) ? set.lower : -extent});
      out.push_back({*next_point, std::isfinite(set.upper) ? set.upper : extent});
    }
    if (is_set_valued_at(v)) continue;
    const Interval y = value(v);
    if (!y.is_empty()) out.push_back({v, y.lower});
  }
  return out;
}

}  // namespace hysim
