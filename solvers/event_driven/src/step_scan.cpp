// The in-step scan of the event-driven run (see step_scan.hpp).
#include "step_scan.hpp"

#include <algorithm>
#include <cmath>

namespace hysim::detail {

StepScan::StepScan(const EventDrivenOptions& options, const GuardTable& table, ModelCalls& calls, FlowStart& flow_start,
                   RunStop& stop, int state_dim)
    : options_(options), table_(table), calls_(calls), flow_start_(flow_start), stop_(stop) {
  const int roots = table.root_count();
  g_before_ = Vector::Zero(roots);
  g_sample_ = Vector::Zero(roots);
  g_work_ = Vector::Zero(roots);
  g_start_ = Vector::Zero(roots);
  g_previous_ = Vector::Zero(roots);
  cached_roots_ = Vector::Zero(roots);
  cached_root_state_ = Vector::Zero(state_dim);
  x_sample_ = Vector::Zero(state_dim);
  scratch_.reserve(static_cast<std::size_t>(roots) + 64);
}

// The sufficiency test that lets a step go without interior samples: every guard component keeps
// one strict sign at both ends of [ta, tb], and by more than kCurvatureSafety times what its
// curvature allows. A pair of crossings inside the step needs g to leave its chord by more
// than min(|g(ta)|, |g(tb)|); a g with second derivative g'' leaves it by at most
// |g''| (tb - ta)^2 / 8, and g'' is estimated by the divided difference of the last three step
// ends (exact for a quadratic g(t)). The guarantee of a declared h_q rests on the step ends
// alone (max step h_q), so it is not affected.
inline bool StepScan::guards_clear(const FlowView& flow, double ta, double tb) const {
  if (!previous_valid_) return false;
  const double tp = previous_step_time_;
  if (!(tp < ta)) return false;
  const double h = tb - ta;
  const auto& layout = table_.components(flow.mode);
  for (std::size_t i = 0; i < layout.size(); ++i) {
    const auto idx = static_cast<Eigen::Index>(i);
    if (flow_start_.masked(i)) return false;
    const double ga = g_before_[idx], gb = cached_roots_[idx], gp = g_previous_[idx];
    const int side = sign_of(ga);
    if (side == 0 || sign_of(gb) != side) return false;
    const double curvature = 2.0 * ((gb - ga) / h - (ga - gp) / (ta - tp)) / (tb - tp);
    const double deviation = std::abs(curvature) * h * h / 8.0;
    if (!(std::min(std::abs(ga), std::abs(gb)) > kCurvatureSafety * deviation)) return false;
  }
  return true;
}

void StepScan::scan(const FlowView& flow, double ta, double tb, bool cvode_root, std::vector<Crossing>& crossings) {
  crossings.clear();
  const auto& layout = table_.components(flow.mode);
  if (layout.empty()) return;
  const auto count = static_cast<Eigen::Index>(layout.size());
  const int forced = flow.sampling_interval > 0.0  // CVODE's max step keeps this small; the count makes the spacing certain
                         ? static_cast<int>(std::min(1e6, std::ceil((tb - ta) / flow.sampling_interval)))
                         : 1;
  const int samples = std::max(options_.interior_guard_checks.value_or(kDefaultInteriorGuardChecks) + 1, forced);
  const bool end_known = cached_root_time_ == tb && cached_root_state_ == integrator_->state();
  if (end_known && !cvode_root && forced <= 1 && samples > 1 && options_.adaptive_guard_checks &&
      guards_clear(flow, ta, tb)) {
    g_previous_.head(count) = g_before_.head(count);
    g_before_.head(count) = cached_roots_.head(count);
    previous_step_time_ = ta;
    ++stop_.summary().steps_without_interior_checks;
    return;
  }
  const bool any_masked = flow_start_.any_masked(layout.size());
  g_start_.head(count) = g_before_.head(count);
  double s_before = ta;
  for (int k = 1; k <= samples; ++k) {
    const bool last = (k == samples);
    const double s = last ? tb : ta + (tb - ta) * static_cast<double>(k) / samples;
    if (last) {
      x_sample_ = integrator_->state();
    } else if (!interpolate_or_stop(*integrator_, s, x_sample_, stop_)) {
      return;
    }
    if (last && end_known) {
      g_sample_.head(count) = cached_roots_.head(count);
    } else if (!calls_.guards(flow.mode, s, x_sample_, g_sample_)) {
      calls_.stop_for_failure(stop_);
      return;
    }
    const std::vector<int>* cvode_roots = (last && cvode_root) ? &integrator_->roots_found() : nullptr;
    for (std::size_t i = 0; i < layout.size(); ++i) {
      const auto idx = static_cast<Eigen::Index>(i);
      const double g = g_sample_[idx];
      Mask& mask = flow_start_.mask(i);
      if (mask.active) {
        if (mask.firing_side != 0 && sign_of(g) == mask.firing_side && std::abs(g) > options_.guard_zero_band) {
          // Enabled since the start of the flow. In the flow's first step nothing has been
          // output yet and the jump is at t_s; later, time cannot go back past samples already
          // written, so the jump is where the guard entered its firing side in this step.
          const double t_fire = flow.steps == 1 ? flow.start_time : locate_firing_entry(flow, i, ta, s, mask.firing_side);
          if (stop_.stopped()) return;
          crossings.push_back({static_cast<int>(i), t_fire, mask.firing_side, false, layout[i].rank, layout[i].transition});
        } else if (g != 0.0 && sign_of(g) != mask.firing_side &&
                   (mask.firing_side != 0 || std::abs(g) > options_.guard_zero_band)) {
          // Moved away from its firing side: an ordinary guard from now on. A rising/falling
          // guard unmasks on the sign alone, so a bounce lower than the band is still seen; an
          // `either` guard has no side to leave and must clear the band, or noise would flip it.
          mask.active = false;
          g_before_[idx] = g;
        }
        continue;
      }
      if (crosses(layout[i].direction, g_before_[idx], g)) {
        const bool by_cvode = cvode_roots && (*cvode_roots)[i] != 0;
        const double t_cross = by_cvode ? tb : locate(flow, i, s_before, s, g_before_[idx]);
        if (stop_.stopped()) return;
        crossings.push_back({static_cast<int>(i), t_cross, -sign_of(g_before_[idx]), by_cvode, layout[i].rank,
                             layout[i].transition});
      }
    }
    if (!crossings.empty()) {
      keep_simultaneous(crossings, flow.start_time);
      for (const auto& c : crossings)
        if (!c.seen_by_cvode) ++stop_.summary().interior_crossings;
      return;
    }
    for (std::size_t i = 0; i < layout.size(); ++i)
      if (!flow_start_.masked(i)) g_before_[static_cast<Eigen::Index>(i)] = g_sample_[static_cast<Eigen::Index>(i)];
    s_before = s;
  }
  g_previous_.head(count) = g_start_.head(count);
  previous_step_time_ = ta;
  previous_valid_ = !any_masked;
}

// Locates the crossing of component i in (a, b] on the dense output (Illinois variant of
// regula falsi); returns a time at which the guard is already on its post-crossing side.
double StepScan::locate(const FlowView& flow, std::size_t i, double a, double b, double g_a) {
  const auto idx = static_cast<Eigen::Index>(i);
  const CrossingDirection direction = table_.components(flow.mode)[i].direction;
  double g_b = g_sample_[idx];
  const double tol = tolerance(b);
  int kept_side = 0;
  for (int iteration = 0; iteration < 200 && b - a > tol; ++iteration) {
    double m = b - g_b * (b - a) / (g_b - g_a);
    if (!(m > a && m < b) || !std::isfinite(m)) m = 0.5 * (a + b);
    // Keep away from the ends so the bracket shrinks even when the guard is flat.
    m = std::clamp(m, a + 0.5 * tol, b - 0.5 * tol);
    if (!interpolate_or_stop(*integrator_, m, x_sample_, stop_)) return b;
    if (!calls_.guards(flow.mode, m, x_sample_, g_work_)) {
      calls_.stop_for_failure(stop_);
      return b;
    }
    const double g_m = g_work_[idx];
    if (crosses(direction, g_a, g_m)) {
      b = m;
      g_b = g_m;
      if (kept_side == -1) g_a *= 0.5;  // Illinois: halve the stale end to avoid one-sided convergence
      kept_side = -1;
    } else {
      a = m;
      g_a = g_m;
      if (kept_side == 1) g_b *= 0.5;
      kept_side = 1;
    }
  }
  return b;
}

// The first time in [a, b] at which masked component i is on its firing side (a if it is
// there already at the start of the step).
double StepScan::locate_firing_entry(const FlowView& flow, std::size_t i, double a, double b, int side) {
  const auto idx = static_cast<Eigen::Index>(i);
  auto on_firing_side = [&](double t) {
    if (!interpolate_or_stop(*integrator_, t, x_sample_, stop_)) return true;
    if (!calls_.guards(flow.mode, t, x_sample_, g_work_)) {
      calls_.stop_for_failure(stop_);
      return true;
    }
    return side * g_work_[idx] > 0.0;
  };
  if (on_firing_side(a)) return a;
  const double tol = tolerance(b);
  while (b - a > tol && !stop_.stopped()) {
    const double m = 0.5 * (a + b);
    (on_firing_side(m) ? b : a) = m;
  }
  return b;
}

}  // namespace hysim::detail
