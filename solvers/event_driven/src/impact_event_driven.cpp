// Event-driven impacts (impact_event_driven.hpp): the flow with the held contacts, the impact
// and acceleration-level contact problems, Zeno completion, and the step loop on CVODE.
#include "hysim/solvers/impact_event_driven.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <limits>
#include <string>
#include <unordered_map>

#include "crossing.hpp"
#include "cvode_integrator.hpp"
#include "impact_model.hpp"
#include "hysim/core/errors.hpp"
#include "hysim/core/complementarity/lcp.hpp"
#include "output_grid.hpp"
#include "run_summary.hpp"
#include "zeno_ring.hpp"

namespace hysim {

Vector ImpactState::x() const {
  Vector x(q.size() + v.size());
  x << q, v;
  return x;
}

std::string ImpactOptions::validate() const {
  std::string problems;
  if (zeno_impacts < 4) problems += fmt::format("ImpactOptions: zeno_impacts must be >= 4, got {}\n", zeno_impacts);
  if (!(zeno_time_tolerance > 0.0 && zeno_time_tolerance < 1e-2))
    problems += fmt::format("ImpactOptions: zeno_time_tolerance must be in (0, 1e-2), got {}\n", zeno_time_tolerance);
  if (!(zeno_skip_height >= 0.0) || !std::isfinite(zeno_skip_height))
    problems += fmt::format("ImpactOptions: zeno_skip_height must be finite and >= 0, got {}\n", zeno_skip_height);
  if (max_held_contacts < 0) problems += fmt::format("ImpactOptions: max_held_contacts must be >= 0 (0: no limit), got {}\n", max_held_contacts);
  if (!problems.empty()) problems.pop_back();
  return problems;
}

namespace {

void refuse_impact_options(const EventDrivenOptions& options) {
  const EventDrivenOptions defaults;
  std::string problems;
  if (options.event_time_tolerance > 0.0) problems += "event_time_tolerance > 0: CVODE locates the roots to its own tolerance\n";
  if (options.guard_zero_band != defaults.guard_zero_band) problems += "guard_zero_band: the impact solver has no zero band\n";
  if (options.invariant_tolerance != defaults.invariant_tolerance) problems += "invariant_tolerance: the impact solver has no mode invariants\n";
  if (!problems.empty()) throw ArgumentError("ImpactEventDriven: options it cannot carry out:\n" + problems.substr(0, problems.size() - 1));
}

}  // namespace

namespace detail {

// The last impacts of one contact: times and approach speeds, oldest first.
struct ImpactHistory {
  std::vector<double> t, speed;
  void push(double time, double s, std::size_t capacity) {
    if (t.size() == capacity) {
      t.erase(t.begin());
      speed.erase(speed.begin());
    }
    t.push_back(time);
    speed.push_back(s);
  }
};

}  // namespace detail

struct ImpactEventDriven::Impl final : detail::ImpactModel {
  EventDrivenOptions options;
  ImpactOptions impact;

  // The run.
  std::unique_ptr<detail::CvodeIntegrator> cvode;
  detail::ZenoRing zeno;
  detail::OutputGrid outputs;
  std::vector<detail::ImpactHistory> history;
  std::vector<ZenoAccumulation> accumulations;
  long impacts = 0;
  std::string mode_name;
  std::unordered_map<std::string, ModeId> modes;
  std::vector<std::size_t> label_impact, label_close, label_open;
  int pending_contact = -1;  // a Zeno completion under way: held until its t_inf
  double pending_t_inf = 0.0;
  long pending_impacts = 0;
  std::vector<long> impact_count;  // per contact, this run
  int interior_checks = kDefaultInteriorGuardChecks;
  Vector scan_state, g_before, g_after;
  double scan_time = 0.0;
  double pending_ratio = 0.0, pending_last = 0.0, pending_height = 0.0, pending_spread = 0.0;
  // Event work space, sized once (an event allocates nothing).
  Vector before_state, approach_speeds;
  std::vector<ContactPhase> old_phases, now_phases, step_phases;
  std::vector<int> touched_contacts, resting_contacts, rebounding_contacts, no_candidates, directions;

  Impl(const LinearMechanicalSystem& s, EventDrivenOptions o, ImpactOptions io)
      : ImpactModel(s), options(std::move(o)), impact(io), zeno(options.zeno_events, options.zeno_window) {
    interior_checks = options.interior_guard_checks.value_or(kDefaultInteriorGuardChecks);
    before_state.setZero(2 * n);
    approach_speeds.setZero(c);
    for (auto* v : {&old_phases, &now_phases, &step_phases}) v->assign(static_cast<std::size_t>(c), ContactPhase::free);
    for (auto* v : {&touched_contacts, &resting_contacts, &rebounding_contacts, &no_candidates}) v->reserve(static_cast<std::size_t>(c));
    directions.assign(static_cast<std::size_t>(c), -1);
    scan_state.setZero(2 * n);
    g_before.setZero(c);
    g_after.setZero(c);
  }

  // ---- recording -------------------------------------------------------------------------------

  ModeId mode_of(HybridArc& arc) {
    append_contact_phase_name(sys, phases, mode_name);
    if (const auto it = modes.find(mode_name); it != modes.end()) return it->second;
    const ModeId id = arc.add_mode(mode_name);
    modes.emplace(mode_name, id);
    return id;
  }

  struct Run {
    HybridArc& arc;
    double t;
    int j;
    ModeId mode;
  };

  void record(Run& r, std::size_t label, ConstVectorRef before) {
    const ModeId to = mode_of(r.arc);
    const std::size_t size = r.arc.size();
    if (size == 0 || r.arc.time(size - 1) != r.t || r.arc.jump_index(size - 1) != r.j) r.arc.add_sample(r.t, r.j, r.mode, before);
    r.arc.add_event(r.t, r.j, r.mode, to, label, before, x);
    ++r.j;
    r.arc.add_sample(r.t, r.j, to, x);
    r.mode = to;
  }

  // Records the phase changes between `old` and the current phases, in contact order.
  void record_phase_changes(Run& r, const std::vector<ContactPhase>& old, ConstVectorRef before) {
    std::vector<ContactPhase>& now = now_phases;
    std::vector<ContactPhase>& step = step_phases;
    now = phases;  // capacities reused: no allocation once sized
    step = old;
    bool first = true;
    for (int i = 0; i < c; ++i) {
      const auto ui = static_cast<std::size_t>(i);
      if (now[ui] == old[ui]) continue;
      step[ui] = now[ui];
      phases = step;
      record(r, now[ui] == ContactPhase::contact ? label_close[ui] : label_open[ui], first ? before : ConstVectorRef(x));
      first = false;
    }
    phases = now;
  }

  // ---- events ----------------------------------------------------------------------------------

  // Zeno completion check after an impact of contact i at time t (approach speed `speed`), at the
  // post-impact state x: the last intervals and speeds geometric with one ratio, the contact
  // pushed into by the free motion (a_n > 0), and the first bounce the completion would skip no
  // higher than zeno_skip_height.
  bool accumulating(int i, double t, double speed, double& t_inf, double& ratio, double& skipped_height, double& spread) {
    detail::ImpactHistory& h = history[static_cast<std::size_t>(i)];
    h.push(t, speed, static_cast<std::size_t>(impact.zeno_impacts));
    if (!impact.complete_zeno || static_cast<int>(h.t.size()) < impact.zeno_impacts) return false;
    // The accumulation time each triple of successive impacts predicts; they must agree.
    const std::size_t k = h.t.size();
    double lowest = INFINITY, highest = -INFINITY;
    for (std::size_t a = 2; a < k; ++a) {
      const double interval = h.t[a] - h.t[a - 1];
      const double rho = interval / (h.t[a - 1] - h.t[a - 2]);
      const double speed_ratio = h.speed[a] / h.speed[a - 1];
      if (!(rho > 0.0 && rho < 1.0) || !(speed_ratio > 0.0 && speed_ratio < 1.0)) return false;
      if (std::abs(speed_ratio - rho) > 1e-3 * rho) return false;  // the speeds decay as the intervals do
      const double estimate = h.t[a] + interval * rho / (1.0 - rho);
      lowest = std::min(lowest, estimate);
      highest = std::max(highest, estimate);
      ratio = rho;
      t_inf = estimate;
    }
    spread = highest - lowest;
    if (!(spread <= impact.zeno_time_tolerance * std::max(1.0, std::abs(t_inf)))) return false;
    free_acceleration(t, x.head(n), x.tail(n));
    const double pushed = -sys.W.col(i).dot(a_free);  // the free motion's acceleration into the contact
    if (!(pushed > 0.0)) return false;
    const double rebound = ratio * speed;
    skipped_height = rebound * rebound / (2.0 * pushed);
    if (skipped_height > impact.zeno_skip_height) return false;
    return std::isfinite(t_inf) && t_inf > t;
  }

  // A free contact's gap reached zero: the impact problem on every contact at g = 0 that is held
  // or approaching, then the phases of those that end at U = 0. False with `why` on failure.
  bool handle_impact(Run& r, std::string& why) {
    Vector& before = before_state;
    before = x;
    std::vector<ContactPhase>& old = old_phases;
    old = phases;
    const double gap_tol = gap_tolerance();
    subset.clear();
    double speed_scale = 0.0;
    for (int i = 0; i < c; ++i) {
      const double g = sys.W.col(i).dot(x.head(n)) + sys.g0[i];
      const double U = sys.W.col(i).dot(x.tail(n));
      const bool is_held = phases[static_cast<std::size_t>(i)] == ContactPhase::contact;
      if (is_held || (std::abs(g) <= gap_tol && U <= 0.0)) {
        subset.push_back(i);
        speed_scale = std::max(speed_scale, std::abs(U));
      }
    }
    if (subset.empty()) return true;  // a root that is no longer an approach (grazing from above)
    for (std::size_t a = 0; a < subset.size(); ++a) {
      const int i = subset[a];
      const double U = sys.W.col(i).dot(x.tail(n));
      b_sub[static_cast<Eigen::Index>(a)] = (1.0 + sys.restitution[i]) * U;
    }
    std::vector<int>& touched = touched_contacts;
    touched = subset;
    if (!solve_subset(why)) return false;
    Vector& U_minus = approach_speeds;  // sized c once; the first touched.size() entries used
    for (std::size_t a = 0; a < touched.size(); ++a) U_minus[static_cast<Eigen::Index>(a)] = sys.W.col(touched[a]).dot(x.tail(n));
    for (std::size_t a = 0; a < touched.size(); ++a) x.tail(n) += MinvW.col(touched[a]) * z_sub[static_cast<Eigen::Index>(a)];
    // Newton's law holds exactly where it can be written exactly: a contact along one coordinate
    // that took an impulse leaves with v_j+ = -e v_j- (the sum above leaves an ulp or two).
    for (std::size_t a = 0; a < touched.size(); ++a) {
      const int i = touched[a];
      const int j = single_coordinate[static_cast<std::size_t>(i)];
      if (j >= 0 && z_sub[static_cast<Eigen::Index>(a)] > 0.0) x[n + j] = -sys.restitution[i] * before[n + j];
    }
    // Rebounds are impacts; contacts that end at U = 0 are sorted at the acceleration level.
    std::vector<int>& resting = resting_contacts;
    std::vector<int>& rebounding = rebounding_contacts;
    resting.clear();
    rebounding.clear();
    const double tolerance = velocity_tolerance(speed_scale);
    for (std::size_t a = 0; a < touched.size(); ++a) {
      const int i = touched[a];
      if (const int j = single_coordinate[static_cast<std::size_t>(i)]; j >= 0) x[j] = -sys.g0[i] / sys.W(j, i);  // on the gap exactly
      if (sys.W.col(i).dot(x.tail(n)) > tolerance) {
        rebounding.push_back(i);
      } else {
        resting.push_back(i);
        pin(i);
      }
    }
    // One event per rebound of a free contact (x- the state before the impact for the first).
    bool first = true;
    int completing = -1;
    double t_inf = 0.0, ratio = 0.0, skipped = 0.0, spread = 0.0;
    for (std::size_t a = 0; a < touched.size(); ++a) {
      const int i = touched[a];
      const auto ui = static_cast<std::size_t>(i);
      if (old[ui] == ContactPhase::contact || std::find(rebounding.begin(), rebounding.end(), i) == rebounding.end()) continue;
      ++impacts;
      ++impact_count[ui];
      record(r, label_impact[ui], first ? ConstVectorRef(before) : ConstVectorRef(x));
      first = false;
      if (completing < 0 && accumulating(i, r.t, -U_minus[static_cast<Eigen::Index>(a)], t_inf, ratio, skipped, spread)) completing = i;
    }
    // Then the phase changes: held contacts pushed off, resting ones sorted by their forces.
    for (int i : rebounding) phases[static_cast<std::size_t>(i)] = ContactPhase::free;
    if (!sort_contacts(r.t, resting, why)) return false;
    record_phase_changes(r, old, first ? ConstVectorRef(before) : ConstVectorRef(x));
    if (completing >= 0 && pending_contact < 0 && t_inf < options.t_end) try_completion(r, completing, t_inf, ratio, skipped, spread);
    return true;
  }

  // Zeno completion: project contact i onto U_i = 0 and hold it, if the contact problem then
  // gives it a force; the run integrates to t_inf with it held and records the change there.
  void try_completion(Run& r, int i, double t_inf, double ratio, double skipped_height, double spread) {
    const Vector saved = x;  // rare (a completion), allowed to allocate
    const std::vector<ContactPhase> saved_phases = phases;
    pin(i);
    std::string why;
    if (!sort_contacts(r.t, std::vector<int>{i}, why) || phases[static_cast<std::size_t>(i)] != ContactPhase::contact ||
        phases != with_held(saved_phases, i)) {
      x = saved;  // not held there (the force pulls it away), or it would change others: no completion
      phases = saved_phases;
      return;
    }
    pending_contact = i;
    pending_t_inf = t_inf;
    pending_last = r.t;
    pending_ratio = ratio;
    pending_height = skipped_height;
    pending_spread = spread;
    pending_impacts = impact_count[static_cast<std::size_t>(i)];
  }

  static std::vector<ContactPhase> with_held(std::vector<ContactPhase> phases, int i) {
    phases[static_cast<std::size_t>(i)] = ContactPhase::contact;
    return phases;
  }

  // A held contact's force reached zero: re-sort the held contacts.
  bool handle_release(Run& r, std::string& why) {
    Vector& before = before_state;
    before = x;
    std::vector<ContactPhase>& old = old_phases;
    old = phases;
    no_candidates.clear();
    if (!sort_contacts(r.t, no_candidates, why)) return false;
    record_phase_changes(r, old, before);
    return true;
  }

  // Samples the root functions inside the last CVODE step (ta, tb]; on a falling crossing sets
  // `contact`, scan_time and scan_state to the earliest one. False if the dense output failed.
  bool scan_step(double ta, double tb, int& contact, detail::RunStop& stop) {
    contact = -1;
    if (!(tb > ta)) return true;
    if (!detail::interpolate_or_stop(*cvode, ta, scan_state, stop)) return false;
    roots(ta, scan_state, g_before);
    double t_prev = ta;
    for (int k = 1; k <= interior_checks + 1; ++k) {
      const double tk = k == interior_checks + 1 ? tb : ta + (tb - ta) * k / (interior_checks + 1);
      if (!detail::interpolate_or_stop(*cvode, tk, scan_state, stop)) return false;
      roots(tk, scan_state, g_after);
      for (int i = 0; i < c; ++i)
        if (g_before[i] > 0.0 && g_after[i] < 0.0) {
          contact = i;
          break;
        }
      if (contact >= 0) {
        // Bisection on the dense output between t_prev and tk for contact's root.
        double lo = t_prev, hi = tk;
        for (int it = 0; it < 200 && hi - lo > 4.0 * std::numeric_limits<double>::epsilon() * std::max(1.0, std::abs(hi)); ++it) {
          const double mid = 0.5 * (lo + hi);
          if (!detail::interpolate_or_stop(*cvode, mid, scan_state, stop)) return false;
          roots(mid, scan_state, g_after);
          (g_after[contact] > 0.0 ? lo : hi) = mid;
        }
        scan_time = hi;
        if (!detail::interpolate_or_stop(*cvode, hi, scan_state, stop)) return false;
        return true;
      }
      g_before = g_after;
      t_prev = tk;
    }
    return true;
  }

  // A free contact at g = 0 (to the gap tolerance) moving in, or -1.
  int approaching_contact() const {
    const double gap_tol = gap_tolerance();
    for (int i = 0; i < c; ++i) {
      if (phases[static_cast<std::size_t>(i)] == ContactPhase::contact) continue;
      const double g = sys.W.col(i).dot(x.head(n)) + sys.g0[i];
      const double U = sys.W.col(i).dot(x.tail(n));
      if (std::abs(g) <= gap_tol && U < -velocity_tolerance(x.tail(n).cwiseAbs().maxCoeff())) return i;
    }
    return -1;
  }

  // A free contact inside its obstacle by more than the gap tolerance, or -1.
  int penetrating_contact() const {
    const double gap_tol = gap_tolerance();
    for (int i = 0; i < c; ++i)
      if (phases[static_cast<std::size_t>(i)] == ContactPhase::free && sys.W.col(i).dot(x.head(n)) + sys.g0[i] < -gap_tol) return i;
    return -1;
  }

  // ---- the run ---------------------------------------------------------------------------------

  void restart(double t, double t_stop, double max_step) {
    set_held_operators();
    cvode->restart(t, x, directions.data(), true, t_stop, max_step);
  }

  EventDrivenSummary run(ImpactState& state, HybridArc& arc);
};

EventDrivenSummary ImpactEventDriven::Impl::run(ImpactState& state, HybridArc& arc) {
  const auto wall0 = std::chrono::steady_clock::now();
  if (state.q.size() != n || state.v.size() != n || static_cast<int>(state.phases.size()) != c)
    throw ArgumentError(fmt::format("ImpactEventDriven::run: the state is not of this system ({} dofs, {} contacts): make it with make_state", n, c));
  if (options.t_end < state.t) throw ArgumentError(fmt::format("ImpactEventDriven::run: t_end = {} is before the state's time {}", options.t_end, state.t));
  check_input_time_scale(state.input_time_scale, "ImpactEventDriven::run");
  if (arc.state_dim() != 2 * n) {
    if (!arc.empty()) throw ArgumentError("ImpactEventDriven::run: the arc holds samples of another system");
    arc.reset({}, 2 * n);
  }
  input = &state.input;
  callback_error = nullptr;
  outputs.prepare("ImpactEventDriven", state.t, options);
  zeno.clear();
  modes.clear();
  history.assign(static_cast<std::size_t>(c), {});
  impact_count.assign(static_cast<std::size_t>(c), 0);
  accumulations.clear();
  impacts = 0;
  pending_contact = -1;
  label_impact.resize(static_cast<std::size_t>(c));
  label_close.resize(static_cast<std::size_t>(c));
  label_open.resize(static_cast<std::size_t>(c));
  for (int i = 0; i < c; ++i) {
    label_impact[static_cast<std::size_t>(i)] = arc.add_label(contact_event_label(sys, i, ContactEvent::impact));
    label_close[static_cast<std::size_t>(i)] = arc.add_label(contact_event_label(sys, i, ContactEvent::closes));
    label_open[static_cast<std::size_t>(i)] = arc.add_label(contact_event_label(sys, i, ContactEvent::opens));
  }
  x << state.q, state.v;
  phases = state.phases;
  double max_step = options.max_step;
  if (m > 0 && state.input_time_scale > 0.0) max_step = max_step > 0.0 ? std::min(max_step, state.input_time_scale) : state.input_time_scale;

  EventDrivenSummary summary = detail::fresh_summary();
  summary.method_used = options.method;
  summary.jacobian_used = true;
  detail::RunStop stop(summary);
  Run r{arc, state.t, state.jump_index, mode_of(arc)};
  if (arc.empty() || arc.time(arc.size() - 1) != r.t) arc.add_sample(r.t, r.j, r.mode, x);
  set_held_operators();
  if (!cvode) cvode = std::make_unique<detail::CvodeIntegrator>(2 * n, c, options, *this, r.t, x);
  const detail::CvodeStats before = cvode->stats();
  const double t_end = options.t_end;
  std::string why;
  // A contact that starts at g = 0 moving in is an impact now: CVODE does not report a root that
  // is zero at its initial point.
  if (approaching_contact() >= 0 && !handle_impact(r, why)) stop.stop(Termination::solver_failure, fmt::format("at t = {}: {}", r.t, why));
  auto stop_time = [&] { return pending_contact >= 0 ? std::min(pending_t_inf, t_end) : t_end; };
  restart(r.t, stop_time(), max_step);
  detail::ProgressReporter progress(options);
  long steps_taken = 0;
  Vector sample(2 * n);
  while (r.t < t_end - detail::end_tolerance(t_end) && !stop.stopped()) {
    if (steps_taken >= options.max_steps) {
      stop.stop(Termination::solver_failure, fmt::format("max_steps = {} CVODE steps reached", options.max_steps));
      break;
    }
    double t_new = r.t;
    const auto outcome = cvode->step(stop_time(), t_new);
    ++steps_taken;
    if (callback_error) {
      stop.stop(Termination::solver_failure, "a model function threw");
      break;
    }
    if (outcome == detail::CvodeIntegrator::StepOutcome::failed) {
      stop.stop(Termination::solver_failure, cvode->failure());
      break;
    }
    x = cvode->state();
    if (!x.allFinite()) {
      r.t = t_new;
      stop.stop(Termination::non_finite_state, fmt::format("the state is not finite at t = {}", r.t));
      break;
    }
    bool root = outcome == detail::CvodeIntegrator::StepOutcome::root_found;
    // The in-step scan: a gap or a held force that dips below zero and back inside one step has
    // no sign change at the step ends, so CVODE cannot see it; the dense output is sampled at
    // interior_checks points and the first crossing found is located by bisection on it.
    int scanned = -1;
    if (!root && interior_checks > 0 && !(pending_contact >= 0)) {
      if (!scan_step(r.t, t_new, scanned, stop)) break;
      if (scanned >= 0) {
        t_new = scan_time;
        x = scan_state;
        ++summary.interior_crossings;
      }
    }
    // The safety net: a free contact may not end a step inside its obstacle unless CVODE found
    // its root there (two crossings in one step, or a start on the gap CVODE did not see).
    if (const int missed = root ? -1 : penetrating_contact(); missed >= 0) {
      r.t = t_new;
      stop.stop(Termination::solver_failure,
                fmt::format("at t = {}: contact {} is penetrated by {:.3g} without an impact being found (an impact missed inside a CVODE "
                            "step): bound the step with max_step",
                            r.t, sys.contact_name(missed), -(sys.W.col(missed).dot(x.head(n)) + sys.g0[missed])));
      break;
    }
    const bool completion = pending_contact >= 0 && t_new >= pending_t_inf - detail::end_tolerance(pending_t_inf);
    const ModeId q = r.mode;
    const bool skipping = pending_contact >= 0;  // inside an accumulation: no samples (see header)
    const bool written = outputs.write(r.t, t_new, root || completion, [&](double t, bool at_end) {
      if (skipping) return true;
      if (at_end) {
        arc.add_sample(t, r.j, q, x);
        return true;
      }
      if (!detail::interpolate_or_stop(*cvode, t, sample, stop)) return false;
      arc.add_sample(t, r.j, q, sample);
      return true;
    });
    if (!written) break;
    r.t = t_new;
    progress.step(r.t, r.j, steps_taken);
    if (scanned >= 0) root = true;
    if (!root && !completion) {
      if (options.record_every_step && !skipping) arc.add_sample(r.t, r.j, q, x);
      continue;
    }
    if (completion) {
      // The accumulation is complete: the contact is held from t_inf.
      const int i = pending_contact;
      pending_contact = -1;
      r.t = pending_t_inf;
      record(r, label_close[static_cast<std::size_t>(i)], x);
      accumulations.push_back({.contact = i, .t_inf = pending_t_inf, .t_last_impact = pending_last, .impacts = pending_impacts,
                               .ratio = pending_ratio, .skipped_height = pending_height, .spread = pending_spread});
      history[static_cast<std::size_t>(i)] = {};
    } else {
      const std::vector<int>& flags = cvode->roots_found();
      bool any_gap = false, any_force = false;
      for (int i = 0; i < c; ++i) {
        if (scanned >= 0 ? i != scanned : !flags[static_cast<std::size_t>(i)]) continue;
        (phases[static_cast<std::size_t>(i)] == ContactPhase::contact ? any_force : any_gap) = true;
      }
      if ((any_force && !handle_release(r, why)) || (any_gap && !handle_impact(r, why))) {
        stop.stop(Termination::solver_failure, fmt::format("at t = {}: {}", r.t, why));
        break;
      }
    }
    // Impacts that the event itself set off (a contact now at g = 0 moving in), at the same t.
    for (int round = 0; round < c + 1 && approaching_contact() >= 0; ++round)
      if (!handle_impact(r, why)) {
        stop.stop(Termination::solver_failure, fmt::format("at t = {}: {}", r.t, why));
        break;
      }
    if (stop.stopped()) break;
    if (impact.max_held_contacts > 0) {
      int held_now = 0;
      for (const ContactPhase p : phases) held_now += p == ContactPhase::contact;
      if (held_now > impact.max_held_contacts) {
        std::string names;
        for (int i = 0; i < c; ++i)
          if (phases[static_cast<std::size_t>(i)] == ContactPhase::contact) names += (names.empty() ? "" : ", ") + sys.contact_name(i);
        stop.stop(Termination::contact_limit, fmt::format("at t = {}: {} contacts held ({}), more than max_held_contacts = {}", r.t, held_now,
                                                          names, impact.max_held_contacts));
        break;
      }
    }
    if (zeno.record(r.t)) {
      ++summary.zeno_stops;
      stop.stop(Termination::zeno,
                zeno.message("event instants", r.t, arc) +
                    "; the impacts did not accumulate geometrically enough to be completed (ImpactOptions::zeno_time_tolerance): "
                    "tighten rtol and atol (the ball needs atol 1e-14) or run Moreau-Jean");
      break;
    }
    if (r.j - state.jump_index >= options.max_jumps) {
      stop.stop(Termination::jump_limit, fmt::format("max_jumps = {} reached at t = {}", options.max_jumps, r.t));
      break;
    }
    restart(r.t, stop_time(), max_step);
  }
  if (!stop.stopped()) stop.reach_end(t_end);
  detail::copy_cvode_stats(cvode->stats(), before, summary);
  summary.t_final = r.t;
  summary.jumps = r.j - state.jump_index;
  detail::add_closing_sample(arc, r.t, r.j, r.mode, x);
  state.t = r.t;
  state.q = x.head(n);
  state.v = x.tail(n);
  state.phases = phases;
  state.jump_index = r.j;
  summary.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  input = nullptr;
  if (callback_error) std::rethrow_exception(std::exchange(callback_error, nullptr));
  return summary;
}

ImpactEventDriven::ImpactEventDriven(const LinearMechanicalSystem& system, EventDrivenOptions options, ImpactOptions impact_options) {
  system.validate();
  if (system.has_friction()) {
    int i = 0;
    while (!(system.friction_of(i) > 0.0)) ++i;
    throw ArgumentError(fmt::format("ImpactEventDriven: contact {} has Coulomb friction (mu = {}), which the event-driven impact solver "
                                    "does not simulate (stick-slip at a held contact is not one of its events): use Moreau-Jean "
                                    "(simulate_moreau_jean; hysim simulate --solver moreau-jean)",
                                    system.contact_name(i), system.friction_of(i)));
  }
  if (const std::string problems = options.validate(); !problems.empty()) throw ArgumentError("ImpactEventDriven: invalid options:\n" + problems);
  if (const std::string problems = impact_options.validate(); !problems.empty()) throw ArgumentError(problems);
  refuse_impact_options(options);
  impl_ = std::make_unique<Impl>(system, std::move(options), impact_options);
}
ImpactEventDriven::~ImpactEventDriven() = default;
ImpactEventDriven::ImpactEventDriven(ImpactEventDriven&&) noexcept = default;
ImpactEventDriven& ImpactEventDriven::operator=(ImpactEventDriven&&) noexcept = default;

ImpactState ImpactEventDriven::make_state(const Vector& q0, const Vector& v0, double t0, InputSignal input, double input_time_scale) const {
  Impl& d = *impl_;
  const LinearMechanicalSystem& sys = d.sys;
  if (q0.size() != d.n || v0.size() != d.n)
    throw ArgumentError(fmt::format("ImpactEventDriven::make_state: q0 has {} and v0 {} entries, the system has {} dofs", q0.size(), v0.size(), d.n));
  if (!q0.allFinite() || !v0.allFinite() || !std::isfinite(t0)) throw ArgumentError("ImpactEventDriven::make_state: t0, q0 and v0 must be finite");
  check_input_time_scale(input_time_scale, "ImpactEventDriven::make_state");
  const double allowed = 1e-9 * std::max(1.0, sys.g0.cwiseAbs().maxCoeff());
  ImpactState s{.t = t0, .q = q0, .v = v0, .phases = std::vector<ContactPhase>(static_cast<std::size_t>(d.c), ContactPhase::free),
                .jump_index = 0, .input = std::move(input), .input_time_scale = input_time_scale};
  std::vector<int> touching;
  for (int i = 0; i < d.c; ++i) {
    const double g = sys.W.col(i).dot(q0) + sys.g0[i];
    if (g < -allowed)
      throw ArgumentError(fmt::format("ImpactEventDriven::make_state: the initial state penetrates contact {} (gap {:.6g} < 0)", sys.contact_name(i), g));
    if (std::abs(g) <= allowed && std::abs(sys.W.col(i).dot(v0)) <= 1e-12 * std::max(1.0, v0.cwiseAbs().maxCoeff())) touching.push_back(i);
  }
  d.x << q0, v0;
  d.phases = s.phases;
  d.input = &s.input;
  std::string why;
  const bool sorted = d.sort_contacts(t0, touching, why);
  d.input = nullptr;
  if (!sorted) throw ArgumentError("ImpactEventDriven::make_state: " + why);
  for (int i = 0; i < d.c; ++i)
    if (d.phases[static_cast<std::size_t>(i)] == ContactPhase::contact) d.pin(i);
  s.phases = d.phases;
  s.q = d.x.head(d.n);
  s.v = d.x.tail(d.n);
  return s;
}

EventDrivenSummary ImpactEventDriven::run(ImpactState& state, HybridArc& arc) { return impl_->run(state, arc); }
const std::vector<ZenoAccumulation>& ImpactEventDriven::accumulations() const { return impl_->accumulations; }
long ImpactEventDriven::impacts() const { return impl_->impacts; }
const LinearMechanicalSystem& ImpactEventDriven::system() const { return impl_->sys; }
const EventDrivenOptions& ImpactEventDriven::options() const { return impl_->options; }

}  // namespace hysim
