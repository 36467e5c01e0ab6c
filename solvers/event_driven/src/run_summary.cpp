// How a run of either event-driven solver ends and is reported (see run_summary.hpp).
#include "run_summary.hpp"

#include <fmt/format.h>

#include <iterator>

namespace hysim::detail {

void RunStop::reach_end(double t_end) {
  if (stopped_) return;
  stopped_ = true;
  summary_.termination = Termination::reached_end_time;
  summary_.message.clear();
  fmt::format_to(std::back_inserter(summary_.message), "reached t_end = {}", t_end);
}

EventDrivenSummary fresh_summary() {
  EventDrivenSummary summary;
  summary.termination = Termination::not_run;
  summary.message.clear();
  summary.jacobian_used = true;
  return summary;
}

void copy_cvode_stats(const CvodeStats& now, const CvodeStats& before, EventDrivenSummary& summary) {
  summary.steps = now.steps - before.steps;
  summary.rhs_evaluations = now.rhs_evaluations - before.rhs_evaluations;
  summary.jacobian_evaluations = now.jacobian_evaluations - before.jacobian_evaluations;
  summary.root_function_calls = now.root_function_calls - before.root_function_calls;
}

void ProgressReporter::report(double t, long jumps, long steps) {
  const auto now = std::chrono::steady_clock::now();
  if (std::chrono::duration<double>(now - last_).count() < options_.progress_interval_s) return;
  last_ = now;
  options_.progress(t, jumps, steps);
}

}  // namespace hysim::detail

namespace hysim::detail {

void stop_for_interpolation(double t, RunStop& stop) {
  stop.stop(Termination::solver_failure,
            fmt::format("CVodeGetDky failed at t = {:.17g} (outside the last step?); please report this", t));
}

}  // namespace hysim::detail
