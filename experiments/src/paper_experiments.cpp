// Virtual experiments on the paper's beam and rotor and the observers run over their logs.
#include "hysim/experiments/paper_experiments.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <span>
#include <stdexcept>

#include "hysim/core/arc_analysis.hpp"
#include "hysim/core/input.hpp"
#include "hysim/core/errors.hpp"
#include "hysim/core/piecewise_linear_system.hpp"
#include "hysim/core/set_valued/loop_transformation.hpp"
#include "hysim/core/set_valued/stick_slip_automaton.hpp"
#include "hysim/core/set_valued/stribeck_friction.hpp"
#include "hysim/experiments/differentiation.hpp"
#include "hysim/experiments/seeding.hpp"
#include "hysim/experiments/sensors.hpp"
#include "hysim/models/paper_beam.hpp"
#include "hysim/models/paper_rotor.hpp"
#include "hysim/observers/lure_observer.hpp"
#include "hysim/observers/lure_observer_design.hpp"
#include "hysim/observers/pwl_observer_design.hpp"
#include "hysim/core/piecewise_linear_system.hpp"
#include "hysim/observers/sampled_lure_observer.hpp"
#include "hysim/observers/sampled_pwl_observer.hpp"
#include "hysim/solvers/event_driven.hpp"

namespace hysim::experiments {
namespace {

using models::PaperBeam;
using models::RotorParameters;

const std::vector<ParameterBound<PaperBeam>>& beam_parameters() {
  static const std::vector<ParameterBound<PaperBeam>> p{
      {"M_r", &PaperBeam::M_r, 0.0}, {"K_r", &PaperBeam::K_r, 0.0}, {"B_r", &PaperBeam::B_r, 0.0}, {"k_nl", &PaperBeam::k_nl, 0.0}};
  return p;
}

const std::vector<ParameterBound<RotorParameters>>& rotor_parameters() {
  using P = RotorParameters;
  static const std::vector<ParameterBound<P>> p{{"J_u", &P::J_u, 0.0},   {"k_m", &P::k_m, 0.0}, {"b_up", &P::b_up, 0.0},
                                                {"k_theta", &P::k_theta, 0.0}, {"J_l", &P::J_l, 0.0}, {"T_sl", &P::T_sl, 0.0},
                                                {"T_1", &P::T_1, 0.0},   {"T_2", &P::T_2, 0.0}, {"w_1", &P::w_1, 0.0},
                                                {"w_2", &P::w_2, 0.0},   {"b_l", &P::b_l, 0.0}};
  return p;
}

template <class Params>
std::vector<ParameterBound<Params>> bounds_for(const std::vector<ParameterBound<Params>>& known,
                                               const std::vector<std::pair<std::string, double>>& perturb) {
  std::vector<ParameterBound<Params>> out;
  for (const auto& [name, percent] : perturb) {
    auto it = std::find_if(known.begin(), known.end(), [&](const auto& b) { return b.name == name; });
    if (it == known.end()) {
      std::string names;
      for (const auto& b : known) names += (names.empty() ? "" : ", ") + b.name;
      throw ArgumentError(fmt::format("--perturb: unknown parameter '{}' (known: {})", name, names));
    }
    ParameterBound<Params> b = *it;
    b.percent = percent;
    out.push_back(b);
  }
  return out;
}

// The arc's samples as a signal, one per time (the last at each time: after a jump).
Signal arc_signal(const HybridArc& arc) {
  std::vector<std::size_t> keep;
  for (std::size_t i = 0; i < arc.size(); ++i) {
    if (!keep.empty() && arc.time(i) <= arc.time(keep.back())) keep.back() = i;
    else keep.push_back(i);
  }
  Signal s{Vector(static_cast<Eigen::Index>(keep.size())), Matrix(arc.state(0).size(), static_cast<Eigen::Index>(keep.size()))};
  for (std::size_t k = 0; k < keep.size(); ++k) {
    s.time[static_cast<Eigen::Index>(k)] = arc.time(keep[k]);
    s.values.col(static_cast<Eigen::Index>(k)) = arc.state(keep[k]);
  }
  return s;
}

void run_plant(const HybridAutomaton& automaton, Context& ctx, double t_end, double interval, HybridArc& arc) {
  EventDrivenOptions options;
  options.t_end = t_end;
  options.output_interval = interval;
  options.rtol = 1e-10;
  options.atol = 1e-12;
  const EventDrivenSummary run = simulate_event_driven(automaton, ctx, options, arc);
  if (!run.ok()) throw std::runtime_error("the virtual plant's simulation failed: " + run.brief_report());
}

VirtualExperiment beam_experiment(const VirtualExperimentOptions& o) {
  VirtualExperiment out;
  const PaperBeam nominal = models::paper_beam();
  const PaperBeam plant = perturb(nominal, bounds_for(beam_parameters(), o.perturb), stream_seed(o.seed, "plant"),
                                  Deviation::uniform, &out.perturbation);
  const HybridAutomaton automaton = to_hybrid_automaton(PwlSystem::from(plant.system()));
  // The beam at rest is on the plane H^T x = 0; the forcing moves it into mode2, and the
  // automaton's initial-mode rule sees that (choosing mode1 by the region made a switch at 2 us).
  const InputSignal forcing = [&plant](double t, VectorRef u) { u[0] = plant.input(t); };
  Context ctx = automaton.make_context(plant.x0, 0.0, forcing);
  HybridArc arc(automaton.mode_names(), 6);
  run_plant(automaton, ctx, *o.t_end, 1.0 / *o.rate_hz, arc);
  const Signal x = arc_signal(arc);
  Signal y{x.time, Matrix(2, x.samples())};
  y.values.row(0) = plant.C1 * x.values;
  y.values.row(1) = plant.C2 * x.values;
  SensorModel sensor{.rate_hz = *o.rate_hz, .noise_std = Vector::Constant(2, *o.noise_std), .resolution = {}};
  if (*o.resolution > 0.0) sensor.resolution = Vector::Constant(2, *o.resolution);
  const Signal measured = measure(y, sensor, stream_seed(o.seed, "sensors"));
  Signal u{measured.time, Matrix(1, measured.samples())};
  for (Eigen::Index k = 0; k < u.samples(); ++k) u.values(0, k) = plant.input(u.time[k]);
  out.spec = default_log_spec(PaperSystem::beam);
  out.log = log_from_signals(out.spec.columns, u, measured.channel(0), measured.channel(1));
  return out;
}

VirtualExperiment rotor_experiment(const VirtualExperimentOptions& o) {
  VirtualExperiment out;
  models::PaperRotor rotor = models::paper_rotor();
  rotor.parameters = perturb(rotor.parameters, bounds_for(rotor_parameters(), o.perturb), stream_seed(o.seed, "plant"),
                             Deviation::uniform, &out.perturbation);
  const HybridAutomaton automaton = make_stick_slip_automaton(rotor.inclusion());
  const Vector u0 = Vector::Constant(1, rotor.input_voltage);
  Context ctx = automaton.make_context(rotor.x0, 0.0, constant_input(u0));
  HybridArc arc(automaton.mode_names(), 3);
  const double fine = 1.0 / (10.0 * *o.rate_hz);  // the angles are integrated on a 10x finer grid
  run_plant(automaton, ctx, *o.t_end, fine, arc);
  const Signal x = arc_signal(arc);
  // theta_l = int x3 (trapezoid), theta_u = theta_l + x1: the two encoders' angles.
  Signal angles{x.time, Matrix(2, x.samples())};
  double theta_l = 0.0;
  for (Eigen::Index k = 0; k < x.samples(); ++k) {
    if (k > 0) theta_l += 0.5 * (x.time[k] - x.time[k - 1]) * (x.values(2, k) + x.values(2, k - 1));
    angles.values(1, k) = theta_l;
    angles.values(0, k) = theta_l + x.values(0, k);
  }
  SensorModel encoders{.rate_hz = *o.rate_hz, .noise_std = Vector::Constant(2, *o.noise_std), .resolution = {}};
  if (*o.resolution > 0.0) encoders.resolution = Vector::Constant(2, *o.resolution);
  const Signal measured = measure(angles, encoders, stream_seed(o.seed, "sensors"));
  Signal x1{measured.time, measured.values.row(0) - measured.values.row(1)};
  const Signal velocities = velocity_from_positions(measured, o.velocity_cutoff_hz);
  Signal u{measured.time, Matrix::Constant(1, measured.samples(), rotor.input_voltage)};
  out.spec = default_log_spec(PaperSystem::rotor);
  out.log = log_from_signals(out.spec.columns, u, x1, velocities);
  return out;
}

// |e| per sample of a trace's validation error (Euclidean over the channels).
std::vector<double> error_norms(const EstimateTrace& trace) {
  std::vector<double> e(static_cast<std::size_t>(trace.time.size()));
  for (Eigen::Index k = 0; k < trace.time.size(); ++k) e[static_cast<std::size_t>(k)] = trace.validation_error.col(k).norm();
  return e;
}

}  // namespace

VirtualExperimentOptions VirtualExperimentOptions::resolved() const {
  VirtualExperimentOptions o = *this;
  const bool beam = system == PaperSystem::beam;
  if (!o.t_end) o.t_end = beam ? 1.0 : 10.0;
  if (!o.rate_hz) o.rate_hz = beam ? 1e4 : 1e3;
  if (!o.noise_std) o.noise_std = beam ? 1e-6 : 0.0;
  if (!o.resolution) o.resolution = beam ? 0.0 : 1e-3;
  const double duration = *o.t_end, rate = *o.rate_hz;
  if (!std::isfinite(duration) || duration <= 0.0) throw ArgumentError(fmt::format("--t-end: {} is not a positive time", duration));
  if (!std::isfinite(rate) || rate <= 0.0) throw ArgumentError(fmt::format("--rate: {} is not a positive rate", rate));
  if (duration * rate < 10.0) throw ArgumentError(fmt::format("--t-end {} at --rate {} gives fewer than 10 samples", duration, rate));
  if (!std::isfinite(*o.noise_std) || *o.noise_std < 0.0)
    throw ArgumentError(fmt::format("--noise: {} is not a standard deviation (finite, >= 0)", *o.noise_std));
  if (!std::isfinite(*o.resolution) || *o.resolution < 0.0)
    throw ArgumentError(fmt::format("--resolution: {} is not a quantisation step (finite, >= 0; 0: none)", *o.resolution));
  if (!beam && (!std::isfinite(o.velocity_cutoff_hz) || o.velocity_cutoff_hz <= 0.0 || o.velocity_cutoff_hz >= rate / 2.0))
    throw ArgumentError(fmt::format("velocity cut-off {} Hz must lie in (0, rate / 2)", o.velocity_cutoff_hz));
  return o;
}

std::string VirtualExperiment::description() const {
  const bool beam = options.system == PaperSystem::beam;
  std::string s = fmt::format(
      "VIRTUAL {} experiment (the framework's event-driven simulation of the perturbed model, not the paper's rig): "
      "{} s at {} Hz, noise std {}, resolution {}, seed {}\n",
      to_string(options.system), options.t_end.value(), options.rate_hz.value(), options.noise_std.value(),
      options.resolution.value() > 0.0 ? fmt::format("{}", *options.resolution) : std::string("none"), options.seed);
  if (!beam) s += fmt::format("  velocities: central differences of the encoder angles, zero-phase Butterworth at {} Hz\n", options.velocity_cutoff_hz);
  if (perturbation.parameters.empty()) s += "  plant = the observer's model (no perturbation)\n";
  for (const PerturbedParameter& p : perturbation.parameters)
    s += fmt::format("  plant {}: {:+.3f} % (bound {} %)\n", p.name, p.deviation_percent, p.bound_percent);
  return s;
}

VirtualExperiment run_virtual_experiment(const VirtualExperimentOptions& options) {
  const VirtualExperimentOptions o = options.resolved();
  VirtualExperiment out = o.system == PaperSystem::beam ? beam_experiment(o) : rotor_experiment(o);
  out.options = o;
  return out;
}

LogSpec default_log_spec(PaperSystem system) {
  LogSpec spec;
  if (system == PaperSystem::beam) spec.columns = {.time = "t", .inputs = {"u"}, .outputs = {"y1"}, .validation = {"y2"}};
  else spec.columns = {.time = "t", .inputs = {"u"}, .outputs = {"x1"}, .validation = {"x2", "x3"}};
  return spec;
}

LogEstimate estimate_on_log(PaperSystem system, const ExperimentLog& log, const ObserverGains& gains) {
  log.validate();
  LogEstimate out;
  // The period: the mean step of a uniform log (so a log and its copy read back agree exactly),
  // else the median step, on whose grid the log is held.
  const Eigen::Index n = log.time.size();
  const double mean_step = (log.time[n - 1] - log.time[0]) / static_cast<double>(n - 1);
  std::vector<double> steps(static_cast<std::size_t>(n - 1));
  for (Eigen::Index k = 1; k < n; ++k) steps[static_cast<std::size_t>(k - 1)] = log.time[k] - log.time[k - 1];
  out.held = std::any_of(steps.begin(), steps.end(), [&](double h) { return std::abs(h - mean_step) > 1e-6 * mean_step; });
  std::nth_element(steps.begin(), steps.begin() + static_cast<std::ptrdiff_t>(steps.size() / 2), steps.end());
  out.sample_period = out.held ? steps[steps.size() / 2] : mean_step;
  out.observed = out.held ? hold_on_uniform_grid(log, out.sample_period, &out.hold) : log;
  out.validation_names = log.columns.validation;
  const ExperimentLog& l = out.observed;
  const bool beam = system == PaperSystem::beam;
  const Eigen::Index outputs = beam ? 1 : 1, validation = beam ? 1 : 2;
  if (l.outputs.rows() != outputs || l.inputs.rows() != 1)
    throw ArgumentError(fmt::format("the {} observer takes 1 input and {} measured output(s); the log has {} and {}", to_string(system),
                                    outputs, l.inputs.rows(), l.outputs.rows()));
  if (l.validation.rows() != 0 && l.validation.rows() != validation)
    throw ArgumentError(fmt::format("the {} log's validation is {} ({} columns), not {}", to_string(system),
                                    beam ? "y2" : "the velocities x2, x3", validation, l.validation.rows()));
  if (beam) {
    if (gains.L.size() != 2) throw ArgumentError("the beam observer needs two gains L1, L2");
    const PaperBeam b = models::paper_beam();
    SampledPwlObserver observer(PwlSystem::from(b.system()), gains.L, out.sample_period);
    SampledObserverState s = observer.make_state(b.xhat0, l.time[0]);
    out.state_names = {"q1", "q2", "q3", "dq1", "dq2", "dq3"};
    out.trace = run_observer_on_log(
        l, [&](ConstVectorRef y, ConstVectorRef u) { observer.step(s, y, u); }, [&]() -> const Vector& { return s.xhat; },
        [&](const Vector& x) -> Vector { return b.C2 * x; });
    return out;
  }
  if (gains.L.size() != 1 || gains.K.size() != 1) throw ArgumentError("the rotor observer needs gains L (3) and K (1)");
  const PaperRotorObserver& r = paper_rotor_observer();
  SampledLureObserver observer(LureObserver(r.loop.inclusion, gains.L[0], gains.K), out.sample_period);
  SampledObserverState s = observer.make_state(r.rotor.xhat0, l.outputs.col(0), l.inputs.col(0), l.time[0]);
  out.state_names = {"x1", "x2", "x3"};
  out.trace = run_observer_on_log(
      l,
      [&](ConstVectorRef y, ConstVectorRef u) {
        const SampledLureStepReport rep = observer.step(s, y, u);
        if (!rep.converged) throw std::runtime_error(fmt::format("the rotor observer's step at t = {} did not converge", s.t));
      },
      [&]() -> const Vector& { return s.xhat; }, [](const Vector& x) -> Vector { return x.tail(2); });
  return out;
}

BeamComparison compare_beam(const ExperimentLog& log, const LogEstimate& estimate, double steady_from) {
  const ExperimentLog& l = estimate.observed;
  if (l.validation.rows() != 1) throw ArgumentError("the beam comparison needs the log's validation column y2");
  (void)log;
  const PaperBeam b = models::paper_beam();
  // The nominal model run open loop on the same (held) input: the observer with zero gains.
  SampledPwlObserver model(PwlSystem::from(b.system()), {Matrix::Zero(6, 1), Matrix::Zero(6, 1)}, estimate.sample_period);
  SampledObserverState s = model.make_state(b.x0, l.time[0]);
  BeamComparison c;
  c.steady_from = steady_from;
  for (Eigen::Index k = 0; k < l.time.size(); ++k) {
    if (l.time[k] >= steady_from) {
      c.max_abs_e_o = std::max(c.max_abs_e_o, std::abs(estimate.trace.validation_error(0, k)));
      c.max_abs_e_m = std::max(c.max_abs_e_m, std::abs((b.C2 * s.xhat)(0) - l.validation(0, k)));
    }
    model.step(s, l.outputs.col(k), l.inputs.col(k));
  }
  return c;
}

RotorComparison compare_rotor(const ExperimentLog& log, const LogEstimate& estimate, const ObserverGains& gains) {
  (void)log;
  const ExperimentLog& l = estimate.observed;
  if (l.validation.rows() != 2) throw ArgumentError("the rotor comparison needs the log's velocities x2, x3");
  RotorComparison c;
  const auto ee = [&](Eigen::Index k) {
    const double e1 = estimate.trace.estimates(0, k) - l.outputs(0, k);
    return e1 * e1 + estimate.trace.validation_error.col(k).squaredNorm();
  };
  const double e0 = ee(0);
  for (Eigen::Index k = 0; k < l.time.size(); ++k) {
    const double bound = gains.bound.squared_error_bound(e0, l.time[k] - l.time[0]);
    const double ratio = bound > 0.0 ? ee(k) / bound : INFINITY;
    if (ratio > c.max_ratio_to_bound) c.max_ratio_to_bound = ratio, c.at = l.time[k];
    if (ratio > 1.0 && c.first_above_bound < 0.0) c.first_above_bound = l.time[k];
    if (k >= l.time.size() - l.time.size() / 4) c.floor = std::max(c.floor, ee(k));
    c.final_squared_error = ee(k);
    c.final_bound = bound;
  }
  return c;
}

TradeOffPoint trade_off_for_gains(PaperSystem system, const ObserverGains& gains, std::uint64_t seed,
                                  const VirtualExperimentOptions& experiment) {
  TradeOffPoint p;
  p.certified = gains.certified;
  for (const Matrix& L : gains.L) p.gain_norm = std::max(p.gain_norm, L.norm());
  if (gains.L.empty()) return p;
  VirtualExperimentOptions o = experiment;
  o.system = system;
  o.seed = seed;
  const VirtualExperiment run = run_virtual_experiment(o);
  const LogEstimate est = estimate_on_log(system, run.log, gains);
  const std::vector<double> e = error_norms(est.trace);
  const std::size_t n = e.size(), tail = n - n / 4;
  double peak = 0.0, steady = 0.0;
  for (std::size_t k = 0; k < n; ++k) peak = std::max(peak, e[k]);
  for (std::size_t k = tail; k < n; ++k) steady = std::max(steady, e[k]);
  // Under noise |e| never falls below its floor: the band sits above it (and above 5 % of the peak).
  const std::span<const double> t(est.trace.time.data(), static_cast<std::size_t>(est.trace.time.size()));
  p.settling_time = settling_time_to_band(t, e, std::max(0.05 * peak, 1.5 * steady)) - t.front();
  p.steady_error = steady;
  return p;
}

TradeOffPoint trade_off_point(PaperSystem system, SweepParameter parameter, double value, std::uint64_t seed,
                              const VirtualExperimentOptions& experiment) {
  ObserverGains gains;
  if (parameter == SweepParameter::alpha) {
    if (system != PaperSystem::beam) {
      LureDesignOptions o = paper_rotor_observer().design_options();
      o.gain_bound = value;
      gains = observer_gains(design_lure_observer(paper_rotor_observer().plant.system, o), "designed");
    } else {
      PwlDesignOptions o;
      o.gain_bound = value;
      gains = observer_gains(design_pwl_observer(PwlSystem::from(models::paper_beam().system()), o), "designed");
    }
  } else {
    if ((parameter == SweepParameter::mu) != (system == PaperSystem::beam))
      throw ArgumentError(fmt::format("--parameter {}: the beam sweeps mu, the rotor nu", parameter == SweepParameter::mu ? "mu" : "nu"));
    gains = designed_gains(system, value);
  }
  TradeOffPoint p = gains.certified ? trade_off_for_gains(system, gains, seed, experiment) : TradeOffPoint{};
  p.value = value;
  p.certified = gains.certified;
  if (!gains.certified) {
    p.settling_time = NAN;
    p.steady_error = NAN;
  }
  return p;
}

}  // namespace hysim::experiments
