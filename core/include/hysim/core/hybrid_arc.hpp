#pragma once
// A hybrid arc: the solution of a hybrid system on its hybrid time domain. It is a sequence of
// samples (t, j, q, x) - t the time, j the number of jumps so far, q the mode (or phase) and x the
// state - plus an event log with one record per jump. At a jump at time t the arc holds two
// samples with the same t: (t, j, q-, x-) and (t, j+1, q+, x+).
//
// Every solver, event-driven or time-stepping, writes this same type, so results of different
// paradigms can be compared sample by sample and event by event. For a time-stepping run the
// "modes" are the phases (e.g. slip+, stick, slip-) and the events are the phase changes.
//
// Storage is flat and grows geometrically; call reserve() with the expected sizes so that a
// solver's step loop does not allocate.
#include <iosfwd>
#include <string>
#include <string_view>
#include <vector>

#include "hysim/core/types.hpp"

namespace hysim {

/// One jump of a hybrid arc: when it happened, between which modes, and under which label.
struct EventRecord {
  double time = 0.0;   ///< t of the jump (both samples of the jump have it)
  int jump_index = 0;  ///< j before the jump; the state after it has j + 1
  ModeId from = 0;     ///< mode q- before the jump, an index into HybridArc::mode_names()
  ModeId to = 0;       ///< mode q+ after the jump (equal to `from` for a self-loop such as an impact)
  std::size_t label = 0;  ///< index into HybridArc::labels(): the guard (or phase change) name
};

/// The samples (t, j, q, x) and the event log of one run, written by every solver (see above).
class HybridArc {
 public:
  HybridArc() = default;
  /// An empty arc for a system with these mode names and state dimension.
  HybridArc(std::vector<std::string> mode_names, int state_dim);

  /// Clears samples and events; keeps capacity, mode names and labels.
  void clear();
  /// Makes this an empty arc for a system with these mode names and state dimension, keeping the
  /// capacity reserved so far: what a solver does with an arc made by HybridArc() and then
  /// reserve()d, so that the reservation is not lost when the solver gives it its dimension.
  void reset(std::vector<std::string> mode_names, int state_dim);
  /// Room for at least this many samples and events in all. Capacity grows to at least twice
  /// what it was, so repeated small reservations (a run resumed piece by piece) copy O(size) in all.
  void reserve(std::size_t samples, std::size_t events);

  /// Appends the sample (t, j, mode, x); x must have state_dim() entries (not checked: it is read as that many).
  void add_sample(double t, int j, ModeId mode, ConstVectorRef x);
  /// Records a jump and its two states. `label` is an index returned by add_label().
  void add_event(double t, int j, ModeId from, ModeId to, std::size_t label, ConstVectorRef x_minus,
                 ConstVectorRef x_plus);
  /// Registers a name for events (idempotent: the same name gives the same index).
  std::size_t add_label(std::string_view name);
  /// Registers a mode name after construction (idempotent) and returns its ModeId: for solvers
  /// whose modes are too many to list up front and are named when first visited (a Moreau run on
  /// a map with many components).
  ModeId add_mode(std::string_view name);

  /// The number of entries of every sample's state.
  int state_dim() const { return state_dim_; }
  /// The names of the modes (or phases), indexed by ModeId.
  const std::vector<std::string>& mode_names() const { return mode_names_; }
  /// The event names registered by add_label(), indexed by EventRecord::label.
  const std::vector<std::string>& labels() const { return labels_; }

  /// The number of samples.
  std::size_t size() const { return times_.size(); }
  /// True if the arc has no samples.
  bool empty() const { return times_.empty(); }
  /// Time t of sample i (no bounds check).
  double time(std::size_t i) const { return times_[i]; }
  /// Jump counter j of sample i (no bounds check).
  int jump_index(std::size_t i) const { return jumps_[i]; }
  /// Mode (or phase) q of sample i, an index into mode_names() (no bounds check).
  ModeId mode(std::size_t i) const { return modes_[i]; }
  /// The name of sample i's mode (mode_names()[mode(i)]).
  const std::string& mode_name(std::size_t i) const { return mode_names_.at(modes_.at(i)); }
  /// State x of sample i, a view into the arc's storage (no bounds check; invalidated when the arc grows).
  Eigen::Map<const Vector> state(std::size_t i) const;
  /// The index of the last sample at or before t (at a jump time: the sample after the jump).
  /// Throws ArgumentError for an empty arc, a non-finite t or t before the first sample.
  std::size_t sample_at(double t) const;

  /// The event log, one record per jump in the order recorded (time order).
  const std::vector<EventRecord>& events() const { return events_; }
  /// The state x- just before event `event` (no bounds check; a view invalidated when the arc grows).
  Eigen::Map<const Vector> state_before(std::size_t event) const;
  /// The state x+ just after event `event` (no bounds check; a view invalidated when the arc grows).
  Eigen::Map<const Vector> state_after(std::size_t event) const;
  /// The label (guard or phase change name) of event `event`; std::out_of_range for an unknown index.
  const std::string& event_label(std::size_t event) const { return labels_.at(events_.at(event).label); }
  /// The time of event `event`; std::out_of_range for an unknown index.
  double event_time(std::size_t event) const { return events_.at(event).time; }

  /// Samples as CSV: t,j,mode,x0,...,x{n-1}.
  void write_csv(std::ostream& out) const;
  /// Events as CSV: t,j,from,to,guard,x_minus_0..,x_plus_0..
  void write_events_csv(std::ostream& out) const;

 private:
  std::vector<std::string> mode_names_;
  std::vector<std::string> labels_;
  int state_dim_ = 0;
  std::vector<double> times_;
  std::vector<int> jumps_;
  std::vector<ModeId> modes_;
  std::vector<double> states_;
  std::vector<EventRecord> events_;
  std::vector<double> event_states_;  // x-, x+ per event
  std::size_t reserved_samples_ = 0, reserved_events_ = 0;  // the largest reserve() asked, for reset()
};

}  // namespace hysim
