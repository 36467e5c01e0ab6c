#pragma once
// Zeno detection shared by both event-driven solvers: a ring of the last zeno_events jump times
// (or event instants, for the per-contact solver, where the events of one instant count once),
// and the message that names the cycle the jumps went round.
#include <cstddef>
#include <string>
#include <vector>

#include "hysim/core/hybrid_arc.hpp"

namespace hysim::detail {

class ZenoRing {
 public:
  /// A ring of `events` times (>= 2, as EventDrivenOptions::validate requires).
  ZenoRing(int events, double window);

  /// Forgets every time recorded (a new run).
  void clear() { count_ = 0; }
  /// Records a jump at t; true when it and the `capacity() - 1` before it lie within the window.
  bool record(double t) {
    const std::size_t capacity = times_.size();
    times_[count_ % capacity] = t;
    ++count_;
    if (count_ < capacity) return false;
    oldest_ = times_[count_ % capacity];
    return t - oldest_ <= window_;
  }
  std::size_t capacity() const { return times_.size(); }
  /// The earliest time in the ring at the last record() that returned true.
  double oldest() const { return oldest_; }

  /// "Zeno behaviour: N jumps within w time units (...), ending at t = ...; cycle a -[g]-> b ...",
  /// `what` naming the things counted ("jumps", "event instants").
  std::string message(const char* what, double t, const HybridArc& arc) const;

 private:
  std::vector<double> times_;
  double window_;
  std::size_t count_ = 0;
  double oldest_ = 0.0;
};

/// The shortest repeating pattern of the last `window` events of the arc, as
/// "a -[guard]-> b -[guard]-> a" ("(none)" without events).
std::string describe_cycle(const HybridArc& arc, std::size_t window);

}  // namespace hysim::detail
