#include "hysim/core/set_valued/theta_split_map.hpp"

#include <fmt/format.h>

#include <cmath>

#include "hysim/core/errors.hpp"

namespace hysim {

bool ThetaSplitMap::splittable(const ScalarSetValuedMap& map) {
  for (double s : map.set_valued_points()) {
    const Interval set = map.value(s);
    if (set.is_empty() || !std::isfinite(set.lower) || !std::isfinite(set.upper)) return false;
  }
  return true;
}

ThetaSplitMap::ThetaSplitMap(std::shared_ptr<const ScalarSetValuedMap> original, double theta)
    : original_(std::move(original)), theta_(theta) {
  if (!original_) throw ModelError("ThetaSplitMap: the original map is a null pointer");
  if (!(theta >= 0.0 && theta <= 1.0)) throw ModelError(fmt::format("ThetaSplitMap: theta must be in [0, 1], got {}", theta));
  if (!splittable(*original_))
    throw ModelError(fmt::format("ThetaSplitMap: {} has an unbounded set value, so it has no finite jump part to split off",
                                 original_->describe()));
  const auto points = original_->set_valued_points();
  if (points.empty()) {
    levels_.assign(1, 0.0);
    return;
  }
  levels_.reserve(points.size() + 1);
  levels_.push_back(original_->value(points.front()).lower);
  for (double s : points) {
    const Interval set = original_->value(s);
    levels_.push_back(levels_.back() + (set.upper - set.lower));
  }
}

std::string ThetaSplitMap::describe() const {
  return fmt::format("jump part + {} x smooth part of [{}]", theta_, original_->describe());
}

double ThetaSplitMap::smooth_part(double v) const {
  // Regions 2i (branches) and 2i + 1 (points) both sit on level i of sigma from below.
  const int r = region(v);
  return original_->value(v).lower - levels_[static_cast<std::size_t>(r / 2)];
}

Interval ThetaSplitMap::jump_part(double v) const {
  const int r = region(v);
  const auto i = static_cast<std::size_t>(r / 2);
  return is_stick_region(r) ? Interval{levels_[i], levels_[i + 1]} : Interval::point(levels_[i]);
}

ResolventPoint ThetaSplitMap::resolvent_point(double gamma, double w) const {
  if (!(gamma > 0.0) || !std::isfinite(gamma) || !std::isfinite(w) || theta_ == 0.0)
    return ScalarSetValuedMap::resolvent_point(gamma, w);
  // v + gamma (sigma + theta phi)(v) = w. Locate w against the vertical segments first; on branch b
  // sigma is the constant levels_[b], so v + gamma theta rho(v) = w - gamma (1 - theta) levels_[b]:
  // the original's resolvent at gamma theta, whose unique solution is the branch point sought.
  const auto points = set_valued_points();
  std::size_t branch = 0;
  for (; branch < points.size(); ++branch) {
    const double s = points[branch];
    const Interval set = value(s);
    if (w < s + gamma * set.lower) break;
    if (w <= s + gamma * set.upper) return {s, set};
  }
  const ResolventPoint o = original_->resolvent_point(gamma * theta_, w - gamma * (1.0 - theta_) * levels_[branch]);
  return {o.v, combined_value(o.value, o.v)};
}

BranchValue ThetaSplitMap::branch_value_and_slope(double v) const {
  // value(v).lower with sigma the constant level of v's branch, and the original's slope scaled.
  const BranchValue o = original_->branch_value_and_slope(v);
  const double sigma = levels_[static_cast<std::size_t>(region(v) / 2)];
  return {theta_ * o.value + (1.0 - theta_) * sigma, theta_ * o.slope};
}

Interval ThetaSplitMap::value(double v) const { return combined_value(original_->value(v), v); }

Interval ThetaSplitMap::combined_value(const Interval& rho, double v) const {
  if (rho.is_empty()) return rho;
  const Interval sigma = jump_part(v);
  return {theta_ * rho.lower + (1.0 - theta_) * sigma.lower, theta_ * rho.upper + (1.0 - theta_) * sigma.upper};
}

}  // namespace hysim
