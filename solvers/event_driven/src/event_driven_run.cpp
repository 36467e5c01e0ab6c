// The step loop of one event-driven run (see event_driven_run.hpp and the pseudocode in
// hysim/solvers/event_driven.hpp).
#include "event_driven_run.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <limits>

namespace hysim::detail {

EventDrivenRun::EventDrivenRun(const HybridAutomaton& automaton, Context& ctx, const EventDrivenOptions& options,
                               HybridArc& arc, EventDrivenSummary& summary)
    : ha_(automaton),
      ctx_(ctx),
      opt_(options),
      arc_(arc),
      summary_(summary),
      n_(automaton.state_dim()),
      table_(automaton),
      stop_(summary),
      calls_(automaton, table_, ctx),
      clocks_(automaton, table_),
      flow_start_(automaton, table_),
      scan_(options, table_, calls_, flow_start_, stop_, automaton.state_dim()),
      invariants_(automaton, options.invariant_tolerance),
      zeno_(options.zeno_events, options.zeno_window),
      progress_(options),
      next_timed_(std::numeric_limits<double>::infinity()) {
  x_ = ctx.state();
  x_minus_ = Vector::Zero(n_);
  x_plus_ = Vector::Zero(n_);
  x_flow_start_ = Vector::Zero(n_);
  crossings_.reserve(static_cast<std::size_t>(table_.root_count()) + ha_.transition_count());
}

EventDrivenRun::~EventDrivenRun() = default;

void EventDrivenRun::start() {
  outputs_.prepare("simulate_event_driven", ctx_.time(), opt_);
  arc_.reserve(arc_.size() + outputs_.size() + 64, arc_.events().size() + 64);
  integrator_ = std::make_unique<CvodeIntegrator>(n_, table_.root_count(), opt_, *this, ctx_.time(), ctx_.state());
  scan_.attach(*integrator_);
  synchronise_with_context();
}

inline void EventDrivenRun::store_context() {
  ctx_.set_time(time_);
  ctx_.set_mode(mode_);
  ctx_.set_jump_index(jump_index_);
  ctx_.set_state(x_);  // always finite: non-finite states are caught before they are committed
}

void EventDrivenRun::advance_to(double target) {
  const auto wall_start = std::chrono::steady_clock::now();
  if (context_changed_) synchronise_with_context();
  try {
    advance(target);
  } catch (...) {
    store_context();
    throw;
  }
  if (calls_.has_exception()) {
    store_context();
    std::rethrow_exception(calls_.take_exception());
  }
  if (!stop_.stopped()) {
    summary_.termination = Termination::reached_end_time;
    summary_.message.assign("reached the requested time (t_final)");  // reuses its room: no allocation per call
  }
  add_closing_sample(arc_, time_, jump_index_, mode_, x_);
  store_context();
  copy_cvode_stats(integrator_->stats(), CvodeStats{}, summary_);
  summary_.method_used = opt_.method;
  summary_.t_final = time_;
  summary_.wall_time_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
}

// CVODE evaluates the guards at every step end; the step scan reuses these values there. A masked
// component is reported as exactly 0, which CVODE treats as inactive.
int EventDrivenRun::roots(double t, ConstVectorRef x, VectorRef g) {
  if (!calls_.guards(mode_, t, x, g)) return -1;
  const auto count = static_cast<Eigen::Index>(table_.components(mode_).size());
  scan_.remember_roots(t, x, g, count);
  for (Eigen::Index i = 0; i < count; ++i)
    if (flow_start_.masked(static_cast<std::size_t>(i))) g[i] = 0.0;
  for (Eigen::Index i = count; i < g.size(); ++i) g[i] = 1.0;  // unused slots
  return 0;
}

// Output samples in (ta, tb] from the dense output; at a jump time the jump's own samples stand
// for the output, so `exclusive_end` skips tb itself. CVODE's step end is used as it is.
inline void EventDrivenRun::write_outputs(double ta, double tb, bool exclusive_end) {
  outputs_.write(ta, tb, exclusive_end, [&](double t, bool) {
    if (t == step_end_) {
      x_plus_ = integrator_->state();
    } else if (!interpolate_or_stop(*integrator_, t, x_plus_, stop_)) {
      return false;
    }
    arc_.add_sample(t, jump_index_, mode_, x_plus_);
    return true;
  });
}

// (Re)starts from the context: at set-up, and after the user changed it between calls.
void EventDrivenRun::synchronise_with_context() {
  context_changed_ = false;
  stop_.resume();
  mode_ = ctx_.mode();
  time_ = ctx_.time();
  jump_index_ = ctx_.jump_index();
  x_ = ctx_.state();
  calls_.detect_constant_input();
  crossings_.clear();
  flow_start_.clear_pending();
  step_end_ = time_;
  next_timed_ = std::numeric_limits<double>::infinity();
  clocks_.reset();
  outputs_.seek_after(time_);
  add_closing_sample(arc_, time_, jump_index_, mode_, x_);
  if (opt_.t_end > time_) {
    check_invariant();  // a run never starts outside its mode's invariant (on the wrong dynamics)
    if (!stop_.stopped()) begin_flow();
  }
}

// The step loop. CVODE's last step [t_a, step_end_] may reach past `target`: then the state at
// target comes from the dense output and the rest of the step (and a crossing found in it) is
// used by the next call, so a run cut into pieces takes the same steps as one run.
void EventDrivenRun::advance(double target) {
  while (!stop_.stopped()) {
    if (!crossings_.empty()) {  // located in the last step, or enabled at the start of the flow
      const double t_cross = crossings_.front().time;
      if (t_cross > target) {
        stop_inside_step(target);
        return;
      }
      write_outputs(time_, t_cross, true);
      if (stop_.stopped()) break;
      jump();
      continue;
    }
    if (step_end_ > time_) {  // the rest of a step taken already
      if (step_end_ > target) {
        stop_inside_step(target);
        return;
      }
      write_outputs(time_, step_end_, false);
      if (stop_.stopped()) break;
      time_ = step_end_;
      x_ = integrator_->state();
      if (opt_.record_every_step) arc_.add_sample(time_, jump_index_, mode_, x_);
      check_invariant();
      progress_.step(time_, summary_.jumps, steps_);
      continue;
    }
    if (next_timed_ <= time_) {  // CVODE stopped at a time-triggered instance
      clocks_.add_due(mode_, time_, crossings_, stop_);
      if (stop_.stopped()) break;
      if (!crossings_.empty()) {
        add_guards_reaching_zero(time_);
        continue;
      }
    }
    if (time_ >= target - end_tolerance(target)) {
      if (target >= opt_.t_end) stop_.reach_end(opt_.t_end);
      return;
    }
    if (steps_ >= opt_.max_steps) {
      stop_.stop(Termination::solver_failure,
                 fmt::format("stopped after max_steps = {} CVODE steps at t = {:.17g} (options.max_steps)",
                             opt_.max_steps, time_));
      break;
    }
    const double t_before = time_;
    double t_after = time_;
    const auto outcome = integrator_->step(stop_time_, t_after);
    ++steps_;
    ++steps_in_flow_;
    if (outcome == CvodeIntegrator::StepOutcome::failed) {
      calls_.stop_for_integrator_failure(stop_, integrator_->failure());
      break;
    }
    scan_.scan(flow(), t_before, t_after, outcome == CvodeIntegrator::StepOutcome::root_found, crossings_);
    if (stop_.stopped()) break;
    if (!crossings_.empty() && next_timed_ <= t_after &&
        crossings_.front().time >= next_timed_ - 2.0 * scan_.tolerance(next_timed_)) {
      clocks_.add_due(mode_, next_timed_, crossings_, stop_);  // a state event at the time-triggered instance: simultaneous
      for (auto& c : crossings_) c.time = next_timed_;
      if (stop_.stopped()) break;
    }
    if (crossings_.empty() && !integrator_->state().allFinite()) {  // the context keeps the last finite state
      stop_.stop(Termination::non_finite_state, fmt::format("the state became {} at t = {:.17g} in mode '{}'",
                                                            describe_non_finite(integrator_->state()), t_after,
                                                            ha_.mode(mode_).name));
      break;
    }
    step_end_ = t_after;
  }
}

// Ends a call at `target` inside the last step: the state there is CVODE's dense output.
void EventDrivenRun::stop_inside_step(double target) {
  if (target <= time_) return;
  write_outputs(time_, target, false);
  if (stop_.stopped()) return;
  if (!interpolate_or_stop(*integrator_, target, x_plus_, stop_)) return;
  time_ = target;
  x_ = x_plus_;
}

// At a time-triggered instance t (a step end): a rising / falling guard component within
// guard_zero_band of zero but not yet past it is a state event at t within rounding, so it
// takes part in the priority rule now rather than firing a few ulp after the instance.
void EventDrivenRun::add_guards_reaching_zero(double t) {
  const auto& layout = table_.components(mode_);
  const Vector& g_end = scan_.last_values();  // the values at the step end t
  for (std::size_t i = 0; i < layout.size(); ++i) {
    const double g = g_end[static_cast<Eigen::Index>(i)];
    const int side = root_direction(layout[i].direction);
    if (flow_start_.masked(i) || side == 0 || std::abs(g) > opt_.guard_zero_band || sign_of(g) == side) continue;
    crossings_.push_back({static_cast<int>(i), t, side, false, layout[i].rank, layout[i].transition});
  }
}

// Start of a flow (t0, or right after a jump): decide for every guard component on zero
// whether it masks or is pending, then restart CVODE.
void EventDrivenRun::begin_flow() {
  flow_start_time_ = time_;
  scan_.begin_flow();
  x_flow_start_ = x_;
  step_end_ = time_;
  crossings_.clear();
  sampling_interval_ = table_.sampling_interval(mode_, ctx_.input_time_scale());
  next_timed_ = clocks_.next_due(mode_, time_, stop_);
  if (stop_.stopped()) return;
  Vector& g = scan_.last_values();
  if (!calls_.guards(mode_, time_, x_, g)) {
    calls_.stop_for_failure(stop_);
    return;
  }
  if (sampling_interval_ == 0.0 && !table_.components(mode_).empty())
    flow_start_.probe_time_dependence(mode_, time_, x_flow_start_, g, calls_, scan_.work(), summary_.warnings);
  flow_start_.begin(mode_, time_, g, opt_.guard_zero_band, crossings_);
  if (next_timed_ <= time_) clocks_.add_due(mode_, time_, crossings_, stop_);
  if (stop_.stopped()) return;
  if (!crossings_.empty()) {
    scan_.keep_simultaneous(crossings_, flow_start_time_);
    return;
  }
  stop_time_ = std::min(opt_.t_end, next_timed_);
  double max_step = opt_.max_step;
  if (sampling_interval_ > 0.0) max_step = max_step > 0.0 ? std::min(max_step, sampling_interval_) : sampling_interval_;
  try {
    integrator_->restart(time_, x_, table_.directions(mode_), static_cast<bool>(ha_.mode(mode_).jacobian), stop_time_,
                         max_step);
  } catch (const std::exception& e) {
    stop_.stop(Termination::solver_failure, fmt::format("restarting CVODE at t = {:.17g} failed: {}", time_, e.what()));
    return;
  }
  steps_in_flow_ = 0;
  if (!ha_.mode(mode_).jacobian) summary_.jacobian_used = false;
}

// Fires the highest-priority transition among crossings_ (rank: the order of transitions_from).
void EventDrivenRun::jump() {
  const Crossing fired = winner(crossings_);
  const Transition& tr = ha_.transition(fired.transition);
  const double t_event = fired.time;

  if (t_event == flow_start_time_) {
    x_minus_ = x_flow_start_;
  } else if (!interpolate_or_stop(*integrator_, t_event, x_minus_, stop_)) {
    return;
  }
  if (summary_.jumps >= opt_.max_jumps) {  // max_jumps = 0: the run ends at the first crossing
    time_ = t_event;
    x_ = x_minus_;
    stop_.stop(Termination::jump_limit, fmt::format("reached max_jumps = {} at t = {:.17g} (transition '{}' not taken)",
                                                    opt_.max_jumps, time_, tr.name));
    return;
  }
  flow_start_.leave_pending(mode_, crossings_, fired.transition);
  crossings_.clear();
  if (fired.component < 0) clocks_.fired(fired.transition, fired.instance);

  try {
    if (tr.reset) {
      calls_.input_at(t_event, calls_.guard_input());
      tr.reset(t_event, x_minus_, calls_.guard_input(), x_plus_);
    } else {
      x_plus_ = x_minus_;
    }
  } catch (...) {
    calls_.record_exception();
    stop_.stop(Termination::solver_failure, fmt::format("the reset of transition '{}' threw at t = {:.17g}", tr.name, t_event));
    return;
  }
  const ModeId target = ha_.transition_target(fired.transition);
  if (!x_plus_.allFinite()) {  // nothing is committed: the context keeps x- in the source mode
    time_ = t_event;
    x_ = x_minus_;
    arc_.add_sample(t_event, jump_index_, mode_, x_minus_);
    stop_.stop(Termination::non_finite_state,
               fmt::format("the reset of transition '{}' ({} -> {}) returned {} at t = {:.17g}", tr.name,
                           ha_.mode(mode_).name, ha_.mode(target).name, describe_non_finite(x_plus_), t_event));
    return;
  }
  arc_.add_sample(t_event, jump_index_, mode_, x_minus_);
  arc_.add_event(t_event, jump_index_, mode_, target, arc_.add_label(tr.name), x_minus_, x_plus_);
  ++summary_.jumps;
  ++jump_index_;
  mode_ = target;
  time_ = t_event;
  x_ = x_plus_;
  arc_.add_sample(time_, jump_index_, mode_, x_);

  if (zeno_.record(time_)) {
    ++summary_.zeno_stops;
    stop_.stop(Termination::zeno, zeno_.message("jumps", time_, arc_));
    return;
  }
  if (summary_.jumps >= opt_.max_jumps) {
    stop_.stop(Termination::jump_limit,
               fmt::format("reached max_jumps = {} at t = {:.17g} (last transition '{}')", opt_.max_jumps, time_, tr.name));
    return;
  }
  if (time_ >= opt_.t_end - end_tolerance(opt_.t_end)) {  // CVODE cannot restart within rounding of its stop time
    stop_.stop(Termination::reached_end_time, fmt::format("reached t_end = {} with a jump at t_end", opt_.t_end));
    return;
  }
  begin_flow();
}


}  // namespace hysim::detail
