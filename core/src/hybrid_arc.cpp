#include "hysim/core/hybrid_arc.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <ostream>

#include "hysim/core/errors.hpp"

namespace hysim {
namespace {

// Shortest text that reads back to the same double.
std::string exact(double v) { return fmt::format("{}", v); }

}  // namespace

HybridArc::HybridArc(std::vector<std::string> mode_names, int state_dim)
    : mode_names_(std::move(mode_names)), state_dim_(state_dim) {
  if (state_dim < 1) throw ArgumentError(fmt::format("HybridArc: state_dim must be >= 1, got {}", state_dim));
}

void HybridArc::clear() {
  times_.clear();
  jumps_.clear();
  modes_.clear();
  states_.clear();
  events_.clear();
  event_states_.clear();
}

namespace {

// std::vector::reserve allocates exactly what is asked: a run resumed many times, each call
// reserving a little more, would copy the whole arc every time. Growing to at least twice the
// current capacity keeps the total copying linear in the arc's final size.
template <class T>
void reserve_geometric(std::vector<T>& v, std::size_t wanted) {
  if (wanted <= v.capacity()) return;
  v.reserve(std::max(wanted, 2 * v.capacity()));
}

}  // namespace

void HybridArc::reset(std::vector<std::string> mode_names, int state_dim) {
  if (state_dim < 1) throw ArgumentError(fmt::format("HybridArc::reset: state_dim must be >= 1, got {}", state_dim));
  clear();
  mode_names_ = std::move(mode_names);
  labels_.clear();
  state_dim_ = state_dim;
  reserve(reserved_samples_, reserved_events_);
}

void HybridArc::reserve(std::size_t samples, std::size_t events) {
  reserved_samples_ = std::max(reserved_samples_, samples);
  reserved_events_ = std::max(reserved_events_, events);
  const auto n = static_cast<std::size_t>(state_dim_);
  reserve_geometric(times_, samples);
  reserve_geometric(jumps_, samples);
  reserve_geometric(modes_, samples);
  reserve_geometric(states_, samples * n);
  reserve_geometric(events_, events);
  reserve_geometric(event_states_, events * 2 * n);
}

void HybridArc::add_sample(double t, int j, ModeId mode, ConstVectorRef x) {
  times_.push_back(t);
  jumps_.push_back(j);
  modes_.push_back(mode);
  states_.insert(states_.end(), x.data(), x.data() + state_dim_);
}

void HybridArc::add_event(double t, int j, ModeId from, ModeId to, std::size_t label, ConstVectorRef x_minus,
                          ConstVectorRef x_plus) {
  events_.push_back(EventRecord{t, j, from, to, label});
  event_states_.insert(event_states_.end(), x_minus.data(), x_minus.data() + state_dim_);
  event_states_.insert(event_states_.end(), x_plus.data(), x_plus.data() + state_dim_);
}

std::size_t HybridArc::add_label(std::string_view name) {
  auto it = std::find(labels_.begin(), labels_.end(), name);
  if (it != labels_.end()) return static_cast<std::size_t>(it - labels_.begin());
  labels_.emplace_back(name);
  return labels_.size() - 1;
}

ModeId HybridArc::add_mode(std::string_view name) {
  auto it = std::find(mode_names_.begin(), mode_names_.end(), name);
  if (it != mode_names_.end()) return static_cast<ModeId>(it - mode_names_.begin());
  mode_names_.emplace_back(name);
  return mode_names_.size() - 1;
}

std::size_t HybridArc::sample_at(double t) const {
  if (times_.empty()) throw ArgumentError("HybridArc::sample_at: the arc has no samples");
  if (!std::isfinite(t)) throw ArgumentError(fmt::format("HybridArc::sample_at: t = {} is not finite", t));
  if (t < times_.front())
    throw ArgumentError(fmt::format("HybridArc::sample_at: t = {} is before the first sample (t = {})", t, times_.front()));
  // Times are non-decreasing: the first sample after t, minus one.
  return static_cast<std::size_t>(std::upper_bound(times_.begin(), times_.end(), t) - times_.begin()) - 1;
}

Eigen::Map<const Vector> HybridArc::state(std::size_t i) const {
  return Eigen::Map<const Vector>(states_.data() + i * static_cast<std::size_t>(state_dim_), state_dim_);
}

Eigen::Map<const Vector> HybridArc::state_before(std::size_t event) const {
  return Eigen::Map<const Vector>(event_states_.data() + event * 2 * static_cast<std::size_t>(state_dim_), state_dim_);
}

Eigen::Map<const Vector> HybridArc::state_after(std::size_t event) const {
  return Eigen::Map<const Vector>(event_states_.data() + (event * 2 + 1) * static_cast<std::size_t>(state_dim_),
                                  state_dim_);
}

void HybridArc::write_csv(std::ostream& out) const {
  out << "t,j,mode";
  for (int k = 0; k < state_dim_; ++k) out << ",x" << k;
  out << '\n';
  for (std::size_t i = 0; i < size(); ++i) {
    out << exact(times_[i]) << ',' << jumps_[i] << ',' << mode_names_.at(modes_[i]);
    const auto x = state(i);
    for (int k = 0; k < state_dim_; ++k) out << ',' << exact(x[k]);
    out << '\n';
  }
}

void HybridArc::write_events_csv(std::ostream& out) const {
  out << "t,j,from,to,guard";
  for (int k = 0; k < state_dim_; ++k) out << ",x_minus" << k;
  for (int k = 0; k < state_dim_; ++k) out << ",x_plus" << k;
  out << '\n';
  for (std::size_t e = 0; e < events_.size(); ++e) {
    const EventRecord& ev = events_[e];
    out << exact(ev.time) << ',' << ev.jump_index << ',' << mode_names_.at(ev.from) << ',' << mode_names_.at(ev.to) << ','
        << labels_.at(ev.label);
    const auto xm = state_before(e);
    const auto xp = state_after(e);
    for (int k = 0; k < state_dim_; ++k) out << ',' << exact(xm[k]);
    for (int k = 0; k < state_dim_; ++k) out << ',' << exact(xp[k]);
    out << '\n';
  }
}

}  // namespace hysim
