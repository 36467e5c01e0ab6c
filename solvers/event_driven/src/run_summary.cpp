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

RunCounts counts_of(const EventDrivenSummary& s) {
  return {s.steps,        s.rhs_evaluations,    s.jacobian_evaluations,          s.root_function_calls,
          s.jumps,        s.interior_crossings, s.steps_without_interior_checks, s.zeno_stops,
          s.wall_time_s};
}

void describe_call(const EventDrivenSummary& run, const RunCounts& before, EventDrivenSummary& call) {
  call.termination = run.termination;
  call.message.assign(run.message);
  call.t_final = run.t_final;
  call.steps = run.steps - before.steps;
  call.rhs_evaluations = run.rhs_evaluations - before.rhs_evaluations;
  call.jacobian_evaluations = run.jacobian_evaluations - before.jacobian_evaluations;
  call.root_function_calls = run.root_function_calls - before.root_function_calls;
  call.jumps = run.jumps - before.jumps;
  call.interior_crossings = run.interior_crossings - before.interior_crossings;
  call.steps_without_interior_checks = run.steps_without_interior_checks - before.steps_without_interior_checks;
  call.zeno_stops = run.zeno_stops - before.zeno_stops;
  call.method_used = run.method_used;
  call.jacobian_used = run.jacobian_used;
  call.wall_time_s = run.wall_time_s - before.wall_time_s;
  call.warnings.resize(run.warnings.size());
  for (std::size_t i = 0; i < run.warnings.size(); ++i) call.warnings[i].assign(run.warnings[i]);
}

}  // namespace hysim::detail

namespace hysim::detail {

bool interpolate_or_stop(CvodeIntegrator& integrator, double t, VectorRef x, RunStop& stop) {
  if (integrator.interpolate(t, x)) return true;
  stop.stop(Termination::solver_failure,
            fmt::format("CVodeGetDky failed at t = {:.17g} (outside the last step?); please report this", t));
  return false;
}

}  // namespace hysim::detail
