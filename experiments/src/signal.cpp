#include "hysim/experiments/signal.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "hysim/core/errors.hpp"

namespace hysim::experiments {

Signal Signal::channel(Eigen::Index i) const {
  if (i < 0 || i >= channels()) {
    throw ArgumentError(fmt::format("signal: channel {} does not exist ({} channels)", i, channels()));
  }
  return {time, values.row(i)};
}

void Signal::validate(const std::string& what) const {
  if (time.size() == 0 || values.cols() != time.size()) {
    throw ArgumentError(fmt::format("{}: {} times but {} sample columns (need the same, at least one)", what,
                                    time.size(), values.cols()));
  }
  for (Eigen::Index k = 0; k < time.size(); ++k) {
    if (!std::isfinite(time[k]) || (k > 0 && !(time[k] > time[k - 1]))) {
      throw ArgumentError(fmt::format("{}: time[{}] = {} is not finite or does not exceed the one before", what, k,
                                      time[k]));
    }
    for (Eigen::Index i = 0; i < values.rows(); ++i) {
      if (!std::isfinite(values(i, k))) {
        throw ArgumentError(fmt::format("{}: channel {} at sample {} (t = {}) is {}", what, i, k, time[k],
                                        values(i, k)));
      }
    }
  }
}

double Signal::uniform_step(const std::string& what, double tolerance) const {
  validate(what);
  if (samples() < 2) {
    throw ArgumentError(fmt::format("{}: needs at least two samples for a step", what));
  }
  std::vector<double> steps(static_cast<std::size_t>(samples() - 1));
  for (Eigen::Index k = 1; k < samples(); ++k) {
    steps[static_cast<std::size_t>(k - 1)] = time[k] - time[k - 1];
  }
  std::vector<double> sorted = steps;
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2), sorted.end());
  const double median = sorted[sorted.size() / 2];
  for (std::size_t k = 0; k < steps.size(); ++k) {
    if (std::abs(steps[k] - median) > tolerance * median) {
      throw ArgumentError(fmt::format("{}: not uniformly sampled: the step before sample {} (t = {}) is {} s, the "
                                      "median is {} s (resample it first)",
                                      what, k + 1, time[static_cast<Eigen::Index>(k + 1)], steps[k], median));
    }
  }
  return median;
}

}  // namespace hysim::experiments
