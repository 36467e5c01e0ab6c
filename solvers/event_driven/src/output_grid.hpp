#pragma once
// The output grid shared by both event-driven solvers: the requested sample times (every
// output_interval from t0, plus output_times), sorted once per run, and the cursor that writes
// the ones a step covers. Built before the step loop, so the loop itself never allocates for it.
#include <cstddef>
#include <vector>

#include "hysim/solvers/event_driven.hpp"

namespace hysim::detail {

class OutputGrid {
 public:
  /// The grid times in (t0, options.t_end]: t0 + k output_interval (computed as such, never
  /// accumulated) and the output_times in that range, sorted, duplicates removed. Throws
  /// ArgumentError (naming `who`) for an interval that would give more than 5e7 samples.
  void prepare(const char* who, double t0, const EventDrivenOptions& options);

  std::size_t size() const { return times_.size(); }
  /// Puts the cursor on the first grid time after t (a run restarted at t).
  void seek_after(double t);

  /// Calls sample(t, at_end) for every grid time in (ta, tb], in order: at_end is true for t == tb,
  /// whose state is the step end rather than the dense output. With exclusive_end, tb itself is
  /// left for later (at a jump time the jump's own samples stand for the output). Stops and
  /// returns false as soon as sample() returns false (a failed interpolation).
  template <class Sample>
  bool write(double ta, double tb, bool exclusive_end, Sample&& sample) {
    while (next_ < times_.size()) {
      const double t = times_[next_];
      if (t <= ta) {
        ++next_;
        continue;
      }
      if (t > tb || (exclusive_end && t == tb)) break;
      if (!sample(t, t == tb)) return false;
      ++next_;
    }
    return true;
  }

 private:
  std::vector<double> times_;
  std::size_t next_ = 0;
};

}  // namespace hysim::detail
