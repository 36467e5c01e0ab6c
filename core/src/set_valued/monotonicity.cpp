#include "hysim/core/set_valued/monotonicity.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "hysim/core/errors.hpp"

namespace hysim {
namespace {

struct SlopeSample {
  double v;
  double slope;
};

// Golden-section search for the minimum of the slope on [a, b] (the slope is smooth on a branch).
SlopeSample refine_minimum(const ScalarSetValuedMap& map, double a, double b) {
  const double ratio = 0.5 * (std::sqrt(5.0) - 1.0);
  double c = b - ratio * (b - a), d = a + ratio * (b - a);
  double fc = map.branch_slope(c), fd = map.branch_slope(d);
  for (int i = 0; i < 100 && (b - a) > 1e-14 * std::max(1.0, std::abs(a) + std::abs(b)); ++i) {
    if (fc < fd) {
      b = d, d = c, fd = fc;
      c = b - ratio * (b - a), fc = map.branch_slope(c);
    } else {
      a = c, c = d, fc = fd;
      d = a + ratio * (b - a), fd = map.branch_slope(d);
    }
  }
  return fc < fd ? SlopeSample{c, fc} : SlopeSample{d, fd};
}

}  // namespace

MonotonicityReport check_monotonicity(const ScalarSetValuedMap& map, const MonotonicityScan& scan) {
  if (!(scan.v_min < scan.v_max) || !std::isfinite(scan.v_min) || !std::isfinite(scan.v_max))
    throw ArgumentError(fmt::format("check_monotonicity: need finite v_min < v_max, got [{}, {}]", scan.v_min, scan.v_max));
  if (scan.samples_per_branch < 3)
    throw ArgumentError(fmt::format("check_monotonicity: samples_per_branch must be >= 3, got {}", scan.samples_per_branch));

  // Branch ends: the scan range cut at the set-valued points inside it.
  std::vector<double> ends{scan.v_min};
  for (double s : map.set_valued_points())
    if (s > scan.v_min && s < scan.v_max) ends.push_back(s);
  ends.push_back(scan.v_max);

  MonotonicityReport report;
  report.most_negative_slope = std::numeric_limits<double>::infinity();
  std::vector<double> grid;
  for (std::size_t k = 0; k + 1 < ends.size(); ++k) {
    const double a = ends[k], b = ends[k + 1];
    grid.clear();
    for (int i = 0; i < scan.samples_per_branch; ++i) grid.push_back(a + (b - a) * (i + 0.5) / scan.samples_per_branch);
    // Crowd samples towards set-valued ends, where slopes like -Fs delta/(1 + delta|v|)^2 peak.
    for (int e = 1; e <= 12; ++e) {
      const double offset = (b - a) * std::pow(10.0, -e);
      if (map.is_set_valued_at(a)) grid.push_back(a + offset);
      if (map.is_set_valued_at(b)) grid.push_back(b - offset);
    }
    std::sort(grid.begin(), grid.end());
    std::size_t best = grid.size();
    double best_slope = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < grid.size(); ++i) {
      if (map.value(grid[i]).is_empty()) continue;  // outside the domain (normal cones)
      const double slope = map.branch_slope(grid[i]);
      if (slope < best_slope) best_slope = slope, best = i;
    }
    if (best == grid.size()) continue;
    SlopeSample minimum{grid[best], best_slope};
    const double lo = best > 0 ? grid[best - 1] : a, hi = best + 1 < grid.size() ? grid[best + 1] : b;
    if (!map.value(lo).is_empty() && !map.value(hi).is_empty() && !map.is_set_valued_at(lo) && !map.is_set_valued_at(hi)) {
      const SlopeSample refined = refine_minimum(map, lo, hi);
      if (refined.slope < minimum.slope) minimum = refined;
    }
    if (minimum.slope < report.most_negative_slope) report.most_negative_slope = minimum.slope, report.at = minimum.v;
  }
  if (std::isinf(report.most_negative_slope)) report.most_negative_slope = 0.0;  // no branch inside the range

  // A vertical segment must join its branches upwards: rho(s-) <= lower end, upper end <= rho(s+).
  for (double s : map.set_valued_points()) {
    if (s <= scan.v_min || s >= scan.v_max) continue;
    const Interval set = map.value(s);
    const double delta = 1e-9 * std::max(1.0, std::abs(s));
    const Interval left = map.value(s - delta), right = map.value(s + delta);
    const double tol = 1e-6 * (1.0 + std::max(std::abs(left.lower), std::abs(right.lower)));
    if ((!left.is_empty() && left.lower > set.lower + tol) || (!right.is_empty() && right.lower < set.upper - tol)) {
      report.monotone = false;
      report.message = fmt::format(
          "{} is not monotone: at the set-valued point v = {} the set [{}, {}] does not join its branches upwards "
          "(rho({}-) = {}, rho({}+) = {})",
          map.describe(), s, set.lower, set.upper, s, left.lower, s, right.lower);
      return report;
    }
  }

  report.monotone = report.most_negative_slope >= -scan.tolerance;
  report.message = report.monotone
                       ? fmt::format("{} is monotone on [{}, {}]: smallest slope {:.9g} at v = {:.9g}", map.describe(),
                                     scan.v_min, scan.v_max, report.most_negative_slope, report.at)
                       : fmt::format("{} is not monotone: most negative slope {:.9g} at v = {:.9g}", map.describe(),
                                     report.most_negative_slope, report.at);
  return report;
}

void require_monotone(const DiagonalMap& rho, const MonotonicityScan& scan, std::string_view caller,
                      std::string_view needed_by) {
  for (int i = 0; i < rho.dimension(); ++i) {
    const MonotonicityReport report = check_monotonicity(rho.component(i), scan);
    if (!report.monotone)
      throw ModelError(fmt::format(
          "{}: component {} of rho is not monotone ({}); {} needs a monotone map: apply a loop transformation first "
          "(loop_transform(inclusion) replaces rho by rho(v) - m v with m <= {:.9g} and A by A - m G H)",
          caller, i, report.message, needed_by, report.most_negative_slope));
  }
}

}  // namespace hysim
