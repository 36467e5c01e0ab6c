#pragma once
// The step times of a fixed-step run from t_start to t_end: whole steps of h at t_start + k h (no
// drift from adding h), then one shortened step landing on t_end unless the remainder is below
// 1e-9 h (then the last whole step lands on t_end). Shared by the time-stepping schemes so that
// they take the same steps over the same interval; and the progress callback's pacing.
#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <string_view>

#include "hysim/core/errors.hpp"
#include "hysim/core/input.hpp"

namespace hysim::detail {

class StepSchedule {
 public:
  /// Throws ArgumentError (starting with `caller`) for a non-finite t_end, t_end < t_start, or
  /// more steps than max_steps.
  StepSchedule(double t_start, double t_end, double h, long max_steps, std::string_view caller)
      : t_start_(t_start), t_end_(t_end), h_(h) {
    if (!std::isfinite(t_end) || t_end < t_start)
      throw ArgumentError(fmt::format("{}: t_end = {} must be finite and >= the state's t = {}", caller, t_end, t_start));
    const double span = t_end - t_start;
    const double whole = std::floor(span / h * (1.0 + 1e-12));
    const double count = whole + (span - whole * h > 1e-9 * h ? 1.0 : 0.0);
    if (count > static_cast<double>(max_steps))
      throw ArgumentError(fmt::format("{}: t_end - t = {} needs {} steps of h = {}, more than max_steps = {}", caller, span, count, h,
                                      max_steps));
    count_ = static_cast<long>(count);
  }

  long count() const { return count_; }
  /// The end of step k = 1..count(): t_start + k h, and exactly t_end for the last.
  double time(long k) const { return k == count_ ? t_end_ : t_start_ + static_cast<double>(k) * h_; }
  /// The size of the last step: h, or the remainder.
  double last_step() const { return count_ == 0 ? h_ : t_end_ - (t_start_ + static_cast<double>(count_ - 1) * h_); }

 private:
  double t_start_, t_end_, h_;
  long count_ = 0;
};

/// The input contract (input.hpp) for a fixed step: a time scale that is not 0 or positive and
/// finite, or a step h longer than a declared one, is refused (ArgumentError starting with caller).
inline void refuse_step_over_input(double h, double time_scale, std::string_view caller) {
  check_input_time_scale(time_scale, caller);
  if (time_scale > 0.0 && h > time_scale)
    throw ArgumentError(fmt::format("{}: the step h = {} is longer than the input's declared time scale {}: a fixed step would pass over "
                                    "the input's features; take h <= {}",
                                    caller, h, time_scale, time_scale));
}

/// Calls a run's progress callback about every `interval_s` of wall time, looking at the clock
/// once every 1024 steps.
class ProgressThrottle {
 public:
  explicit ProgressThrottle(double interval_s) : interval_s_(interval_s), last_(std::chrono::steady_clock::now()) {}
  template <class Callback>
  void step(long steps, const Callback& callback) {
    if ((steps & 1023) != 0) return;
    const auto now = std::chrono::steady_clock::now();
    if (std::chrono::duration<double>(now - last_).count() < interval_s_) return;
    callback();
    last_ = now;
  }

 private:
  double interval_s_;
  std::chrono::steady_clock::time_point last_;
};

}  // namespace hysim::detail
