#pragma once
// Running a sampled observer (fixed period h, one step(y_k, u_k) per sample) over a log.
//
//   ExperimentLog log = read_experiment_log("beam.csv", spec);
//   ExperimentLog grid = hold_on_uniform_grid(log, observer.sample_period());   // if non-uniform
//   SampledObserverState s = observer.make_state(xhat0, grid.time[0]);
//   EstimateTrace trace = run_observer_on_log(grid,
//       [&](ConstVectorRef y, ConstVectorRef u) { observer.step(s, y, u); },
//       [&] { return s.xhat; },
//       [&](const Vector& xhat) -> Vector { return beam.C2 * xhat; });   // compared with y2
//   write_estimates("est.csv", trace, {"q1", ...}, log.columns.validation);
//
// At sample k the trace holds xhat_k, the estimate the observer has at t_k from the data before
// t_k, and its error against the log's validation signals at t_k; then step(y_k, u_k) is called.
#include <filesystem>
#include <string>
#include <vector>

#include "hysim/experiments/experiment_log.hpp"

namespace hysim::experiments {

/// The log as a fixed-rate observer sees it: samples at t_first + k h <= t_last, each holding the
/// latest logged sample at or before it (zero-order hold). The summary counts the grid samples
/// that repeat a logged one (inside gaps, or where the log is sparser than h) and the logged
/// samples no grid sample takes (where it is denser); `lines` gives each grid sample's source line.
/// ArgumentError unless h is finite and > 0.
struct HoldReport {
  std::size_t grid_samples = 0;  ///< samples of the grid, floor((t_last - t_first) / h) + 1
  std::size_t repeated = 0;  ///< grid samples that hold a logged sample another grid sample took
  std::size_t skipped = 0;   ///< logged samples no grid sample takes
  /// The three counts in one line for a terminal.
  std::string text() const;
};
/// The held log described above; `report`, when given, receives its counts.
ExperimentLog hold_on_uniform_grid(const ExperimentLog& log, double h, HoldReport* report = nullptr);

/// Estimates over a log: column k at time[k].
struct EstimateTrace {
  Vector time;              ///< the log's time stamps t_k [s]
  Matrix estimates;         ///< state dimension x samples
  Matrix validation_error;  ///< predicted(xhat_k) - validation_k; 0 rows when the log has none
  std::vector<std::size_t> lines;  ///< the log's source line of each sample (empty when the log has none)
};

/// Runs the observer over the log as described at the top: at each t_k records estimate() and predicted(xhat_k) minus the
/// validation signals, then calls step(y_k, u_k). Validates the log first.
template <class Step, class Estimate, class Predicted>
EstimateTrace run_observer_on_log(const ExperimentLog& log, Step&& step, Estimate&& estimate, Predicted&& predicted) {
  log.validate();
  const Eigen::Index n = log.time.size();
  EstimateTrace trace;
  trace.time = log.time;
  trace.lines = log.lines;
  for (Eigen::Index k = 0; k < n; ++k) {
    const Vector xhat = estimate();
    if (k == 0) {
      trace.estimates.resize(xhat.size(), n);
      trace.validation_error.resize(log.validation.rows(), n);
    }
    trace.estimates.col(k) = xhat;
    if (log.validation.rows() > 0) {
      trace.validation_error.col(k) = predicted(xhat);
      trace.validation_error.col(k) -= log.validation.col(k);
    }
    step(log.outputs.col(k), log.inputs.col(k));
  }
  return trace;
}

/// CSV: t, the estimate's components (state_names, one per row of estimates), then
/// "e_<name>" per validation column. Written as an OutputFile (output_file.hpp): never half a file,
/// a link kept a link, a FIFO or a device written in place.
std::string format_estimates(const EstimateTrace& trace, const std::vector<std::string>& state_names,
                             const std::vector<std::string>& validation_names);
/// Writes format_estimates(trace, state_names, validation_names) to `path` as an OutputFile.
void write_estimates(const std::filesystem::path& path, const EstimateTrace& trace,
                     const std::vector<std::string>& state_names, const std::vector<std::string>& validation_names);

}  // namespace hysim::experiments
