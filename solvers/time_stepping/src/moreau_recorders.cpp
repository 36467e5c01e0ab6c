// The sinks of moreau.hpp that record a run: into a HybridArc, or streamed as CSV.
#include <fmt/format.h>

#include <ostream>

#include "hysim/core/errors.hpp"
#include "hysim/solvers/moreau.hpp"

namespace hysim {
namespace {

std::string change_label(const DiagonalMap& rho, int component, int from, int to) {
  const ScalarSetValuedMap& map = rho.component(component);
  if (rho.dimension() == 1) return fmt::format("{}->{}", map.region_name(from), map.region_name(to));
  return fmt::format("c{}:{}->{}", component, map.region_name(from), map.region_name(to));
}

void append_phase_name(const DiagonalMap& rho, const std::vector<int>& regions, std::string& out) {
  out.clear();
  for (int i = 0; i < rho.dimension(); ++i) {
    if (i > 0) out += ',';
    out += rho.component(i).region_name(regions[static_cast<std::size_t>(i)]);
  }
}

// The regions named by `name` ("slip+,stick"), or an empty vector if it is not a phase of rho.
std::vector<int> parse_phase_name(const DiagonalMap& rho, const std::string& name) {
  std::vector<int> regions;
  std::size_t start = 0;
  for (int i = 0; i < rho.dimension(); ++i) {
    const std::size_t end = (i + 1 < rho.dimension()) ? name.find(',', start) : name.size();
    if (end == std::string::npos) return {};
    const std::string token = name.substr(start, end - start);
    int found = -1;
    for (int r = 0; r < rho.component(i).region_count() && found < 0; ++r)
      if (rho.component(i).region_name(r) == token) found = r;
    if (found < 0) return {};
    regions.push_back(found);
    start = end + 1;
  }
  return start == name.size() + 1 ? regions : std::vector<int>{};
}

}  // namespace

ArcRecorder::ArcRecorder(HybridArc& arc, const DiagonalMap& rho, int state_dim, int every)
    : arc_(arc), rho_(rho), every_(every) {
  if (every < 0) throw ArgumentError(fmt::format("ArcRecorder: every must be >= 0 (0: events only), got {}", every));
  if (state_dim < 1) throw ArgumentError(fmt::format("ArcRecorder: state_dim must be >= 1, got {}", state_dim));
  auto modes_are_phases = [&] {
    for (const std::string& name : arc_.mode_names())
      if (parse_phase_name(rho_, name).empty()) return false;
    return true;
  };
  // An arc without samples is (re)started for this system; one with samples must be of this system.
  const bool unused = arc_.empty() && arc_.events().empty();
  if (unused && (arc_.state_dim() != state_dim || !modes_are_phases())) arc_.reset({}, state_dim);
  if (arc_.state_dim() != state_dim)
    throw ArgumentError(fmt::format("ArcRecorder: the arc holds states of dimension {}, the system has {}", arc_.state_dim(),
                                    state_dim));
  for (const std::string& name : arc_.mode_names()) {
    std::vector<int> regions = parse_phase_name(rho_, name);
    if (regions.empty())
      throw ArgumentError(fmt::format("ArcRecorder: the arc has a mode '{}' that is not a phase of {}", name, rho_.describe()));
    modes_.emplace(name, static_cast<ModeId>(mode_regions_.size()));
    mode_regions_.push_back(std::move(regions));
  }
  for (int i = 0; i < rho_.dimension(); ++i) max_regions_ = std::max(max_regions_, rho_.component(i).region_count());
  labels_.assign(static_cast<std::size_t>(rho_.dimension() * max_regions_ * max_regions_), 0);
}

void ArcRecorder::reserve(long steps, long events) {
  const std::size_t kept = every_ > 0 ? static_cast<std::size_t>(steps / every_) : 0;
  arc_.reserve(arc_.size() + kept + 2 * static_cast<std::size_t>(events) + 16, arc_.events().size() + static_cast<std::size_t>(events));
}

ModeId ArcRecorder::mode_of(const std::vector<int>& regions) {
  append_phase_name(rho_, regions, name_buffer_);
  if (auto it = modes_.find(name_buffer_); it != modes_.end()) return it->second;
  const ModeId id = arc_.add_mode(name_buffer_);
  modes_.emplace(name_buffer_, id);
  mode_regions_.push_back(regions);
  return id;
}

bool ArcRecorder::is_stick_mode(ModeId q) const {
  for (int r : mode_regions_.at(q))
    if (ScalarSetValuedMap::is_stick_region(r)) return true;
  return false;
}

void ArcRecorder::on_start(const MoreauState& state) {
  mode_ = mode_of(state.regions);
  steps_since_sample_ = 0;
  if (arc_.empty() || arc_.time(arc_.size() - 1) != state.t) arc_.add_sample(state.t, state.jump_index, mode_, state.x);
}

void ArcRecorder::on_step(const MoreauState& state, bool last) {
  ++steps_since_sample_;
  const bool due = every_ > 0 && steps_since_sample_ >= every_;
  if (!due && !last) return;
  steps_since_sample_ = 0;
  const std::size_t n = arc_.size();
  if (n > 0 && arc_.time(n - 1) == state.t && arc_.jump_index(n - 1) == state.jump_index) return;  // already there
  arc_.add_sample(state.t, state.jump_index, mode_, state.x);
}

void ArcRecorder::on_phase_change(const MoreauPhaseChange& change, const MoreauState& state) {
  const ModeId from = mode_;
  const ModeId to = mode_of(state.regions);
  const auto key = static_cast<std::size_t>((change.component * max_regions_ + change.from) * max_regions_ + change.to);
  if (labels_[key] == 0) labels_[key] = arc_.add_label(change_label(rho_, change.component, change.from, change.to)) + 1;
  const std::size_t n = arc_.size();
  if (n == 0 || arc_.time(n - 1) != change.t || arc_.jump_index(n - 1) != change.jump_index)
    arc_.add_sample(change.t, change.jump_index, from, change.x);
  arc_.add_event(change.t, change.jump_index, from, to, labels_[key] - 1, change.x, change.x);
  arc_.add_sample(change.t, change.jump_index + 1, to, change.x);
  mode_ = to;
}

CsvStreamRecorder::CsvStreamRecorder(std::ostream* samples, std::ostream* events, const DiagonalMap& rho, int state_dim,
                                     int every)
    : samples_(samples), events_(events), rho_(rho), state_dim_(state_dim), every_(every) {
  if (every < 0) throw ArgumentError(fmt::format("CsvStreamRecorder: every must be >= 0 (0: ends and events only), got {}", every));
  if (state_dim < 1) throw ArgumentError(fmt::format("CsvStreamRecorder: state_dim must be >= 1, got {}", state_dim));
}

void CsvStreamRecorder::write_row(std::ostream& out, double t, int j, const MoreauState& state, ConstVectorRef x) {
  append_phase_name(rho_, state.regions, name_);
  row_.clear();
  fmt::format_to(std::back_inserter(row_), "{},{},{}", t, j, name_);
  for (Eigen::Index k = 0; k < x.size(); ++k) fmt::format_to(std::back_inserter(row_), ",{}", x[k]);
  row_.push_back('\n');
  out.write(row_.data(), static_cast<std::streamsize>(row_.size()));
}

void CsvStreamRecorder::on_start(const MoreauState& state) {
  if (!header_written_) {
    header_written_ = true;
    if (samples_) {
      *samples_ << "t,j,mode";
      for (int k = 0; k < state_dim_; ++k) *samples_ << ",x" << k;
      *samples_ << '\n';
      write_row(*samples_, state.t, state.jump_index, state, state.x);
    }
    if (events_ && events_ != samples_) {
      *events_ << "t,j,label";
      for (int k = 0; k < state_dim_; ++k) *events_ << ",x" << k;
      *events_ << '\n';
    }
  }
  steps_since_sample_ = 0;
}

void CsvStreamRecorder::on_step(const MoreauState& state, bool last) {
  ++steps_since_sample_;
  if (!samples_ || !((every_ > 0 && steps_since_sample_ >= every_) || last)) return;
  steps_since_sample_ = 0;
  write_row(*samples_, state.t, state.jump_index, state, state.x);
}

void CsvStreamRecorder::on_phase_change(const MoreauPhaseChange& change, const MoreauState&) {
  if (!events_) return;
  const ScalarSetValuedMap& map = rho_.component(change.component);
  row_.clear();
  if (rho_.dimension() == 1)
    fmt::format_to(std::back_inserter(row_), "{},{},{}->{}", change.t, change.jump_index, map.region_name(change.from),
                   map.region_name(change.to));
  else
    fmt::format_to(std::back_inserter(row_), "{},{},c{}:{}->{}", change.t, change.jump_index, change.component,
                   map.region_name(change.from), map.region_name(change.to));
  for (Eigen::Index k = 0; k < change.x.size(); ++k) fmt::format_to(std::back_inserter(row_), ",{}", change.x[k]);
  row_.push_back('\n');
  events_->write(row_.data(), static_cast<std::streamsize>(row_.size()));
}

}  // namespace hysim
