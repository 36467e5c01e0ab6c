#pragma once
// How a run of either event-driven solver ends and is reported: the first stop wins and is
// written into the summary; the CVODE counters, the closing sample of the arc and the progress
// callback are kept the same way by both solvers. Everything here is called from the step loop,
// so nothing allocates except the message of a stop.
#include <chrono>
#include <string>

#include "cvode_integrator.hpp"
#include "hysim/core/hybrid_arc.hpp"
#include "hysim/solvers/event_driven.hpp"

namespace hysim::detail {

/// Where a run stops. Every component that can end the run reports here; the first report is
/// the one kept (a failure found while handling an earlier one does not overwrite it).
class RunStop {
 public:
  explicit RunStop(EventDrivenSummary& summary) : summary_(summary) {}

  bool stopped() const { return stopped_; }
  /// The run may go on again (a restart from a changed context).
  void resume() { stopped_ = false; }
  void stop(Termination termination, std::string message) {
    if (stopped_) return;
    stopped_ = true;
    summary_.termination = termination;
    summary_.message = std::move(message);
  }
  /// Stops at t_end, writing the message into the room it already has: no allocation at the end.
  void reach_end(double t_end);

  EventDrivenSummary& summary() { return summary_; }

 private:
  EventDrivenSummary& summary_;
  bool stopped_ = false;
};

/// An empty summary of a run about to start (every Jacobian analytic until a mode without one).
EventDrivenSummary fresh_summary();

/// Copies CVODE's counters since `before` into the summary.
void copy_cvode_stats(const CvodeStats& now, const CvodeStats& before, EventDrivenSummary& summary);

/// The sample (t, j, q, x) that closes a call, unless the arc ends with it already.
inline void add_closing_sample(HybridArc& arc, double t, int j, ModeId q, ConstVectorRef x) {
  const std::size_t n = arc.size();
  if (n == 0 || arc.time(n - 1) != t || arc.mode(n - 1) != q || arc.jump_index(n - 1) != j) arc.add_sample(t, j, q, x);
}

/// EventDrivenOptions::progress, called about every progress_interval_s of wall time. The clock
/// is read only every 256 steps, which keeps its cost out of the step loop.
class ProgressReporter {
 public:
  explicit ProgressReporter(const EventDrivenOptions& options) : options_(options) {}
  void step(double t, long jumps, long steps) {
    if (options_.progress && (steps & 255) == 0) report(t, jumps, steps);
  }

 private:
  void report(double t, long jumps, long steps);
  const EventDrivenOptions& options_;
  std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
};

}  // namespace hysim::detail

namespace hysim::detail {

/// Stops the run for a failed dense output at t.
void stop_for_interpolation(double t, RunStop& stop);

/// Dense output x(t) inside CVODE's last step, or a stop: asked for only inside the last step, so
/// a failure here is CVODE's, not the model's.
inline bool interpolate_or_stop(CvodeIntegrator& integrator, double t, VectorRef x, RunStop& stop) {
  if (integrator.interpolate(t, x)) return true;
  stop_for_interpolation(t, stop);
  return false;
}

}  // namespace hysim::detail
