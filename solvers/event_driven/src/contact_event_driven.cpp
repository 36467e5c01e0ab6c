// The per-contact event-driven solver: the options it carries out (and the ones it refuses), the
// region vectors and their names, the events at a root (stick, release, reversal, re-checks of
// the stuck contacts) and the step loop. The flow in one region vector is ContactModel
// (contact_model.hpp); the output grid, Zeno ring, stop and summary are the ones
// simulate_event_driven uses (output_grid.hpp, zeno_ring.hpp, run_summary.hpp).
#include "hysim/solvers/contact_event_driven.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <limits>
#include <string>
#include <unordered_map>
#include <utility>

#include "contact_model.hpp"
#include "crossing.hpp"
#include "cvode_integrator.hpp"
#include "hysim/core/errors.hpp"
#include "output_grid.hpp"
#include "run_summary.hpp"
#include "zeno_ring.hpp"

namespace hysim {
namespace detail {

// Refuses, naming the option and what to do, every option of EventDrivenOptions that the
// per-contact solver would otherwise not carry out. A default that means "nothing asked" passes.
void refuse_contact_options(const EventDrivenOptions& options) {
  const EventDrivenOptions defaults;
  std::string problems;
  auto refuse = [&](const std::string& text) {
    if (!problems.empty()) problems += '\n';
    problems += text;
  };
  if (options.interior_guard_checks.value_or(0) > 0)
    refuse(fmt::format("interior_guard_checks = {}: roots are compared at CVODE step ends only, so two crossings of one "
                       "root inside one step are not seen; leave interior_guard_checks unset (or 0) and bound options.max_step or "
                       "declare ContactState::input_time_scale",
                       *options.interior_guard_checks));
  if (options.event_time_tolerance > 0.0)
    refuse(fmt::format("event_time_tolerance = {}: CVODE locates the roots to its own tolerance (about 100 ulp of t); "
                       "leave event_time_tolerance at 0",
                       options.event_time_tolerance));
  if (options.guard_zero_band != defaults.guard_zero_band)
    refuse(fmt::format("guard_zero_band = {}: a root on zero at a restart is caught by the step-end consistency check "
                       "(1e-10 relative), not masked; leave guard_zero_band at its default {}",
                       options.guard_zero_band, defaults.guard_zero_band));
  if (options.invariant_tolerance != defaults.invariant_tolerance)
    refuse(fmt::format("invariant_tolerance = {}: a region vector has no invariant of its own (leaving it is a root); "
                       "leave invariant_tolerance at its default {}",
                       options.invariant_tolerance, defaults.invariant_tolerance));
  if (!problems.empty()) throw ArgumentError("ContactEventDriven does not carry out these options:\n" + problems);
}

}  // namespace detail

struct ContactEventDriven::Impl {
  Impl(const LureInclusion& inclusion_, EventDrivenOptions o)
      : model(inclusion_),
        inclusion(inclusion_),
        options(std::move(o)),
        zeno(options.zeno_events, options.zeno_window) {
    const int l = model.l;
    x = x_minus = x_plus = Vector::Zero(model.n);
    mode_key.assign(static_cast<std::size_t>(l), '\0');
    label_of.assign(static_cast<std::size_t>(l * model.max_regions * model.max_regions), -1);
  }

  detail::ContactModel model;
  LureInclusion inclusion;
  EventDrivenOptions options;
  detail::ZenoRing zeno;
  detail::OutputGrid outputs;
  std::unique_ptr<detail::CvodeIntegrator> cvode;
  Vector x, x_minus, x_plus;
  double max_step = 0.0;  // of the current run: options.max_step and the input's time scale

  // Names of region vectors and events: filled on first visits only.
  std::string mode_key;
  std::unordered_map<std::string, std::size_t> mode_index;
  std::vector<std::string> mode_names;
  std::vector<long> arc_modes;  // solver mode -> ModeId in the current arc, -1 not yet
  std::vector<long> label_of;   // (i, from, to) -> solver label, -1 not yet
  std::vector<std::string> label_names;
  std::vector<long> arc_labels;  // solver label -> label in the current arc, -1 not yet
  ContactRunStats stats;

  std::size_t mode_of_regions() {
    for (int i = 0; i < model.l; ++i)
      mode_key[static_cast<std::size_t>(i)] = static_cast<char>(model.regions[static_cast<std::size_t>(i)] + 1);
    auto it = mode_index.find(mode_key);
    if (it != mode_index.end()) return it->second;
    mode_names.push_back(inclusion.map.phase_name(model.regions));
    arc_modes.push_back(-1);
    ++stats.region_vectors_visited;
    return mode_index.emplace(mode_key, mode_names.size() - 1).first->second;
  }

  ModeId arc_mode(HybridArc& arc, std::size_t q) {
    if (arc_modes[q] < 0) arc_modes[q] = static_cast<long>(arc.add_mode(mode_names[q]));
    return static_cast<ModeId>(arc_modes[q]);
  }

  std::size_t arc_label(HybridArc& arc, int i, int from, int to) {
    const auto regions = static_cast<std::size_t>(model.max_regions);
    const auto slot = (static_cast<std::size_t>(i) * regions + static_cast<std::size_t>(from)) * regions + static_cast<std::size_t>(to);
    if (label_of[slot] < 0) {
      const ScalarSetValuedMap& c = *model.contacts[static_cast<std::size_t>(i)].map;
      const std::string change = c.region_name(from) + "->" + c.region_name(to);
      label_names.push_back(model.l == 1 ? change : fmt::format("c{}:{}", i, change));
      arc_labels.push_back(-1);
      label_of[slot] = static_cast<long>(label_names.size() - 1);
    }
    const auto label = static_cast<std::size_t>(label_of[slot]);
    if (arc_labels[label] < 0) arc_labels[label] = static_cast<long>(arc.add_label(label_names[label]));
    return static_cast<std::size_t>(arc_labels[label]);
  }

  // ---- events --------------------------------------------------------------------------------

  struct Run {
    HybridArc& arc;
    double t = 0.0;
    int j = 0;
    std::size_t mode = 0;
    long jumps = 0;
  };

  // Contact i goes to region `to`; xm -> xp (the state after) is logged as one event.
  void change_region(Run& run, int i, int to, ConstVectorRef xm, ConstVectorRef xp) {
    const int from = model.regions[static_cast<std::size_t>(i)];
    model.regions[static_cast<std::size_t>(i)] = to;
    model.refresh_stuck();
    const std::size_t q_to = mode_of_regions();
    const ModeId a_from = arc_mode(run.arc, run.mode), a_to = arc_mode(run.arc, q_to);
    const std::size_t label = arc_label(run.arc, i, from, to);
    run.arc.add_sample(run.t, run.j, a_from, xm);
    run.arc.add_event(run.t, run.j, a_from, a_to, label, xm, xp);
    ++run.j;
    ++run.jumps;
    run.mode = q_to;
    run.arc.add_sample(run.t, run.j, a_to, xp);
  }

  // Releases stuck contacts whose multiplier lies outside their set value, one at a time, until
  // none does: the initial-phase rule (ScalarSetValuedMap::phase_region) for the multipliers
  // that hold the stuck set together. False if that does not settle (then the run stops as zeno).
  bool settle(Run* run, double t) {
    for (int round = 0; round < 2 * model.l + 2; ++round) {
      model.evaluate(t, x);
      int culprit = -1, to = 0;
      for (int i : model.stuck) {
        const int r = model.regions[static_cast<std::size_t>(i)];
        to = model.contacts[static_cast<std::size_t>(i)].map->phase_region(r, model.lambda[i]);
        if (to == r) continue;
        culprit = i;
        break;
      }
      if (culprit < 0) return true;
      if (run) {
        change_region(*run, culprit, to, x, x);
      } else {
        model.regions[static_cast<std::size_t>(culprit)] = to;
        model.refresh_stuck();
      }
    }
    return false;
  }

  // The contacts whose roots are flagged at (t, x) change region, in index order.
  void handle_roots(Run& run, const std::vector<int>& flags) {
    for (int i = 0; i < model.l; ++i) {
      const bool low = flags[static_cast<std::size_t>(2 * i)] != 0, high = flags[static_cast<std::size_t>(2 * i + 1)] != 0;
      if (!low && !high) continue;
      const detail::Contact& c = model.contacts[static_cast<std::size_t>(i)];
      const int r = model.regions[static_cast<std::size_t>(i)];
      model.evaluate(run.t, x);
      if (detail::region_is_stuck(r)) {
        const auto p = static_cast<std::size_t>((r - 1) / 2);
        // An earlier contact's change at this instant may have brought lambda_i back inside.
        if (high && model.lambda[i] >= c.hi[p]) change_region(run, i, r + 1, x, x);
        else if (low && model.lambda[i] <= c.lo[p]) change_region(run, i, r - 1, x, x);
        continue;
      }
      const int q = low ? r - 1 : r + 1;  // the point reached
      const bool from_above = low;
      const double s = model.point_of(i, q);
      const auto p = static_cast<std::size_t>((q - 1) / 2);
      x_minus = x;
      x_plus = x;
      for (auto [row, g] : c.g_col) x_plus[row] -= g * ((model.v[i] - s) / model.HG(i, i));
      model.regions[static_cast<std::size_t>(i)] = q;  // tentatively stuck, to get the multiplier that holds it
      model.refresh_stuck();
      model.evaluate(run.t, x_plus);
      const bool sticks = from_above ? model.lambda[i] >= c.lo[p] : model.lambda[i] <= c.hi[p];
      model.regions[static_cast<std::size_t>(i)] = r;
      model.refresh_stuck();
      if (sticks) {
        x = x_plus;
        change_region(run, i, q, x_minus, x);
      } else {
        change_region(run, i, from_above ? q - 1 : q + 1, x_minus, x);  // passes through the point
      }
    }
  }

  // ---- a run ---------------------------------------------------------------------------------

  void restart_cvode(double t) { cvode->restart(t, x, model.directions.data(), true, options.t_end, max_step); }

  // d(D u)/dt is not in the stuck multipliers (see Limits in the header).
  void check_input(const InputSignal& input, const char* who) const {
    if (model.has_D && !is_constant_input(input))
      throw ArgumentError(fmt::format(
          "{}: the system has a feedthrough D != 0 in v = H x + D u; a stuck contact would miss d(D u)/dt under a "
          "time-varying input: give a constant input (constant_input(u)) or move u into the state",
          who));
  }

  void check_state(const ContactState& s) const {
    const int n = model.n, l = model.l;
    if (s.x.size() != n)
      throw ArgumentError(fmt::format("contact event-driven run: the state has {} entries, the system has n = {}", s.x.size(), n));
    if (!s.x.allFinite() || !std::isfinite(s.t)) throw ArgumentError("contact event-driven run: x0 or t0 is not finite");
    check_input_time_scale(s.input_time_scale, "contact event-driven run");
    check_input(s.input, "contact event-driven run");
    if (static_cast<int>(s.regions.size()) != l)
      throw ArgumentError(fmt::format("contact event-driven run: the state has {} regions, the map has l = {} components",
                                      s.regions.size(), l));
    for (int i = 0; i < l; ++i) {
      const int r = s.regions[static_cast<std::size_t>(i)];
      const int count = model.contacts[static_cast<std::size_t>(i)].region_count;
      if (r < 0 || r >= count)
        throw ArgumentError(fmt::format("contact event-driven run: region {} of contact {} is out of range [0, {})", r, i, count));
    }
  }

  // The step loop, from a consistent region vector at r.t with CVODE restarted there.
  void steps(Run& r, EventDrivenSummary& summary, detail::RunStop& stop) {
    detail::ProgressReporter progress(options);
    const double t_end = options.t_end;
    long steps_taken = 0;
    while (r.t < t_end - detail::end_tolerance(t_end)) {
      if (steps_taken >= options.max_steps) {
        stop.stop(Termination::solver_failure, fmt::format("max_steps = {} CVODE steps reached", options.max_steps));
        return;
      }
      double t_new = r.t;
      const auto outcome = cvode->step(t_end, t_new);
      ++steps_taken;
      if (model.callback_error) {
        x = cvode->state();
        stop.stop(Termination::solver_failure, "a model function threw");
        return;
      }
      if (outcome == detail::CvodeIntegrator::StepOutcome::failed) {
        stop.stop(Termination::solver_failure, cvode->failure());
        return;
      }
      if (!cvode->state().allFinite()) {
        x = cvode->state();
        r.t = t_new;
        stop.stop(Termination::non_finite_state, fmt::format("the state is not finite at t = {}", r.t));
        return;
      }
      x = cvode->state();
      const bool root = outcome == detail::CvodeIntegrator::StepOutcome::root_found;
      const bool missed = !root && model.find_missed_crossings(t_new, x);
      // Grid times in the step; at an event time the event's own samples stand for the output.
      const ModeId q = arc_mode(r.arc, r.mode);
      const bool written = outputs.write(r.t, t_new, root || missed, [&](double t, bool at_end) {
        if (at_end) {
          r.arc.add_sample(t, r.j, q, x);
          return true;
        }
        if (!detail::interpolate_or_stop(*cvode, t, x_plus, stop)) return false;
        r.arc.add_sample(t, r.j, q, x_plus);
        return true;
      });
      if (!written) return;
      r.t = t_new;
      progress.step(r.t, r.jumps, steps_taken);
      if (!root && !missed) {
        if (options.record_every_step) r.arc.add_sample(r.t, r.j, q, x);
        continue;
      }
      if (missed) ++summary.interior_crossings;
      handle_roots(r, root ? cvode->roots_found() : model.missed_flags);
      if (!settle(&r, r.t)) {
        ++summary.zeno_stops;
        stop.stop(Termination::zeno, fmt::format("the stuck contacts do not settle at t = {:.17g} within {} rounds",
                                                 r.t, 2 * model.l + 2));
        return;
      }
      if (zeno.record(r.t)) {
        ++summary.zeno_stops;
        stop.stop(Termination::zeno, zeno.message("event instants", r.t, r.arc));
        return;
      }
      if (r.jumps >= options.max_jumps) {
        stop.stop(Termination::jump_limit, fmt::format("max_jumps = {} reached at t = {}", options.max_jumps, r.t));
        return;
      }
      restart_cvode(r.t);
    }
    stop.reach_end(t_end);
  }

  EventDrivenSummary run(ContactState& state, HybridArc& arc) {
    const auto wall0 = std::chrono::steady_clock::now();
    check_state(state);
    if (options.t_end < state.t)
      throw ArgumentError(fmt::format("contact event-driven run: t_end = {} is before the state's time {}", options.t_end, state.t));
    if (arc.state_dim() != model.n) {
      if (!arc.empty()) throw ArgumentError("contact event-driven run: the arc holds samples of another system");
      arc.reset({}, model.n);
    }
    outputs.prepare("ContactEventDriven", state.t, options);
    std::fill(arc_modes.begin(), arc_modes.end(), -1);
    std::fill(arc_labels.begin(), arc_labels.end(), -1);
    zeno.clear();
    model.callback_error = nullptr;
    max_step = options.max_step;
    if (model.m > 0 && state.input_time_scale > 0.0)
      max_step = max_step > 0.0 ? std::min(max_step, state.input_time_scale) : state.input_time_scale;
    model.regions = state.regions;
    x = state.x;
    model.refresh_stuck();
    model.check_regions_match(state.t, x);

    EventDrivenSummary summary = detail::fresh_summary();
    summary.method_used = options.method;
    detail::RunStop stop(summary);
    Run r{arc, state.t, state.jump_index, mode_of_regions(), 0};
    arc.add_sample(r.t, r.j, arc_mode(arc, r.mode), x);
    detail::CvodeStats before;
    if (!settle(&r, r.t)) {
      ++summary.zeno_stops;
      stop.stop(Termination::zeno, "the stuck contacts do not settle at the start");
    } else {
      if (!cvode) cvode = std::make_unique<detail::CvodeIntegrator>(model.n, 2 * model.l, options, model, r.t, x);
      before = cvode->stats();
      if (options.max_jumps == 0 && r.jumps > 0) {
        stop.stop(Termination::jump_limit, "max_jumps reached");
      } else {
        restart_cvode(r.t);
        steps(r, summary, stop);
      }
    }
    if (cvode) detail::copy_cvode_stats(cvode->stats(), before, summary);
    summary.t_final = r.t;
    summary.jumps = r.jumps;
    detail::add_closing_sample(arc, r.t, r.j, arc_mode(arc, r.mode), x);
    state.t = r.t;
    state.x = x;
    state.regions = model.regions;
    state.jump_index = r.j;
    summary.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    if (model.callback_error) std::rethrow_exception(std::exchange(model.callback_error, nullptr));
    return summary;
  }
};

ContactEventDriven::ContactEventDriven(const LureInclusion& inclusion, EventDrivenOptions options) {
  inclusion.validate();
  if (const std::string problems = options.validate(); !problems.empty())
    throw ArgumentError("ContactEventDriven: invalid options:\n" + problems);
  detail::refuse_contact_options(options);
  impl_ = std::make_unique<Impl>(inclusion, std::move(options));
}

ContactEventDriven::~ContactEventDriven() = default;
ContactEventDriven::ContactEventDriven(ContactEventDriven&&) noexcept = default;
ContactEventDriven& ContactEventDriven::operator=(ContactEventDriven&&) noexcept = default;

ContactState ContactEventDriven::make_state(const Vector& x0, double t0, InputSignal input, double input_time_scale) const {
  Impl& d = *impl_;
  detail::ContactModel& model = d.model;
  check_input_time_scale(input_time_scale, "ContactEventDriven::make_state");
  d.check_input(input, "ContactEventDriven::make_state");
  ContactState s{.t = t0, .x = x0, .regions = std::vector<int>(static_cast<std::size_t>(model.l), 0), .jump_index = 0,
                 .input = std::move(input), .input_time_scale = input_time_scale};
  if (x0.size() != model.n)
    throw ArgumentError(fmt::format("ContactEventDriven::make_state: x0 has {} entries, the system has n = {}", x0.size(), model.n));
  if (!x0.allFinite() || !std::isfinite(t0)) throw ArgumentError("ContactEventDriven::make_state: x0 or t0 is not finite");
  const detail::ContactModel::InputScope scope(model, &s.input);
  model.eval_input(t0);
  for (int i = 0; i < model.l; ++i)
    s.regions[static_cast<std::size_t>(i)] = model.contacts[static_cast<std::size_t>(i)].map->region(model.velocity(i, x0));
  model.regions = s.regions;
  d.x = x0;
  model.refresh_stuck();
  if (!d.settle(nullptr, t0))
    throw ModelError("ContactEventDriven::make_state: the stuck contacts at x0 do not settle into a consistent phase");
  s.regions = model.regions;
  return s;
}

EventDrivenSummary ContactEventDriven::run(ContactState& state, HybridArc& arc) {
  const detail::ContactModel::InputScope scope(impl_->model, &state.input);
  return impl_->run(state, arc);
}

const ContactRunStats& ContactEventDriven::stats() const {
  impl_->stats.stuck_set_factorizations = impl_->model.factorizations;
  return impl_->stats;
}
const EventDrivenOptions& ContactEventDriven::options() const { return impl_->options; }
const LureInclusion& ContactEventDriven::inclusion() const { return impl_->inclusion; }

EventDrivenSummary simulate_contacts_event_driven(const LureInclusion& inclusion, ContactState& state,
                                                  const EventDrivenOptions& options, HybridArc& arc) {
  ContactEventDriven solver(inclusion, options);
  return solver.run(state, arc);
}

}  // namespace hysim
