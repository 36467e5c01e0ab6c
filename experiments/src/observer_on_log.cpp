#include "hysim/experiments/observer_on_log.hpp"

#include <fmt/format.h>

#include <cmath>

#include "hysim/experiments/output_file.hpp"

namespace hysim::experiments {

std::string HoldReport::text() const {
  return fmt::format("held on a uniform grid: {} samples, {} repeat a logged sample, {} logged samples skipped\n",
                     grid_samples, repeated, skipped);
}

ExperimentLog hold_on_uniform_grid(const ExperimentLog& log, double h, HoldReport* report) {
  log.validate();
  if (!(std::isfinite(h) && h > 0.0)) {
    throw ArgumentError(fmt::format("hold_on_uniform_grid: h = {} must be finite and > 0", h));
  }
  const double t0 = log.time[0];
  const double span = log.time[log.time.size() - 1] - t0;
  const double slack = 1e-9 * h;
  const auto count = static_cast<Eigen::Index>(std::floor(span / h + 1e-9)) + 1;
  ExperimentLog out;
  out.columns = log.columns;
  out.summary = log.summary;
  out.time.resize(count);
  out.inputs.resize(log.inputs.rows(), count);
  out.outputs.resize(log.outputs.rows(), count);
  out.validation.resize(log.validation.rows(), count);
  HoldReport r;
  r.grid_samples = static_cast<std::size_t>(count);
  Eigen::Index source = 0, last_taken = -1;
  for (Eigen::Index k = 0; k < count; ++k) {
    const double t = t0 + static_cast<double>(k) * h;
    while (source + 1 < log.time.size() && log.time[source + 1] <= t + slack) ++source;
    if (source == last_taken) {
      ++r.repeated;
    } else {
      r.skipped += static_cast<std::size_t>(source - last_taken - 1);
    }
    last_taken = source;
    out.time[k] = t;
    out.inputs.col(k) = log.inputs.col(source);
    out.outputs.col(k) = log.outputs.col(source);
    out.validation.col(k) = log.validation.col(source);
    if (!log.lines.empty()) out.lines.push_back(log.lines[static_cast<std::size_t>(source)]);
  }
  r.skipped += static_cast<std::size_t>(log.time.size() - 1 - last_taken);
  if (report) *report = r;
  return out;
}

std::string format_estimates(const EstimateTrace& trace, const std::vector<std::string>& state_names,
                             const std::vector<std::string>& validation_names) {
  if (static_cast<Eigen::Index>(state_names.size()) != trace.estimates.rows() ||
      static_cast<Eigen::Index>(validation_names.size()) != trace.validation_error.rows()) {
    throw ArgumentError(fmt::format("format_estimates: {} state and {} validation names for a {}-state estimate "
                                    "with {} validation errors",
                                    state_names.size(), validation_names.size(), trace.estimates.rows(),
                                    trace.validation_error.rows()));
  }
  std::vector<std::string> fields{"t"};
  fields.insert(fields.end(), state_names.begin(), state_names.end());
  for (const auto& v : validation_names) fields.push_back("e_" + v);
  std::string out = csv_line(fields);
  for (Eigen::Index k = 0; k < trace.time.size(); ++k) {
    fields.clear();
    fields.push_back(exact_number(trace.time[k]));
    for (Eigen::Index i = 0; i < trace.estimates.rows(); ++i) fields.push_back(exact_number(trace.estimates(i, k)));
    for (Eigen::Index i = 0; i < trace.validation_error.rows(); ++i) {
      fields.push_back(exact_number(trace.validation_error(i, k)));
    }
    out += csv_line(fields);
  }
  return out;
}

void write_estimates(const std::filesystem::path& path, const EstimateTrace& trace,
                     const std::vector<std::string>& state_names, const std::vector<std::string>& validation_names) {
  write_output_file("the estimates", path, format_estimates(trace, state_names, validation_names));
}

}  // namespace hysim::experiments
