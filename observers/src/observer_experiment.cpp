#include "hysim/observers/observer_experiment.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <optional>
#include <stdexcept>

#include "hysim/core/input.hpp"
#include "hysim/core/coupling.hpp"
#include "hysim/core/errors.hpp"
#include "hysim/core/set_valued/loop_transformation.hpp"
#include "hysim/core/set_valued/stick_slip_automaton.hpp"
#include "hysim/observers/lure_observer.hpp"
#include "hysim/observers/pwl_observer.hpp"
#include "hysim/observers/pwl_observer_automaton.hpp"
#include "hysim/observers/sampled_lure_observer.hpp"
#include "hysim/observers/sampled_pwl_observer.hpp"
#include "hysim/solvers/event_driven.hpp"
#include "hysim/solvers/moreau.hpp"

namespace hysim {

std::string_view to_string(ObserverIntegration integration) { return integration == ObserverIntegration::monolithic ? "monolithic" : "sampled"; }

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

void require_vector(const Vector& v, int n, const char* what) {
  if (v.size() != n) throw ArgumentError(fmt::format("{} has {} entries, the plant's state has {}", what, v.size(), n));
  if (!v.allFinite()) throw ArgumentError(fmt::format("{} has a non-finite entry", what));
}

void require_times(double t_end, double h) {
  if (!std::isfinite(t_end) || t_end <= 0.0) throw ArgumentError(fmt::format("t_end must be finite and > 0, got {}", t_end));
  if (!std::isfinite(h) || h <= 0.0) throw ArgumentError(fmt::format("h must be finite and > 0, got {}", h));
  if (h > t_end) throw ArgumentError(fmt::format("h = {} is longer than the run (t_end = {})", h, t_end));
}

void check_pwl_wiring(const PwlExperiment& e) {
  e.plant.validate();
  check_pwl_gains(e.plant, e.gains, "run_pwl_experiment");
  const int n = e.plant.state_dim();
  require_vector(e.x0, n, "x0");
  require_vector(e.xhat0, n, "xhat0");
  if (e.validation_output.rows() != 1 || e.validation_output.cols() != n)
    throw ModelError(fmt::format("run_pwl_experiment: the validation output is {}x{}, expected 1x{}",
                                 e.validation_output.rows(), e.validation_output.cols(), n));
  if (e.plant.mode_of(e.x0) < 0) throw ArgumentError("run_pwl_experiment: x0 lies inside no region of the plant");
  if (e.plant.mode_of(e.xhat0) < 0) throw ArgumentError("run_pwl_experiment: xhat0 lies inside no region of the plant");
  if (e.plant.input_dim() > 0 && !e.input)
    throw ArgumentError(fmt::format("run_pwl_experiment: the plant has {} inputs but no input signal was given",
                                    e.plant.input_dim()));
  check_input_time_scale(e.input_time_scale, "run_pwl_experiment");
  require_times(e.t_end, e.h);
}

void fill_validation(const Matrix& C2, PwlExperimentResult& r) {
  for (std::size_t i = 0; i < r.t.size(); ++i) {
    const double y = (C2 * r.x[i])(0, 0), yhat = (C2 * r.xhat[i])(0, 0);
    r.y_validation.push_back(y);
    r.yhat_validation.push_back(yhat);
    r.e_o.push_back(yhat - y);
  }
  r.settling_time_s = settling_time(r.t, r.e_o, 0.01);
}

PwlExperimentResult run_pwl_monolithic(const PwlExperiment& e) {
  const CoupledAutomaton coupled = couple_pwl_plant_and_observer(e.plant, e.gains);
  const CouplingLayout& layout = coupled.layout;
  const std::size_t plant = layout.index("plant"), observer = layout.index("observer");
  Vector z0(layout.state_dim(plant) + layout.state_dim(observer));
  layout.state(z0, plant) = e.x0;
  layout.state(z0, observer) = e.xhat0;
  // The start mode follows from the stacked state under the input (HybridAutomaton's initial-mode
  // rule), not from the regions alone: a state on a switching plane starts in the mode its flow
  // moves into, which for the beam at rest is decided by u'(0) (mode2), not by H^T x0 = 0 (mode1).
  Context ctx = coupled.automaton.make_context(z0, 0.0, e.input, e.input ? e.input_time_scale : 0.0);
  EventDrivenOptions options;
  options.t_end = e.t_end;
  options.rtol = e.rtol;
  options.atol = e.atol;
  options.output_interval = e.h;
  HybridArc arc;
  const EventDrivenSummary run = simulate_event_driven(coupled.automaton, ctx, options, arc);
  if (!run.ok()) throw std::runtime_error("run_pwl_experiment (monolithic): " + run.brief_report());
  PwlExperimentResult r;
  r.solver_report = run.brief_report();
  Vector z;
  for (std::size_t i = 0; i < arc.size(); ++i) {
    z = arc.state(i);
    r.t.push_back(arc.time(i));
    r.x.emplace_back(layout.state(z, plant));
    r.xhat.emplace_back(layout.state(z, observer));
    r.error_mode.push_back(arc.mode_names().at(arc.mode(i)));
  }
  r.mode_time_s = mode_durations(arc);
  for (std::size_t k = 0; k < arc.events().size(); ++k) {
    const std::optional<std::size_t> who = layout.component_of_event_label(arc.event_label(k));
    if (who == plant) {
      r.plant_switch_times.push_back(arc.events()[k].time);
    } else if (who == observer) {
      r.observer_switch_times.push_back(arc.events()[k].time);
    }
  }
  r.plant_switches = static_cast<long>(r.plant_switch_times.size());
  r.observer_switches = static_cast<long>(r.observer_switch_times.size());
  return r;
}

PwlExperimentResult run_pwl_sampled(const PwlExperiment& e) {
  const HybridAutomaton plant = to_hybrid_automaton(e.plant);
  // The mode the flow moves into, as above.
  Context ctx = plant.make_context(e.x0, 0.0, e.input, e.input ? e.input_time_scale : 0.0);
  EventDrivenOptions options;
  options.t_end = e.t_end;
  options.rtol = e.rtol;
  options.atol = e.atol;
  EventDrivenSimulator sim(plant, std::move(ctx), options);
  SampledPwlObserver observer(e.plant, e.gains, e.h);
  SampledObserverState state = observer.make_state(e.xhat0);
  const long samples = std::lround(std::floor(e.t_end / e.h + 1e-9));
  Vector u = Vector::Zero(e.plant.input_dim());
  PwlExperimentResult r;
  for (long k = 0;; ++k) {
    const double t = static_cast<double>(k) * e.h;  // never accumulated
    const Vector x = sim.context().state();
    r.t.push_back(t);
    r.x.push_back(x);
    r.xhat.push_back(state.xhat);
    // The plant's mode is the simulation's (a state on a plane is in the mode it moves into).
    const std::string observer_mode = e.plant.mode_name(static_cast<int>(state.mode));
    const std::string_view modes[] = {plant.mode(sim.context().mode()).name, observer_mode};
    const std::string pair = product_mode_name(modes);
    r.error_mode.push_back(pair);
    if (k == samples) break;
    r.mode_time_s[pair] += e.h;
    if (e.input) e.input(t, u);
    const long before = state.mode_switches;
    observer.step(state, e.plant.C * x, u);
    if (state.mode_switches != before) r.observer_switch_times.push_back(state.t);
    const EventDrivenSummary& run = sim.advance_to(static_cast<double>(k + 1) * e.h);
    if ((run.termination != Termination::not_run && run.termination != Termination::reached_end_time) || !sim.context().state().allFinite())
      throw std::runtime_error("run_pwl_experiment (sampled): " + run.brief_report());
  }
  for (const EventRecord& event : sim.arc().events()) r.plant_switch_times.push_back(event.time);
  r.plant_switches = static_cast<long>(sim.arc().events().size());
  r.observer_switches = state.mode_switches;
  r.solver_report = sim.summary().brief_report();
  return r;
}

void check_lure_wiring(const LureExperiment& e) {
  e.plant.validate();
  const int n = e.plant.state_dim();
  require_vector(e.x0, n, "x0");
  require_vector(e.xhat0, n, "xhat0");
  if (e.input.size() != e.plant.input_dim() || !e.input.allFinite())
    throw ArgumentError(fmt::format("run_lure_experiment: the input has {} entries (finite), the plant has {}",
                                    e.input.size(), e.plant.input_dim()));
  if (e.record_every < 1) throw ArgumentError("run_lure_experiment: record_every must be >= 1");
  require_times(e.t_end, e.h);
}

// e'e against the certified bound at every sample, the same for both kinds of experiment. The
// floor 1e-24 e'e(0) keeps rounding of an error already ~1e-12 of its start from counting.
template <class Result>
void check_bound(const ExponentialBound& bound, const Vector& x0, const Vector& xhat0, Result& r) {
  const double e0 = (x0 - xhat0).squaredNorm();
  const bool have_bound = bound.prefactor > 0.0 && bound.rate > 0.0;
  r.bound_holds = have_bound;
  for (std::size_t i = 0; i < r.t.size(); ++i) {
    const double ee = (r.x[i] - r.xhat[i]).squaredNorm();
    r.error_norm_sq.push_back(ee);
    const double b = have_bound ? bound.squared_error_bound(e0, r.t[i]) : std::numeric_limits<double>::quiet_NaN();
    r.bound.push_back(b);
    if (have_bound) {
      r.max_bound_ratio = std::max(r.max_bound_ratio, ee / (b + 1e-24 * e0));
      if (ee > b + 1e-24 * e0) r.bound_holds = false;
    }
  }
}

void finish_lure(const LureExperiment& e, LureExperimentResult& r) {
  const double e0 = (e.x0 - e.xhat0).squaredNorm();
  check_bound(e.bound, e.x0, e.xhat0, r);
  for (std::size_t i = 0; i < r.t.size(); ++i) {
    const double ee = r.error_norm_sq[i];
    if (e.printed_bound.prefactor > 0.0 && ee > e.printed_bound.squared_error_bound(e0, r.t[i]) + 1e-24 * e0 &&
        !r.printed_bound_exceeded) {
      r.printed_bound_exceeded = true;
      r.printed_bound_first_exceeded_at = r.t[i];
    }
  }
}

LureExperimentResult run_lure_monolithic(const LureExperiment& e, const LoopTransformation& loop) {
  const LurePlantAndObserver joint = plant_and_observer(LureObserver(loop.inclusion, e.L, e.K));
  MoreauState state = make_moreau_state(joint.inclusion, joint.stack(e.x0, e.xhat0), 0.0, constant_input(e.input));
  MoreauOptions options;
  options.h = e.h;
  options.t_end = e.t_end;
  options.record_every = e.record_every;
  HybridArc arc;
  const MoreauSummary run = simulate_moreau(joint.inclusion, state, options, arc);
  if (!run.ok()) throw std::runtime_error("run_lure_experiment (monolithic): " + run.brief_report());
  LureExperimentResult r;
  r.solver_report = run.brief_report();
  const int n = e.plant.state_dim();
  for (std::size_t i = 0; i < arc.size(); ++i) {
    // A phase change adds a sample at the same time; keep one sample per time.
    if (!r.t.empty() && arc.time(i) == r.t.back()) continue;
    r.t.push_back(arc.time(i));
    r.x.emplace_back(arc.state(i).head(n));
    r.xhat.emplace_back(arc.state(i).tail(n));
  }
  r.stick_slip = last_stick_slip_cycle(arc, joint.inclusion.map.component(0), 0, ',');  // the plant's first contact
  // The joint map's first l components are the plant's contacts, the next l the observer's.
  const int l = e.plant.multiplier_dim();
  for (std::size_t k = 0; k < arc.events().size(); ++k) {
    const int contact = joint.inclusion.map.component_of_event_label(arc.event_label(k));
    if (contact >= 0) ++(contact < l ? r.plant_switches : r.observer_switches);
  }
  return r;
}

LureExperimentResult run_lure_sampled(const LureExperiment& e, const LoopTransformation& loop) {
  if (e.plant.multiplier_dim() != 1)
    throw ModelError("run_lure_experiment (sampled): the plant's exact stick/slip automaton needs l = 1; use monolithic");
  // LureExperiment::input is a constant u by type, so the plant's v = H x + D u moves only with x
  // and the automaton's lambda_req is exact also with a feedthrough D != 0 (the belt's v = xdot - v_dr).
  const HybridAutomaton plant = make_stick_slip_automaton(e.plant);
  Context ctx = plant.make_context(e.x0, 0.0, constant_input(e.input));
  EventDrivenOptions options;
  options.t_end = e.t_end;
  options.rtol = e.rtol;
  options.atol = e.atol;
  EventDrivenSimulator sim(plant, std::move(ctx), options);
  SampledLureObserver observer(LureObserver(loop.inclusion, e.L, e.K), e.h);
  SampledObserverState state = observer.make_state(e.xhat0, e.plant.system.C * e.x0, e.input);
  const long samples = std::lround(std::floor(e.t_end / e.h + 1e-9));
  LureExperimentResult r;
  for (long k = 0;; ++k) {
    const Vector x = sim.context().state();
    if (k % e.record_every == 0 || k == samples) {
      r.t.push_back(static_cast<double>(k) * e.h);
      r.x.push_back(x);
      r.xhat.push_back(state.xhat);
    }
    if (k == samples) break;
    const SampledLureStepReport step = observer.step(state, e.plant.system.C * x, e.input);
    if (!step.converged)
      throw std::runtime_error(fmt::format("run_lure_experiment (sampled): the observer's step at t = {} did not converge",
                                           state.t));
    const EventDrivenSummary& run = sim.advance_to(static_cast<double>(k + 1) * e.h);
    if ((run.termination != Termination::not_run && run.termination != Termination::reached_end_time) || !sim.context().state().allFinite())
      throw std::runtime_error("run_lure_experiment (sampled): " + run.brief_report());
  }
  r.stick_slip = last_stick_slip_cycle(sim.arc(), e.plant.map.component(0));
  r.plant_switches = static_cast<long>(sim.arc().events().size());
  r.observer_switches = state.mode_switches;
  r.solver_report = sim.summary().brief_report();
  return r;
}

}  // namespace

PwlExperimentResult run_pwl_experiment(const PwlExperiment& experiment) {
  check_pwl_wiring(experiment);
  const auto start = Clock::now();
  PwlExperimentResult r =
      experiment.integration == ObserverIntegration::monolithic ? run_pwl_monolithic(experiment) : run_pwl_sampled(experiment);
  fill_validation(experiment.validation_output, r);
  check_bound(experiment.bound, experiment.x0, experiment.xhat0, r);
  r.wall_time_s = seconds_since(start);
  return r;
}

LureExperimentResult run_lure_experiment(const LureExperiment& experiment) {
  check_lure_wiring(experiment);
  const auto start = Clock::now();
  const LoopTransformation loop = loop_transform(experiment.plant);
  if (!loop.monotone()) throw ModelError("run_lure_experiment: the loop transformation left the map non-monotone:\n" + loop.report());
  LureExperimentResult r = experiment.integration == ObserverIntegration::monolithic ? run_lure_monolithic(experiment, loop)
                                                                       : run_lure_sampled(experiment, loop);
  r.loop_slope = loop.m.size() > 0 ? loop.m[0] : 0.0;
  finish_lure(experiment, r);
  r.wall_time_s = seconds_since(start);
  return r;
}

double LureExperimentResult::error_norm_sq_at(double time) const {
  // A run whose horizon is not a multiple of its step ends up to one step before t_end: within one
  // sample interval of the ends, the nearest sample answers.
  const double last_step = t.size() > 1 ? t[t.size() - 1] - t[t.size() - 2] : 0.0;
  if (t.empty() || time < t.front() - 1e-12 || time > t.back() + last_step + 1e-12)
    return std::numeric_limits<double>::quiet_NaN();
  std::size_t best = 0;
  for (std::size_t i = 1; i < t.size(); ++i)
    if (std::abs(t[i] - time) < std::abs(t[best] - time)) best = i;
  return error_norm_sq[best];
}

}  // namespace hysim
