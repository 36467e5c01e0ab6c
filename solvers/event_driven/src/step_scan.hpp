#pragma once
// The in-step scan: after each CVODE step [ta, tb] every guard of the active mode is sampled on
// the dense output (CVODE compares signs at step ends only, so two crossings in one step cancel),
// masked components are watched for the side they move to, and every crossing in the first
// sub-interval that has one is located (Illinois regula falsi) to the event time tolerance. A
// step whose ends show every guard clear of zero by more than its curvature allows is let go
// without interior samples (adaptive_guard_checks). The guard values at the last sample are kept
// here between steps, as is CVODE's last root-function evaluation, reused at the step end it was
// made at.
#include <limits>
#include <vector>

#include "crossing.hpp"
#include "cvode_integrator.hpp"
#include "flow_start.hpp"
#include "guard_table.hpp"
#include "model_calls.hpp"
#include "run_summary.hpp"

namespace hysim::detail {

/// The flow a step belongs to.
struct FlowView {
  ModeId mode;
  double start_time;
  long steps;                // CVODE steps since its start, this one included
  double sampling_interval;  // h_q (0: none declared)
};

class StepScan {
 public:
  StepScan(const EventDrivenOptions& options, const GuardTable& table, ModelCalls& calls, FlowStart& flow_start,
           RunStop& stop, int state_dim);
  void attach(CvodeIntegrator& integrator) { integrator_ = &integrator; }

  /// The guard values at the last sample (at a flow start: at the start), unmasked.
  Vector& last_values() { return g_before_; }
  /// Work space of the size of the guard vector.
  Vector& work() { return g_work_; }

  /// A new flow: no curvature estimate, no cached root evaluation.
  void begin_flow() {
    previous_valid_ = false;
    cached_root_time_ = std::numeric_limits<double>::quiet_NaN();
  }
  /// CVODE's root-function evaluation at (t, x), unmasked (the first `count` values of g).
  void remember_roots(double t, ConstVectorRef x, ConstVectorRef g, Eigen::Index count) {
    cached_root_time_ = t;
    cached_root_state_ = x;
    cached_roots_.head(count) = g.head(count);
  }

  /// Scans the step [ta, tb] of `flow`. On return `crossings` holds the earliest crossing(s),
  /// located in time, or is empty.
  void scan(const FlowView& flow, double ta, double tb, bool cvode_root, std::vector<Crossing>& crossings);

  /// Twice the event time tolerance: crossings this close are simultaneous.
  double simultaneity(double t) const { return 2.0 * tolerance(t); }
  double tolerance(double t) const { return event_time_tolerance(options_, t, integrator_->last_step_size()); }
  /// Keeps the earliest crossings (simultaneous within the tolerance), at one time.
  void keep_simultaneous(std::vector<Crossing>& crossings, double flow_start) {
    detail::keep_simultaneous(crossings, scratch_, [this](double t) { return simultaneity(t); }, flow_start);
  }

 private:
  bool guards_clear(const FlowView& flow, double ta, double tb) const;
  double locate(const FlowView& flow, std::size_t i, double a, double b, double g_a);
  double locate_firing_entry(const FlowView& flow, std::size_t i, double a, double b, int side);

  static constexpr double kCurvatureSafety = 8.0;

  const EventDrivenOptions& options_;
  const GuardTable& table_;
  ModelCalls& calls_;
  FlowStart& flow_start_;
  RunStop& stop_;
  CvodeIntegrator* integrator_ = nullptr;

  Vector g_before_, g_sample_, g_work_, x_sample_;
  // The guards at the step end before the last one (g_previous_ at previous_step_time_), for the
  // curvature test; valid from the second unmasked step of a flow on.
  Vector g_start_, g_previous_;
  double previous_step_time_ = 0.0;
  bool previous_valid_ = false;
  Vector cached_roots_, cached_root_state_;
  double cached_root_time_ = std::numeric_limits<double>::quiet_NaN();
  std::vector<Crossing> scratch_;
};

}  // namespace hysim::detail
