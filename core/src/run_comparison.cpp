#include "hysim/core/run_comparison.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <string>

#include "hysim/core/errors.hpp"

namespace hysim {
namespace {

// Walks one arc along a non-decreasing grid: the first sample within the tolerance of each time.
class GridReader {
 public:
  GridReader(const HybridArc& arc, const char* which, double tolerance) : arc_(arc), which_(which), tolerance_(tolerance) {}

  Eigen::Map<const Vector> state_at(double t) {
    while (next_ < arc_.size() && arc_.time(next_) < t - tolerance_) ++next_;
    if (next_ == arc_.size() || std::abs(arc_.time(next_) - t) > tolerance_)
      throw ArgumentError(fmt::format("max_state_error: the {} has no sample within {} of t = {} (nearest after: {}); "
                                      "record it at the grid times",
                                      which_, tolerance_, t, next_ == arc_.size() ? "none" : fmt::format("{}", arc_.time(next_))));
    return arc_.state(next_);
  }

 private:
  const HybridArc& arc_;
  const char* which_;
  double tolerance_;
  std::size_t next_ = 0;
};

void require_finite_state(ConstVectorRef x, const char* caller, const char* which, double t) {
  if (!x.allFinite())
    throw ArgumentError(fmt::format("{}: the {}'s state at t = {} is not finite; a diverged or failed run has no error "
                                    "against a reference",
                                    caller, which, t));
}

void require_same_state_dim(const HybridArc& run, const HybridArc& reference, const char* caller) {
  if (run.state_dim() != reference.state_dim())
    throw ArgumentError(fmt::format("{}: the run has {} states, the reference {}", caller, run.state_dim(), reference.state_dim()));
}

// Whether an event of the arc lies within `radius` of t (events are in time order).
bool near_event(const HybridArc& arc, double t, double radius) {
  const auto& events = arc.events();
  const auto first = std::lower_bound(events.begin(), events.end(), t - radius,
                                      [](const EventRecord& e, double value) { return e.time < value; });
  return first != events.end() && first->time <= t + radius;
}

// Event indices of each label, in time order.
std::map<std::string, std::vector<std::size_t>> events_by_label(const HybridArc& arc) {
  std::map<std::string, std::vector<std::size_t>> out;
  for (std::size_t e = 0; e < arc.events().size(); ++e) out[arc.event_label(e)].push_back(e);
  return out;
}

}  // namespace

StateError max_state_error(const HybridArc& run, const HybridArc& reference, std::span<const double> times,
                           const StateErrorOptions& options) {
  require_same_state_dim(run, reference, "max_state_error");
  if (!(options.time_tolerance >= 0.0) || !(options.skip_near_events >= 0.0))
    throw ArgumentError(fmt::format("max_state_error: time_tolerance = {} and skip_near_events = {} must be >= 0",
                                    options.time_tolerance, options.skip_near_events));
  GridReader in_run(run, "run", options.time_tolerance), in_reference(reference, "reference", options.time_tolerance);
  StateError out;
  for (std::size_t k = 0; k < times.size(); ++k) {
    const double t = times[k];
    if (k > 0 && t < times[k - 1])
      throw ArgumentError(fmt::format("max_state_error: grid times decrease at {} ({} < {})", k, t, times[k - 1]));
    if (options.skip_near_events > 0.0 &&
        (near_event(run, t, options.skip_near_events) || near_event(reference, t, options.skip_near_events))) {
      ++out.skipped;
      continue;
    }
    const auto x = in_run.state_at(t);
    const auto x_ref = in_reference.state_at(t);
    require_finite_state(x, "max_state_error", "run", t);
    require_finite_state(x_ref, "max_state_error", "reference", t);
    const double error = (x - x_ref).lpNorm<Eigen::Infinity>();
    if (out.compared == 0 || error > out.max) out.max = error, out.at = t;
    ++out.compared;
  }
  return out;
}

double final_state_error(const HybridArc& run, const HybridArc& reference) {
  require_same_state_dim(run, reference, "final_state_error");
  if (run.empty() || reference.empty())
    throw ArgumentError(fmt::format("final_state_error: the {} has no samples", run.empty() ? "run" : "reference"));
  const auto x = run.state(run.size() - 1);
  const auto x_ref = reference.state(reference.size() - 1);
  require_finite_state(x, "final_state_error", "run", run.time(run.size() - 1));
  require_finite_state(x_ref, "final_state_error", "reference", reference.time(reference.size() - 1));
  return (x - x_ref).lpNorm<Eigen::Infinity>();
}

EventMatch match_events(const HybridArc& run, const HybridArc& reference, double time_tolerance) {
  if (!(time_tolerance >= 0.0))
    throw ArgumentError(fmt::format("match_events: time_tolerance = {} must be >= 0", time_tolerance));
  EventMatch out;
  const auto& run_events = run.events();
  const auto& reference_events = reference.events();
  out.same_sequence = run_events.size() == reference_events.size();
  for (std::size_t e = 0; out.same_sequence && e < run_events.size(); ++e)
    out.same_sequence = run.event_label(e) == reference.event_label(e);

  auto run_by_label = events_by_label(run);
  for (const auto& [label, ref_indices] : events_by_label(reference)) {
    const std::vector<std::size_t> none;
    const auto found = run_by_label.find(label);
    const std::vector<std::size_t>& run_indices = found == run_by_label.end() ? none : found->second;
    std::size_t i = 0, j = 0;  // run, reference
    while (i < run_indices.size() && j < ref_indices.size()) {
      const double t_run = run_events[run_indices[i]].time, t_ref = reference_events[ref_indices[j]].time;
      if (std::abs(t_run - t_ref) <= time_tolerance) {
        out.pairs.push_back({run_indices[i], ref_indices[j], t_run - t_ref});
        out.max_gap = std::max(out.max_gap, std::abs(t_run - t_ref));
        ++i, ++j;
      } else if (t_run < t_ref) {
        out.unmatched_run.push_back(run_indices[i++]);
      } else {
        out.unmatched_reference.push_back(ref_indices[j++]);
      }
    }
    for (; i < run_indices.size(); ++i) out.unmatched_run.push_back(run_indices[i]);
    for (; j < ref_indices.size(); ++j) out.unmatched_reference.push_back(ref_indices[j]);
    if (found != run_by_label.end()) run_by_label.erase(found);
  }
  for (const auto& [label, run_indices] : run_by_label)
    out.unmatched_run.insert(out.unmatched_run.end(), run_indices.begin(), run_indices.end());
  std::sort(out.pairs.begin(), out.pairs.end(), [](const EventPair& a, const EventPair& b) { return a.reference < b.reference; });
  std::sort(out.unmatched_run.begin(), out.unmatched_run.end());
  std::sort(out.unmatched_reference.begin(), out.unmatched_reference.end());
  return out;
}

ObservedOrder observed_order(std::span<const double> h, std::span<const double> error) {
  if (h.size() < 2 || h.size() != error.size())
    throw ArgumentError(fmt::format("observed_order: {} step sizes and {} errors; need the same number, at least 2", h.size(),
                                    error.size()));
  for (std::size_t i = 0; i < h.size(); ++i) {
    if (!(std::isfinite(h[i]) && h[i] > 0.0))
      throw ArgumentError(fmt::format("observed_order: step size {} is h = {}; need a finite h > 0", i, h[i]));
    if (!(std::isfinite(error[i]) && error[i] > 0.0))
      throw ArgumentError(fmt::format("observed_order: the error at h = {} (point {}) is {}; need a finite error > 0", h[i], i,
                                      error[i]));
    if (i > 0 && h[i] == h[i - 1])
      throw ArgumentError(fmt::format("observed_order: points {} and {} have the same step size {}", i - 1, i, h[i]));
  }
  // Centred sums: the slope does not lose digits to a large mean of log h.
  const double n = static_cast<double>(h.size());
  double mx = 0.0, my = 0.0;
  for (std::size_t i = 0; i < h.size(); ++i) mx += std::log(h[i]), my += std::log(error[i]);
  mx /= n, my /= n;
  double sxy = 0.0, sxx = 0.0;
  for (std::size_t i = 0; i < h.size(); ++i) {
    sxy += (std::log(h[i]) - mx) * (std::log(error[i]) - my);
    sxx += (std::log(h[i]) - mx) * (std::log(h[i]) - mx);
  }
  ObservedOrder out;
  out.fitted = sxy / sxx;
  for (std::size_t k = 1; k < h.size(); ++k) out.pairwise.push_back(std::log(error[k - 1] / error[k]) / std::log(h[k - 1] / h[k]));
  return out;
}

}  // namespace hysim
