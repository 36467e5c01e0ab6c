#include "hysim/solvers/event_driven.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <iterator>
#include <limits>

#include "cvode_integrator.hpp"
#include "hysim/core/constant_input.hpp"
#include "hysim/core/errors.hpp"

namespace hysim {
namespace {

using detail::CvodeIntegrator;

// Where one root function of a mode comes from.
struct GuardComponent {
  TransitionId transition;
  int index_in_guard;  // component of that transition's guard vector
  int offset;          // first root index of that transition in the mode
  CrossingDirection direction;
  int rank;            // position in transitions_from(mode): priority order
};

// A time-triggered transition leaving a mode.
struct TimedTransition {
  TransitionId transition;
  int rank;
};

// A guard component that starts a flow on (or within guard_zero_band of) zero. It is hidden from
// CVODE (reported as exactly 0, which CVODE treats as inactive) until the flow shows on which side
// it moves: to its firing side (the transition is enabled at the start of the flow), or away.
struct Mask {
  bool active = false;
  int firing_side = 0;  // +1 / -1: fire if g moves to this side; 0: never fires from the mask
};

// A crossing found in a step, already located in time.
// A due time-triggered instance is a Crossing too (component -1), so that one rule (rank)
// decides between it and simultaneous state events.
struct Crossing {
  int component = -1;  // layout index of the guard component; -1: a time-triggered instance
  double time = 0.0;
  int post_sign = 0;  // sign of g just after the crossing (for simultaneous crossings left pending)
  bool seen_by_cvode = false;
  int rank = 0;
  TransitionId transition = 0;
  long instance = 0;  // k of t = phase + k period (time-triggered only)
};

// A crossing found simultaneous with the one that fired, not yet consumed by a jump. It is matched
// in the target mode by transition name: the same guard leaving different modes is one guard (as
// in a product of coupled automata, where a component's transition is lifted to many modes).
struct PendingCrossing {
  TransitionId transition;
  int index_in_guard;
  int post_sign;
};

int sign_of(double v) { return (v > 0.0) - (v < 0.0); }

bool crosses(CrossingDirection direction, double before, double after) {
  switch (direction) {
    case CrossingDirection::rising: return before < 0.0 && after >= 0.0;
    case CrossingDirection::falling: return before > 0.0 && after <= 0.0;
    case CrossingDirection::either: return (before < 0.0 && after >= 0.0) || (before > 0.0 && after <= 0.0);
  }
  return false;
}

int root_direction(CrossingDirection direction) {
  switch (direction) {
    case CrossingDirection::rising: return 1;
    case CrossingDirection::falling: return -1;
    case CrossingDirection::either: return 0;
  }
  return 0;
}

class EventDrivenRun final : public detail::CvodeProblem {
 public:
  EventDrivenRun(const HybridAutomaton& automaton, Context& ctx, const EventDrivenOptions& options, HybridArc& arc,
                 EventDrivenSummary& summary)
      : ha_(automaton), ctx_(ctx), opt_(options), arc_(arc), summary_(summary), n_(automaton.state_dim()),
        root_count_(automaton.max_guard_dim()) {
    layouts_.resize(ha_.mode_count());
    timed_.resize(ha_.mode_count());
    directions_.assign(ha_.mode_count(), std::vector<int>(static_cast<std::size_t>(root_count_), 0));
    for (ModeId q = 0; q < ha_.mode_count(); ++q) {
      int offset = 0;
      int rank = 0;
      for (TransitionId id : ha_.transitions_from(q)) {
        const Transition& tr = ha_.transition(id);
        if (tr.time_triggered()) {
          timed_[q].push_back({id, rank++});
          continue;
        }
        for (int k = 0; k < tr.guard_dim; ++k) {
          layouts_[q].push_back({id, k, offset, tr.direction, rank});
          directions_[q][static_cast<std::size_t>(offset + k)] = root_direction(tr.direction);
        }
        offset += tr.guard_dim;
        ++rank;
      }
    }
    // A time-triggered transition lifted to many modes (same name, as in a product of coupled
    // automata) is one clock: its instances fire once, whichever mode is active.
    clock_of_.resize(ha_.transition_count());
    for (TransitionId id = 0; id < ha_.transition_count(); ++id) {
      clock_of_[id] = id;
      for (TransitionId other = 0; other < id; ++other)
        if (ha_.transition(other).name == ha_.transition(id).name) {
          clock_of_[id] = other;
          break;
        }
    }
    last_fired_instance_.assign(ha_.transition_count(), std::numeric_limits<long>::min());
    warned_.assign(ha_.transition_count(), 0);
    u_ = Vector::Zero(ha_.input_dim());
    u_witness_ = Vector::Zero(ha_.input_dim());
    x_ = ctx.state();
    x_event_ = Vector::Zero(n_);
    x_plus_ = Vector::Zero(n_);
    x_flow_start_ = Vector::Zero(n_);
    g_before_ = Vector::Zero(root_count_);
    g_sample_ = Vector::Zero(root_count_);
    g_work_ = Vector::Zero(root_count_);
    g_start_ = Vector::Zero(root_count_);
    g_previous_ = Vector::Zero(root_count_);
    cached_roots_ = Vector::Zero(root_count_);
    cached_root_state_ = Vector::Zero(n_);
    masks_.assign(static_cast<std::size_t>(root_count_), Mask{});
    const auto crossing_room = static_cast<std::size_t>(root_count_) + ha_.transition_count();
    crossings_.reserve(crossing_room);
    simultaneous_.reserve(crossing_room);
    pending_.reserve(crossing_room);
    zeno_times_.assign(static_cast<std::size_t>(opt_.zeno_events), 0.0);
    invariant_ = Vector::Zero(max_invariant_dim());
  }

  // Set-up for a run from the context: output grid, first sample, CVODE, the first flow.
  void start() {
    prepare_output_times();
    integrator_ = std::make_unique<CvodeIntegrator>(n_, root_count_, opt_, *this, ctx_.time(), ctx_.state());
    synchronise_with_context();
  }

  /// The next advance_to starts from the context as it then is (state, time, mode, input).
  void context_changed() { context_changed_ = true; }

  // One call: advances to `target` (<= opt_.t_end, the horizon CVODE never steps past), or until
  // the run stops. Reaching the horizon ends the run; an earlier target leaves it resumable.
  void advance_to(double target) {
    const auto wall_start = std::chrono::steady_clock::now();
    if (context_changed_) synchronise_with_context();
    try {
      advance(target);
    } catch (...) {
      store_context();
      throw;
    }
    if (user_exception_) {
      store_context();
      std::exception_ptr e = user_exception_;
      user_exception_ = nullptr;
      std::rethrow_exception(e);
    }
    if (!finished_) {
      summary_.termination = Termination::reached_end_time;
      summary_.message.assign("reached the requested time (t_final)");  // reuses its room: no allocation per call
    }
    if (arc_.empty() || arc_.time(arc_.size() - 1) != time_ || arc_.mode(arc_.size() - 1) != mode_ ||
        arc_.jump_index(arc_.size() - 1) != jump_index_)
      arc_.add_sample(time_, jump_index_, mode_, x_);
    store_context();
    const detail::CvodeStats stats = integrator_->stats();
    summary_.steps = stats.steps;
    summary_.rhs_evaluations = stats.rhs_evaluations;
    summary_.jacobian_evaluations = stats.jacobian_evaluations;
    summary_.root_function_calls = stats.root_function_calls;
    summary_.method_used = opt_.method;
    summary_.t_final = time_;
    summary_.wall_time_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  }

  bool stopped() const { return finished_ && !context_changed_; }

  // --- CVODE callbacks -------------------------------------------------------------------------

  // A non-finite derivative at a non-finite trial iterate is recoverable (+1): CVODE retries with a
  // smaller step. At a finite state it is the model's answer, and the run stops (-1): retrying
  // would creep towards the point where the flow breaks with ever smaller steps.
  int rhs(double t, ConstVectorRef x, VectorRef xdot) override {
    try {
      input_at(t, u_);
      ha_.mode(mode_).flow(t, x, u_, xdot);
      for (Eigen::Index i = 0; i < n_; ++i) {
        if (!std::isfinite(xdot[i])) {
          const bool wild_iterate = !x.allFinite();
          callback_failure_ =
              fmt::format("the flow of mode '{}' returned {} in component {} at t = {:.17g} (its state argument {})",
                          ha_.mode(mode_).name, xdot[i], i, t, wild_iterate ? "was not finite" : "was finite");
          return wild_iterate ? 1 : -1;
        }
      }
    } catch (...) {
      user_exception_ = std::current_exception();
      return -1;
    }
    return 0;
  }

  int roots(double t, ConstVectorRef x, VectorRef g) override {
    if (!evaluate_guards(t, x, g)) return -1;
    const auto& layout = layouts_[mode_];
    // CVODE evaluates the guards at every step end; scan_step reuses these values there.
    cached_root_time_ = t;
    cached_root_state_ = x;
    cached_roots_.head(static_cast<Eigen::Index>(layout.size())) = g.head(static_cast<Eigen::Index>(layout.size()));
    for (std::size_t i = 0; i < layout.size(); ++i)
      if (masks_[i].active) g[static_cast<Eigen::Index>(i)] = 0.0;
    for (Eigen::Index i = static_cast<Eigen::Index>(layout.size()); i < g.size(); ++i) g[i] = 1.0;  // unused slots
    return 0;
  }

  int jacobian(double t, ConstVectorRef x, MatrixRef jac) override {
    try {
      input_at(t, u_);
      ha_.mode(mode_).jacobian(t, x, u_, jac);
      if (!jac.allFinite()) {
        callback_failure_ = fmt::format("the Jacobian of mode '{}' is not finite at t = {:.17g}", ha_.mode(mode_).name, t);
        return 1;
      }
    } catch (...) {
      user_exception_ = std::current_exception();
      return -1;
    }
    return 0;
  }

 private:
  // --- the run ---------------------------------------------------------------------------------

  // A constant input (constant_input(), or none set) is read once here instead of at every flow,
  // guard and Jacobian call: for small systems the std::function call is a visible part of a step.
  void detect_constant_input() {
    input_constant_ = false;
    if (ha_.input_dim() == 0) {
      input_constant_ = true;
    } else if (!ctx_.input()) {
      u_.setZero();
      input_constant_ = true;
    } else if (const auto* c = ctx_.input().target<ConstantInput>(); c && c->value.size() == ha_.input_dim()) {
      u_ = c->value;
      input_constant_ = true;
    }
    if (input_constant_) u_witness_ = u_;
  }

  // u(t) into `u` (u_ or u_witness_, which a constant input has filled already).
  void input_at(double t, VectorRef u) const {
    if (!input_constant_) ctx_.evaluate_input(t, u);
  }

  // (Re)starts from the context: at set-up, and after the user changed it between calls.
  void synchronise_with_context() {
    context_changed_ = false;
    finished_ = false;
    mode_ = ctx_.mode();
    time_ = ctx_.time();
    jump_index_ = ctx_.jump_index();
    x_ = ctx_.state();
    detect_constant_input();
    crossings_.clear();
    pending_.clear();
    step_end_ = time_;
    next_timed_ = std::numeric_limits<double>::infinity();
    std::fill(last_fired_instance_.begin(), last_fired_instance_.end(), std::numeric_limits<long>::min());
    next_output_ = static_cast<std::size_t>(std::upper_bound(outputs_.begin(), outputs_.end(), time_) - outputs_.begin());
    if (arc_.empty() || arc_.time(arc_.size() - 1) != time_ || arc_.mode(arc_.size() - 1) != mode_ ||
        arc_.jump_index(arc_.size() - 1) != jump_index_)
      arc_.add_sample(time_, jump_index_, mode_, x_);
    if (opt_.t_end > time_) {
      check_invariant();  // a run never starts outside its mode's invariant (on the wrong dynamics)
      if (!finished_) begin_flow();
    }
  }

  // The step loop. CVODE's last step [t_a, step_end_] may reach past `target`: then the state at
  // target comes from the dense output and the rest of the step (and a crossing found in it) is
  // used by the next call, so a run cut into pieces takes the same steps as one run.
  void advance(double target) {
    while (!finished_) {
      if (!crossings_.empty()) {  // located in the last step, or enabled at the start of the flow
        const double t_cross = crossings_.front().time;
        if (t_cross > target) {
          stop_inside_step(target);
          return;
        }
        write_outputs(time_, t_cross, true);
        if (finished_) break;
        jump();
        continue;
      }
      if (step_end_ > time_) {  // the rest of a step taken already
        if (step_end_ > target) {
          stop_inside_step(target);
          return;
        }
        write_outputs(time_, step_end_, false);
        if (finished_) break;
        time_ = step_end_;
        x_ = integrator_->state();
        if (opt_.record_every_step) arc_.add_sample(time_, jump_index_, mode_, x_);
        check_invariant();
        if (opt_.progress && (steps_ & 255) == 0) report_progress();
        continue;
      }
      if (next_timed_ <= time_) {  // CVODE stopped at a time-triggered instance
        add_due_timed(time_);
        if (finished_) break;
        if (!crossings_.empty()) {
          add_guards_reaching_zero(time_);
          continue;
        }
      }
      if (time_ >= target - end_tolerance(target)) {
        if (target >= opt_.t_end && !finished_) {  // written into the message's room: no allocation at the end
          finished_ = true;
          summary_.termination = Termination::reached_end_time;
          summary_.message.clear();
          fmt::format_to(std::back_inserter(summary_.message), "reached t_end = {}", opt_.t_end);
        }
        return;
      }
      if (steps_ >= opt_.max_steps) {
        finish(Termination::solver_failure,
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
        report_integrator_failure();
        break;
      }
      scan_step(t_before, t_after, outcome == CvodeIntegrator::StepOutcome::root_found);
      if (finished_) break;
      if (!crossings_.empty() && next_timed_ <= t_after &&
          crossings_.front().time >= next_timed_ - 2.0 * time_tolerance(next_timed_)) {
        add_due_timed(next_timed_);  // a state event at the time-triggered instance: simultaneous
        for (auto& c : crossings_) c.time = next_timed_;
        if (finished_) break;
      }
      if (crossings_.empty() && !integrator_->state().allFinite()) {  // the context keeps the last finite state
        finish(Termination::non_finite_state, fmt::format("the state became {} at t = {:.17g} in mode '{}'",
                                                          describe_non_finite(integrator_->state()), t_after,
                                                          ha_.mode(mode_).name));
        break;
      }
      step_end_ = t_after;
    }
  }

  // Ends a call at `target` inside the last step: the state there is CVODE's dense output.
  void stop_inside_step(double target) {
    if (target <= time_) return;
    write_outputs(time_, target, false);
    if (finished_) return;
    if (!interpolate_or_fail(target, x_plus_)) return;
    time_ = target;
    x_ = x_plus_;
  }

  // At a time-triggered instance t (a step end): a rising / falling guard component within
  // guard_zero_band of zero but not yet past it is a state event at t within rounding, so it
  // takes part in the priority rule now rather than firing a few ulp after the instance.
  void add_guards_reaching_zero(double t) {
    const auto& layout = layouts_[mode_];
    for (std::size_t i = 0; i < layout.size(); ++i) {
      const double g = g_before_[static_cast<Eigen::Index>(i)];  // the value at the step end t
      const int side = root_direction(layout[i].direction);
      if (masks_[i].active || side == 0 || std::abs(g) > opt_.guard_zero_band || sign_of(g) == side) continue;
      crossings_.push_back({static_cast<int>(i), t, side, false, layout[i].rank, layout[i].transition});
    }
  }

  // Pushes a crossing for every time-triggered transition of the active mode due at t.
  void add_due_timed(double t) {
    for (const TimedTransition& tt : timed_[mode_]) {
      const long k = next_instance(tt.transition, t);
      if (finished_) return;
      if (instance_time(tt.transition, k) == t) {
        Crossing c;
        c.time = t;
        c.rank = tt.rank;
        c.transition = tt.transition;
        c.instance = k;
        crossings_.push_back(c);
      }
    }
  }

  double instance_time(TransitionId id, long k) const {
    const Transition& tr = ha_.transition(id);
    return tr.phase + static_cast<double>(k) * tr.period;
  }

  // The first instance k of a time-triggered transition with phase + k period >= t that has not
  // fired yet. Times are phase + k period for integer k, never accumulated sums.
  long next_instance(TransitionId id, double t) {
    const Transition& tr = ha_.transition(id);
    const double k_real = std::ceil((t - tr.phase) / tr.period);
    if (!(std::abs(k_real) < 4e15)) {
      finish(Termination::solver_failure,
             fmt::format("time-triggered transition '{}': t = {:.17g} is {:.3g} periods from its phase; at most 4e15",
                         tr.name, t, k_real));
      return 0;
    }
    long k = static_cast<long>(k_real);
    if (instance_time(id, k) < t) ++k;  // rounding of the division
    if (instance_time(id, k - 1) >= t) --k;
    const long last = last_fired_instance_[clock_of_[id]];
    return last == std::numeric_limits<long>::min() ? k : std::max(k, last + 1);
  }

  // The guard sampling interval of a mode: the smallest declared time scale of its guards and, if
  // the system has inputs, of the input (0: none declared).
  double sampling_interval(ModeId q) const {
    double h = 0.0;
    auto take = [&h](double scale) {
      if (scale > 0.0) h = h > 0.0 ? std::min(h, scale) : scale;
    };
    if (layouts_[q].empty()) return 0.0;
    for (const auto& gc : layouts_[q]) take(ha_.transition(gc.transition).time_scale);
    if (ha_.input_dim() > 0) take(ctx_.input_time_scale());
    return h;
  }

  // Warns (once per transition) about a guard that changes with t at a fixed state while no time
  // scale is declared: its crossings can fall between samples unnoticed. The probe is one guard
  // evaluation at (t + delta, x); a failure there is not the run's, so it only skips the probe.
  void probe_time_dependence() {
    const auto& layout = layouts_[mode_];
    bool all_warned = true;
    for (const auto& gc : layout) all_warned = all_warned && warned_[gc.transition];
    if (all_warned) return;
    const double delta = 1e-4 * std::max(1.0, std::abs(time_));
    const double t = time_ + delta;
    try {
      input_at(t, u_witness_);
      int offset = 0;
      for (TransitionId id : ha_.transitions_from(mode_)) {
        const Transition& tr = ha_.transition(id);
        if (tr.time_triggered()) continue;
        tr.guard(t, x_flow_start_, u_witness_, g_work_.segment(offset, tr.guard_dim));
        offset += tr.guard_dim;
      }
    } catch (...) {
      return;
    }
    for (std::size_t i = 0; i < layout.size(); ++i) {
      const auto idx = static_cast<Eigen::Index>(i);
      const double a = g_before_[idx];
      const double b = g_work_[idx];
      const TransitionId id = layout[i].transition;
      if (warned_[id] || !std::isfinite(b)) continue;
      if (std::abs(b - a) > 64.0 * std::numeric_limits<double>::epsilon() * std::max({1.0, std::abs(a), std::abs(b)})) {
        warned_[id] = 1;
        summary_.warnings.push_back(fmt::format(
            "guard '{}' (mode '{}') changes with time at a fixed state, and no time scale is declared "
            "(Transition::time_scale, or Context::set_input(u, time_scale) for inputs): crossings between CVODE's "
            "guard samples may have been missed",
            ha_.transition(id).name, ha_.mode(mode_).name));
      }
    }
  }

  // Evaluates the active mode's guards, in layout order, into g (unmasked, real values).
  bool evaluate_guards(double t, ConstVectorRef x, VectorRef g) {
    const auto& layout = layouts_[mode_];
    try {
      input_at(t, u_witness_);
      int offset = 0;  // same order as the layout
      for (TransitionId id : ha_.transitions_from(mode_)) {
        const Transition& tr = ha_.transition(id);
        if (tr.time_triggered()) continue;
        tr.guard(t, x, u_witness_, g.segment(offset, tr.guard_dim));
        offset += tr.guard_dim;
      }
    } catch (...) {
      user_exception_ = std::current_exception();
      return false;
    }
    for (std::size_t i = 0; i < layout.size(); ++i) {
      if (!std::isfinite(g[static_cast<Eigen::Index>(i)])) {
        callback_failure_ = fmt::format("guard '{}' returned {} in component {} at t = {:.17g}",
                                        ha_.transition(layout[i].transition).name, g[static_cast<Eigen::Index>(i)],
                                        layout[i].index_in_guard, t);
        return false;
      }
    }
    return true;
  }

  // Start of a flow (t0, or right after a jump): decide for every guard component on zero
  // whether it masks or is pending, then restart CVODE.
  void begin_flow() {
    flow_start_time_ = time_;
    previous_valid_ = false;
    cached_root_time_ = std::numeric_limits<double>::quiet_NaN();
    x_flow_start_ = x_;
    step_end_ = time_;
    crossings_.clear();
    const auto& layout = layouts_[mode_];
    sampling_interval_ = sampling_interval(mode_);
    next_timed_ = std::numeric_limits<double>::infinity();
    for (const TimedTransition& tt : timed_[mode_]) {
      const long k = next_instance(tt.transition, time_);
      if (finished_) return;
      next_timed_ = std::min(next_timed_, instance_time(tt.transition, k));
    }
    if (!evaluate_guards(time_, x_, g_before_)) {
      fail_from_callback();
      return;
    }
    if (sampling_interval_ == 0.0 && !layout.empty()) probe_time_dependence();
    for (std::size_t i = 0; i < layout.size(); ++i) {
      const double g = g_before_[static_cast<Eigen::Index>(i)];
      masks_[i] = Mask{};
      int pending_sign = 0;
      for (const auto& p : pending_)
        if (p.index_in_guard == layout[i].index_in_guard &&
            ha_.transition(p.transition).name == ha_.transition(layout[i].transition).name)
          pending_sign = p.post_sign;
      if (pending_sign != 0 && sign_of(g) == pending_sign && std::abs(g) > opt_.guard_zero_band) {
        crossings_.push_back({static_cast<int>(i), time_, pending_sign, false});  // crossed together with the last jump
      } else if (std::abs(g) <= opt_.guard_zero_band) {
        const int side = pending_sign != 0 ? pending_sign : root_direction(layout[i].direction);
        masks_[i] = Mask{true, side};
      }
    }
    pending_.clear();
    for (auto& c : crossings_) {
      c.rank = layout[static_cast<std::size_t>(c.component)].rank;
      c.transition = layout[static_cast<std::size_t>(c.component)].transition;
    }
    if (next_timed_ <= time_) add_due_timed(time_);
    if (finished_) return;
    if (!crossings_.empty()) {
      collect_simultaneous();
      return;
    }
    stop_time_ = std::min(opt_.t_end, next_timed_);
    double max_step = opt_.max_step;
    if (sampling_interval_ > 0.0) max_step = max_step > 0.0 ? std::min(max_step, sampling_interval_) : sampling_interval_;
    try {
      integrator_->restart(time_, x_, directions_[mode_].data(), static_cast<bool>(ha_.mode(mode_).jacobian),
                           stop_time_, max_step);
    } catch (const std::exception& e) {
      finish(Termination::solver_failure, fmt::format("restarting CVODE at t = {:.17g} failed: {}", time_, e.what()));
      return;
    }
    steps_in_flow_ = 0;
    if (!ha_.mode(mode_).jacobian) summary_.jacobian_used = false;
  }

  // Checks the guards at interior dense-output points and at the end of the step [ta, tb].
  // On return crossings_ holds the earliest crossing(s), located in time, or is empty.
  void scan_step(double ta, double tb, bool cvode_root) {
    crossings_.clear();
    const auto& layout = layouts_[mode_];
    if (layout.empty()) return;
    const auto count = static_cast<Eigen::Index>(layout.size());
    const int forced = sampling_interval_ > 0.0  // CVODE's max step keeps this small; the count makes the spacing certain
                           ? static_cast<int>(std::min(1e6, std::ceil((tb - ta) / sampling_interval_)))
                           : 1;
    const int samples = std::max(opt_.interior_guard_checks + 1, forced);
    const bool end_known = cached_root_time_ == tb && cached_root_state_ == integrator_->state();
    if (end_known && !cvode_root && forced <= 1 && samples > 1 && opt_.adaptive_guard_checks && guards_clear(ta, tb)) {
      g_previous_.head(count) = g_before_.head(count);
      g_before_.head(count) = cached_roots_.head(count);
      previous_step_time_ = ta;
      ++summary_.steps_without_interior_checks;
      return;
    }
    bool any_masked = false;
    for (std::size_t i = 0; i < layout.size(); ++i) any_masked = any_masked || masks_[i].active;
    g_start_.head(count) = g_before_.head(count);
    double s_before = ta;
    for (int k = 1; k <= samples; ++k) {
      const bool last = (k == samples);
      const double s = last ? tb : ta + (tb - ta) * static_cast<double>(k) / samples;
      if (last) {
        x_event_ = integrator_->state();
      } else if (!interpolate_or_fail(s, x_event_)) {
        return;
      }
      if (last && end_known) {
        g_sample_.head(count) = cached_roots_.head(count);
      } else if (!evaluate_guards(s, x_event_, g_sample_)) {
        fail_from_callback();
        return;
      }
      const std::vector<int>* cvode_roots = (last && cvode_root) ? &integrator_->roots_found() : nullptr;
      for (std::size_t i = 0; i < layout.size(); ++i) {
        const auto idx = static_cast<Eigen::Index>(i);
        const double g = g_sample_[idx];
        Mask& mask = masks_[i];
        if (mask.active) {
          if (mask.firing_side != 0 && sign_of(g) == mask.firing_side && std::abs(g) > opt_.guard_zero_band) {
            // Enabled since the start of the flow. In the flow's first step nothing has been
            // output yet and the jump is at t_s; later, time cannot go back past samples already
            // written, so the jump is where the guard entered its firing side in this step.
            const double t_fire =
                steps_in_flow_ == 1 ? flow_start_time_ : locate_firing_entry(i, ta, s, mask.firing_side);
            if (finished_) return;
            crossings_.push_back({static_cast<int>(i), t_fire, mask.firing_side, false, layout[i].rank,
                                  layout[i].transition});
          } else if (g != 0.0 && sign_of(g) != mask.firing_side &&
                     (mask.firing_side != 0 || std::abs(g) > opt_.guard_zero_band)) {
            // Moved away from its firing side: an ordinary guard from now on. A rising/falling
            // guard unmasks on the sign alone, so a bounce lower than the band is still seen; an
            // `either` guard has no side to leave and must clear the band, or noise would flip it.
            mask.active = false;
            g_before_[idx] = g;
          }
          continue;
        }
        if (crosses(layout[i].direction, g_before_[idx], g)) {
          const bool by_cvode = cvode_roots && (*cvode_roots)[i] != 0;
          const double t_cross = by_cvode ? tb : locate(i, s_before, s, g_before_[idx]);
          if (finished_) return;
          crossings_.push_back({static_cast<int>(i), t_cross, -sign_of(g_before_[idx]), by_cvode, layout[i].rank,
                                layout[i].transition});
        }
      }
      if (!crossings_.empty()) {
        collect_simultaneous();
        for (const auto& c : crossings_)
          if (!c.seen_by_cvode) ++summary_.interior_crossings;
        return;
      }
      for (std::size_t i = 0; i < layout.size(); ++i)
        if (!masks_[i].active) g_before_[static_cast<Eigen::Index>(i)] = g_sample_[static_cast<Eigen::Index>(i)];
      s_before = s;
    }
    g_previous_.head(count) = g_start_.head(count);
    previous_step_time_ = ta;
    previous_valid_ = !any_masked;
  }

  // The sufficiency test that lets a step go without interior samples: every guard component keeps
  // one strict sign at both ends of [ta, tb], and by more than kCurvatureSafety times what its
  // curvature allows. A pair of crossings inside the step needs g to leave its chord by more
  // than min(|g(ta)|, |g(tb)|); a g with second derivative g'' leaves it by at most
  // |g''| (tb - ta)^2 / 8, and g'' is estimated by the divided difference of the last three step
  // ends (exact for a quadratic g(t)). The guarantee of a declared h_q rests on the step ends
  // alone (max step h_q), so it is not affected.
  bool guards_clear(double ta, double tb) const {
    if (!previous_valid_) return false;
    const double tp = previous_step_time_;
    if (!(tp < ta)) return false;
    const double h = tb - ta;
    const auto& layout = layouts_[mode_];
    for (std::size_t i = 0; i < layout.size(); ++i) {
      const auto idx = static_cast<Eigen::Index>(i);
      if (masks_[i].active) return false;
      const double ga = g_before_[idx], gb = cached_roots_[idx], gp = g_previous_[idx];
      const int side = sign_of(ga);
      if (side == 0 || sign_of(gb) != side) return false;
      const double curvature = 2.0 * ((gb - ga) / h - (ga - gp) / (ta - tp)) / (tb - tp);
      const double deviation = std::abs(curvature) * h * h / 8.0;
      if (!(std::min(std::abs(ga), std::abs(gb)) > kCurvatureSafety * deviation)) return false;
    }
    return true;
  }
  static constexpr double kCurvatureSafety = 8.0;

  static double end_tolerance(double t) { return 4.0 * std::numeric_limits<double>::epsilon() * std::max(1.0, std::abs(t)); }

  double time_tolerance(double t) {
    if (opt_.event_time_tolerance > 0.0) return opt_.event_time_tolerance;
    return 100.0 * std::numeric_limits<double>::epsilon() * (std::abs(t) + std::abs(integrator_->last_step_size()));
  }

  // Locates the crossing of component i in (a, b] on the dense output (Illinois variant of
  // regula falsi); returns a time at which the guard is already on its post-crossing side.
  double locate(std::size_t i, double a, double b, double g_a) {
    const auto idx = static_cast<Eigen::Index>(i);
    const CrossingDirection direction = layouts_[mode_][i].direction;
    double g_b = g_sample_[idx];
    const double tol = time_tolerance(b);
    int kept_side = 0;
    for (int iteration = 0; iteration < 200 && b - a > tol; ++iteration) {
      double m = b - g_b * (b - a) / (g_b - g_a);
      if (!(m > a && m < b) || !std::isfinite(m)) m = 0.5 * (a + b);
      // Keep away from the ends so the bracket shrinks even when the guard is flat.
      m = std::clamp(m, a + 0.5 * tol, b - 0.5 * tol);
      if (!interpolate_or_fail(m, x_event_)) return b;
      if (!evaluate_guards(m, x_event_, g_work_)) {
        fail_from_callback();
        return b;
      }
      const double g_m = g_work_[idx];
      if (crosses(direction, g_a, g_m)) {
        b = m;
        g_b = g_m;
        if (kept_side == -1) g_a *= 0.5;  // Illinois: halve the stale end to avoid one-sided convergence
        kept_side = -1;
      } else {
        a = m;
        g_a = g_m;
        if (kept_side == 1) g_b *= 0.5;
        kept_side = 1;
      }
    }
    return b;
  }

  // The first time in [a, b] at which masked component i is on its firing side (a if it is
  // there already at the start of the step).
  double locate_firing_entry(std::size_t i, double a, double b, int side) {
    const auto idx = static_cast<Eigen::Index>(i);
    auto on_firing_side = [&](double t) {
      if (!interpolate_or_fail(t, x_event_)) return true;
      if (!evaluate_guards(t, x_event_, g_work_)) {
        fail_from_callback();
        return true;
      }
      return side * g_work_[idx] > 0.0;
    };
    if (on_firing_side(a)) return a;
    const double tol = time_tolerance(b);
    while (b - a > tol && !finished_) {
      const double m = 0.5 * (a + b);
      (on_firing_side(m) ? b : a) = m;
    }
    return b;
  }

  // Keeps only the earliest crossing and those within the time tolerance of it.
  void collect_simultaneous() {
    double earliest = crossings_.front().time;
    for (const auto& c : crossings_) earliest = std::min(earliest, c.time);
    const double tol = 2.0 * time_tolerance(earliest);
    simultaneous_.clear();
    for (const auto& c : crossings_)
      if (c.time <= earliest + tol) simultaneous_.push_back(c);
    crossings_.assign(simultaneous_.begin(), simultaneous_.end());
    for (auto& c : crossings_) c.time = std::max(earliest, flow_start_time_);
  }

  static bool fires_before(const Crossing& a, const Crossing& b) {
    if (a.rank != b.rank) return a.rank < b.rank;
    return a.component < b.component;
  }

  // Fires the highest-priority transition among crossings_ (rank: the order of transitions_from).
  void jump() {
    const auto& layout = layouts_[mode_];
    const Crossing* winner = &crossings_.front();
    for (const auto& c : crossings_)
      if (fires_before(c, *winner)) winner = &c;
    const Crossing fired = *winner;
    const Transition& tr = ha_.transition(fired.transition);
    const double t_event = fired.time;

    if (t_event == flow_start_time_) {
      x_event_ = x_flow_start_;
    } else if (!interpolate_or_fail(t_event, x_event_)) {
      return;
    }
    if (summary_.jumps >= opt_.max_jumps) {  // max_jumps = 0: the run ends at the first crossing
      time_ = t_event;
      x_ = x_event_;
      finish(Termination::jump_limit, fmt::format("reached max_jumps = {} at t = {:.17g} (transition '{}' not taken)",
                                                  opt_.max_jumps, time_, tr.name));
      return;
    }
    pending_.clear();
    for (const auto& c : crossings_) {
      if (c.component < 0) continue;  // a time-triggered instance not taken is due again in the target mode
      const GuardComponent& gc = layout[static_cast<std::size_t>(c.component)];
      if (gc.transition != fired.transition) pending_.push_back({gc.transition, gc.index_in_guard, c.post_sign});
    }
    crossings_.clear();
    if (fired.component < 0) last_fired_instance_[clock_of_[fired.transition]] = fired.instance;

    try {
      if (tr.reset) {
        input_at(t_event, u_witness_);
        tr.reset(t_event, x_event_, u_witness_, x_plus_);
      } else {
        x_plus_ = x_event_;
      }
    } catch (...) {
      user_exception_ = std::current_exception();
      finish(Termination::solver_failure, fmt::format("the reset of transition '{}' threw at t = {:.17g}", tr.name, t_event));
      return;
    }
    const ModeId target = ha_.transition_target(fired.transition);
    if (!x_plus_.allFinite()) {  // nothing is committed: the context keeps x- in the source mode
      time_ = t_event;
      x_ = x_event_;
      arc_.add_sample(t_event, jump_index_, mode_, x_event_);
      finish(Termination::non_finite_state,
             fmt::format("the reset of transition '{}' ({} -> {}) returned {} at t = {:.17g}", tr.name,
                         ha_.mode(mode_).name, ha_.mode(target).name, describe_non_finite(x_plus_), t_event));
      return;
    }
    arc_.add_sample(t_event, jump_index_, mode_, x_event_);
    arc_.add_event(t_event, jump_index_, mode_, target, arc_.add_label(tr.name), x_event_, x_plus_);
    ++summary_.jumps;
    ++jump_index_;
    mode_ = target;
    time_ = t_event;
    x_ = x_plus_;
    arc_.add_sample(time_, jump_index_, mode_, x_);

    if (detect_zeno()) return;
    if (summary_.jumps >= opt_.max_jumps) {
      finish(Termination::jump_limit,
             fmt::format("reached max_jumps = {} at t = {:.17g} (last transition '{}')", opt_.max_jumps, time_, tr.name));
      return;
    }
    if (time_ >= opt_.t_end - end_tolerance(opt_.t_end)) {  // CVODE cannot restart within rounding of its stop time
      finish(Termination::reached_end_time, fmt::format("reached t_end = {} with a jump at t_end", opt_.t_end));
      return;
    }
    begin_flow();
  }

  // Stops when zeno_events jumps fall within zeno_window, naming the time, cycle and guards.
  bool detect_zeno() {
    const std::size_t capacity = zeno_times_.size();
    zeno_times_[zeno_count_ % capacity] = time_;
    ++zeno_count_;
    if (zeno_count_ < capacity) return false;
    const double oldest = zeno_times_[zeno_count_ % capacity];
    if (time_ - oldest > opt_.zeno_window) return false;
    ++summary_.zeno_stops;
    finish(Termination::zeno, fmt::format("Zeno behaviour: {} jumps within {:.3g} time units (zeno_window = {:.3g}), "
                                          "ending at t = {:.17g}; cycle {}",
                                          capacity, time_ - oldest, opt_.zeno_window, time_, describe_cycle(capacity)));
    return true;
  }

  // The shortest repeating pattern of the last jumps, as "a -[guard]-> b -[guard]-> a".
  std::string describe_cycle(std::size_t window) const {
    const auto& events = arc_.events();
    const std::size_t count = std::min(window, events.size());
    if (count == 0) return "(none)";
    const std::size_t first = events.size() - count;
    auto same = [&](std::size_t a, std::size_t b) {
      return events[a].from == events[b].from && events[a].to == events[b].to && events[a].label == events[b].label;
    };
    std::size_t period = count;
    for (std::size_t p = 1; p <= count / 2; ++p) {
      bool repeats = true;
      for (std::size_t k = first + p; k < events.size() && repeats; ++k) repeats = same(k, k - p);
      if (repeats) {
        period = p;
        break;
      }
    }
    std::string text = arc_.mode_names()[events[events.size() - period].from];
    for (std::size_t k = events.size() - period; k < events.size(); ++k)
      text += fmt::format(" -[{}]-> {}", arc_.labels()[events[k].label], arc_.mode_names()[events[k].to]);
    return text;
  }

  void check_invariant() {
    const Mode& mode = ha_.mode(mode_);
    if (!mode.invariant) return;
    auto c = invariant_.head(mode.invariant_dim);
    try {
      input_at(time_, u_witness_);
      mode.invariant(time_, x_, u_witness_, c);
    } catch (...) {
      user_exception_ = std::current_exception();
      finish(Termination::solver_failure, fmt::format("the invariant of mode '{}' threw at t = {:.17g}", mode.name, time_));
      return;
    }
    for (int k = 0; k < mode.invariant_dim; ++k) {
      if (std::isnan(c[k])) {
        finish(Termination::non_finite_state,
               fmt::format("the invariant of mode '{}' returned NaN in component {} at t = {:.17g}", mode.name, k, time_));
        return;
      }
      if (!(c[k] >= -opt_.invariant_tolerance)) {
        finish(Termination::left_invariant,
               fmt::format("the state left the invariant of mode '{}' (component {} = {:.6g} < 0) at t = {:.17g} "
                           "without a transition firing",
                           mode.name, k, c[k], time_));
        return;
      }
    }
  }

  // Reading the clock every 256 steps keeps its cost out of the step loop.
  void report_progress() {
    const auto now = std::chrono::steady_clock::now();
    if (std::chrono::duration<double>(now - last_progress_).count() < opt_.progress_interval_s) return;
    last_progress_ = now;
    opt_.progress(time_, summary_.jumps, steps_);
  }

  void prepare_output_times() {
    outputs_.clear();
    const double t0 = ctx_.time();
    if (opt_.output_interval > 0.0) {
      const double count = std::floor((opt_.t_end - t0) / opt_.output_interval);
      if (count > 5e7)
        throw ArgumentError(fmt::format("simulate_event_driven: output_interval = {} gives {:.3g} samples; at most 5e7",
                                        opt_.output_interval, count));
      outputs_.reserve(static_cast<std::size_t>(count) + opt_.output_times.size());  // one allocation, whatever t_end
      for (long k = 1; k <= static_cast<long>(count); ++k) outputs_.push_back(t0 + static_cast<double>(k) * opt_.output_interval);
    }
    for (double t : opt_.output_times)
      if (t > t0 && t <= opt_.t_end) outputs_.push_back(t);
    std::sort(outputs_.begin(), outputs_.end());
    outputs_.erase(std::unique(outputs_.begin(), outputs_.end()), outputs_.end());
    next_output_ = 0;
    arc_.reserve(arc_.size() + outputs_.size() + 64, arc_.events().size() + 64);
  }

  // Output samples in (ta, tb] from the dense output; at a jump time the jump's own samples
  // stand for the output, so `exclusive_end` skips tb itself.
  void write_outputs(double ta, double tb, bool exclusive_end) {
    while (next_output_ < outputs_.size()) {
      const double t = outputs_[next_output_];
      if (t <= ta) {
        ++next_output_;
        continue;
      }
      if (t > tb || (exclusive_end && t == tb)) break;
      if (t == tb && !exclusive_end) {
        x_plus_ = integrator_->state();
      } else if (!interpolate_or_fail(t, x_plus_)) {
        return;
      }
      arc_.add_sample(t, jump_index_, mode_, x_plus_);
      ++next_output_;
    }
  }

  int max_invariant_dim() const {
    int dim = 0;
    for (ModeId q = 0; q < ha_.mode_count(); ++q) dim = std::max(dim, ha_.mode(q).invariant_dim);
    return dim;
  }

  // Dense output is only asked for inside the last step, so a failure here is CVODE's, not the model's.
  bool interpolate_or_fail(double t, VectorRef x) {
    if (integrator_->interpolate(t, x)) return true;
    finish(Termination::solver_failure,
           fmt::format("CVodeGetDky failed at t = {:.17g} (outside the last step?); please report this", t));
    return false;
  }

  static std::string describe_non_finite(ConstVectorRef x) {
    for (Eigen::Index i = 0; i < x.size(); ++i)
      if (!std::isfinite(x[i])) return fmt::format("{} in component {}", x[i], i);
    return "finite";
  }

  void report_integrator_failure() {
    if (!callback_failure_.empty()) {
      fail_from_callback();
    } else {
      finish(Termination::solver_failure, integrator_->failure());
    }
  }

  void fail_from_callback() {
    if (user_exception_) {
      finish(Termination::solver_failure, "a model function threw an exception");
    } else {
      finish(Termination::non_finite_state, callback_failure_.empty() ? "a model function failed" : callback_failure_);
    }
  }

  void finish(Termination termination, std::string message) {
    if (finished_) return;
    finished_ = true;
    summary_.termination = termination;
    summary_.message = std::move(message);
  }

  void store_context() {
    ctx_.set_time(time_);
    ctx_.set_mode(mode_);
    ctx_.set_jump_index(jump_index_);
    ctx_.set_state(x_);  // always finite: non-finite states are caught before they are committed
  }

  const HybridAutomaton& ha_;
  Context& ctx_;
  const EventDrivenOptions& opt_;
  HybridArc& arc_;
  EventDrivenSummary& summary_;
  const int n_;
  const int root_count_;

  std::vector<std::vector<GuardComponent>> layouts_;
  std::vector<std::vector<TimedTransition>> timed_;
  std::vector<TransitionId> clock_of_;     // per transition: the first transition of its name
  std::vector<long> last_fired_instance_;  // per clock: k of its last time-triggered firing
  std::vector<char> warned_;               // per transition: time-dependence warning given
  std::vector<std::vector<int>> directions_;
  std::unique_ptr<CvodeIntegrator> integrator_;

  ModeId mode_ = 0;
  double time_ = 0.0;
  int jump_index_ = 0;
  long steps_ = 0;
  long steps_in_flow_ = 0;  // CVODE steps since the last restart
  bool finished_ = false;
  double flow_start_time_ = 0.0;
  double step_end_ = 0.0;          // end of CVODE's last step (== time_ when all of it is used)
  double stop_time_ = 0.0;         // CVODE's stop time in this flow: t_end or the next timed instance
  double next_timed_ = std::numeric_limits<double>::infinity();
  double sampling_interval_ = 0.0;  // of the active mode (0: none declared)
  bool context_changed_ = false;

  Vector u_, u_witness_, x_, x_event_, x_plus_, x_flow_start_;
  Vector g_before_, g_sample_, g_work_, invariant_;
  // The guards at the step end before the last one (g_previous_ at previous_step_time_), for the
  // curvature test of scan_step; valid from the second unmasked step of a flow on.
  Vector g_start_, g_previous_;
  double previous_step_time_ = 0.0;
  bool previous_valid_ = false;
  // CVODE's last root-function evaluation (unmasked values), reused at the step end it was made at.
  Vector cached_roots_, cached_root_state_;
  double cached_root_time_ = std::numeric_limits<double>::quiet_NaN();
  // u(t) of a constant input (constant_input(), or none), read once per synchronisation.
  bool input_constant_ = false;
  std::vector<Mask> masks_;
  std::vector<Crossing> crossings_, simultaneous_;
  std::vector<PendingCrossing> pending_;
  std::vector<double> zeno_times_;
  std::size_t zeno_count_ = 0;
  std::vector<double> outputs_;
  std::size_t next_output_ = 0;

  std::string callback_failure_;
  std::exception_ptr user_exception_;
  std::chrono::steady_clock::time_point last_progress_ = std::chrono::steady_clock::now();
};


void check_run_arguments(const char* who, const HybridAutomaton& automaton, const Context& ctx,
                         const EventDrivenOptions& options, HybridArc& arc) {
  if (const std::string problems = options.validate(); !problems.empty())
    throw ArgumentError(fmt::format("{}: invalid options:\n{}", who, problems));
  if (ctx.automaton_id() != automaton.id())
    throw ArgumentError(fmt::format("{}: the context was made by another automaton; use automaton.make_context()", who));
  if (options.t_end < ctx.time())
    throw ArgumentError(fmt::format("{}: t_end = {} is before the context's time {}", who, options.t_end, ctx.time()));
  if (arc.state_dim() != automaton.state_dim() || arc.mode_names() != automaton.mode_names()) {
    if (!arc.empty() || !arc.events().empty())
      throw ArgumentError(fmt::format("{}: the arc already holds samples of another system; pass an empty arc", who));
    arc = HybridArc(automaton.mode_names(), automaton.state_dim());
  }
}

EventDrivenSummary fresh_summary() {
  EventDrivenSummary summary;
  summary.termination = Termination::not_run;
  summary.message.clear();
  summary.jacobian_used = true;
  return summary;
}

}  // namespace

EventDrivenSummary simulate_event_driven(const HybridAutomaton& automaton, Context& ctx,
                                         const EventDrivenOptions& options, HybridArc& arc) {
  check_run_arguments("simulate_event_driven", automaton, ctx, options, arc);
  EventDrivenSummary summary = fresh_summary();
  EventDrivenRun run(automaton, ctx, options, arc, summary);
  run.start();
  run.advance_to(options.t_end);
  return summary;
}

struct EventDrivenSimulator::Impl {
  Impl(HybridAutomaton a, Context c, EventDrivenOptions o)
      : automaton(std::move(a)), options(std::move(o)), context(std::move(c)), summary(fresh_summary()),
        run(automaton, context, options, arc, summary) {}

  const HybridAutomaton automaton;
  const EventDrivenOptions options;
  Context context;
  HybridArc arc;
  EventDrivenSummary summary;   // the run so far
  EventDrivenSummary last_call;  // what the latest advance_to did
  EventDrivenRun run;
};

namespace {
// The counts of a summary, to take differences of.
struct RunCounts {
  long steps, rhs_evaluations, jacobian_evaluations, root_function_calls, jumps, interior_crossings,
      steps_without_interior_checks, zeno_stops;
  double wall_time_s;
};

RunCounts counts_of(const EventDrivenSummary& s) {
  return {s.steps,        s.rhs_evaluations,    s.jacobian_evaluations,          s.root_function_calls,
          s.jumps,        s.interior_crossings, s.steps_without_interior_checks, s.zeno_stops,
          s.wall_time_s};
}

// `call` := what the run did since its counts were `before`: the counts and wall time are the
// differences; termination, message, t_final, method, Jacobian use and warnings are the run's as
// they are now. Copies into call's own storage (no allocation once it has grown to the run's
// message and warnings).
void describe_call(const EventDrivenSummary& run, const RunCounts& before, EventDrivenSummary& call) {
  call.termination = run.termination;
  call.message.assign(run.message);
  call.t_final = run.t_final;
  call.steps = run.steps - before.steps;
  call.rhs_evaluations = run.rhs_evaluations - before.rhs_evaluations;
  call.jacobian_evaluations = run.jacobian_evaluations - before.jacobian_evaluations;
  call.root_function_calls = run.root_function_calls - before.root_function_calls;
  call.jumps = run.jumps - before.jumps;
  call.interior_crossings = run.interior_crossings - before.interior_crossings;
  call.steps_without_interior_checks = run.steps_without_interior_checks - before.steps_without_interior_checks;
  call.zeno_stops = run.zeno_stops - before.zeno_stops;
  call.method_used = run.method_used;
  call.jacobian_used = run.jacobian_used;
  call.wall_time_s = run.wall_time_s - before.wall_time_s;
  call.warnings.resize(run.warnings.size());
  for (std::size_t i = 0; i < run.warnings.size(); ++i) call.warnings[i].assign(run.warnings[i]);
}
}  // namespace

EventDrivenSimulator::EventDrivenSimulator(HybridAutomaton automaton, Context context, EventDrivenOptions options) {
  HybridArc arc;
  check_run_arguments("EventDrivenSimulator", automaton, context, options, arc);
  impl_ = std::make_unique<Impl>(std::move(automaton), std::move(context), std::move(options));
  impl_->arc = std::move(arc);
  impl_->run.start();
}

EventDrivenSimulator::~EventDrivenSimulator() = default;
EventDrivenSimulator::EventDrivenSimulator(EventDrivenSimulator&&) noexcept = default;
EventDrivenSimulator& EventDrivenSimulator::operator=(EventDrivenSimulator&&) noexcept = default;

const EventDrivenSummary& EventDrivenSimulator::advance_to(double t) {
  const Context& ctx = impl_->context;
  if (!std::isfinite(t)) throw ArgumentError(fmt::format("EventDrivenSimulator::advance_to: t = {} is not finite", t));
  if (t < ctx.time())
    throw ArgumentError(fmt::format("EventDrivenSimulator::advance_to: t = {:.17g} is before the context's time {:.17g}",
                                    t, ctx.time()));
  if (t > impl_->options.t_end)
    throw ArgumentError(fmt::format(
        "EventDrivenSimulator::advance_to: t = {} is past options.t_end = {}, the horizon CVODE never steps past; "
        "make the simulator with a later t_end",
        t, impl_->options.t_end));
  const RunCounts before = counts_of(impl_->summary);
  if (!impl_->run.stopped()) impl_->run.advance_to(t);
  describe_call(impl_->summary, before, impl_->last_call);
  return impl_->last_call;
}

const Context& EventDrivenSimulator::context() const { return impl_->context; }

Context& EventDrivenSimulator::mutable_context() {
  impl_->run.context_changed();
  return impl_->context;
}

const HybridArc& EventDrivenSimulator::arc() const { return impl_->arc; }

void EventDrivenSimulator::reserve_arc(std::size_t samples, std::size_t events) {
  impl_->arc.reserve(impl_->arc.size() + samples, impl_->arc.events().size() + events);
}
const EventDrivenSummary& EventDrivenSimulator::summary() const { return impl_->summary; }
const EventDrivenOptions& EventDrivenSimulator::options() const { return impl_->options; }
const HybridAutomaton& EventDrivenSimulator::automaton() const { return impl_->automaton; }

}  // namespace hysim
