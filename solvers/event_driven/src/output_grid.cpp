// The output grid of both event-driven solvers (see output_grid.hpp).
#include "output_grid.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "hysim/core/errors.hpp"

namespace hysim::detail {

void OutputGrid::prepare(const char* who, double t0, const EventDrivenOptions& options) {
  times_.clear();
  if (options.output_interval > 0.0) {
    const double count = std::floor((options.t_end - t0) / options.output_interval);
    if (count > 5e7)
      throw ArgumentError(
          fmt::format("{}: output_interval = {} gives {:.3g} samples; at most 5e7", who, options.output_interval, count));
    times_.reserve(static_cast<std::size_t>(count) + options.output_times.size());  // one allocation, whatever t_end
    for (long k = 1; k <= static_cast<long>(count); ++k)
      times_.push_back(t0 + static_cast<double>(k) * options.output_interval);
  }
  for (double t : options.output_times)
    if (t > t0 && t <= options.t_end) times_.push_back(t);
  std::sort(times_.begin(), times_.end());
  times_.erase(std::unique(times_.begin(), times_.end()), times_.end());
  next_ = 0;
}

void OutputGrid::seek_after(double t) {
  next_ = static_cast<std::size_t>(std::upper_bound(times_.begin(), times_.end(), t) - times_.begin());
}

}  // namespace hysim::detail
