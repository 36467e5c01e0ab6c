#pragma once
// Virtual experiments on the paper's beam and rotor, the observers run over their logs, and the
// paper's experimental comparisons (Figs. 3(e)-(f), 6(b), (d); Section V's trade-off). These are
// VIRTUAL experiments: the plant is the framework's own event-driven simulation of the model with
// perturbed parameters and modelled sensors, not the paper's rig.
//
//   VirtualExperimentOptions o{.system = PaperSystem::beam, .perturb = {{"K_r", 2.0}}, .seed = 7};
//   VirtualExperiment run = run_virtual_experiment(o);         // log + its spec + what was perturbed
//   write_experiment_log("beam.csv", run.log);
//   ObserverGains gains = load_gains(PaperSystem::beam, "paper"); // paper_gains.hpp
//   LogEstimate est = estimate_on_log(PaperSystem::beam, run.log, gains);
//   BeamComparison c = compare_beam(run.log, est, o.t_end / 2); // e_o against e_m
//
// Sensors (defaults; each overridable):
//   beam : y1 = q_mid, y2 measured at 10 kHz, Gaussian noise 1e-6 m, no quantisation.
//   rotor: encoders on theta_u and theta_l at 1 kHz, resolution 1e-3 rad (round), no noise;
//          the output x1 = theta_u - theta_l from the quantised angles; the validation velocities
//          x2, x3 by central differences of the quantised angles and a zero-phase 2nd-order
//          Butterworth low-pass (velocity_cutoff_hz), as the paper obtains them.
// Perturbation: NAME=PCT scales the named parameter by (1 + d/100), d uniform in [-PCT, PCT] drawn
// from the seed (beam: M_r, K_r, B_r, k_nl; rotor: any field of RotorParameters).
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "hysim/core/types.hpp"
#include "hysim/experiments/experiment_log.hpp"
#include "hysim/experiments/observer_on_log.hpp"
#include "hysim/experiments/paper_gains.hpp"
#include "hysim/experiments/parameter_perturbation.hpp"
#include "hysim/observers/observer_design.hpp"

namespace hysim::experiments {

/// The settings left unset take the system's defaults; no value stands for "the default", so a
/// rate of 0 or a negative noise is refused, never quietly replaced.
struct VirtualExperimentOptions {
  PaperSystem system = PaperSystem::beam;  ///< which plant is simulated: the beam (Sec. III) or the rotor (Sec. IV)
  std::optional<double> t_end = std::nullopt;       ///< > 0; unset: beam 1 s, rotor 10 s
  std::optional<double> rate_hz = std::nullopt;     ///< sensor rate, > 0; unset: beam 10 kHz, rotor 1 kHz
  std::optional<double> noise_std = std::nullopt;   ///< >= 0; unset: beam 1e-6 m, rotor 0
  std::optional<double> resolution = std::nullopt;  ///< >= 0, 0: no quantisation; unset: beam none, rotor 1e-3 rad
  std::vector<std::pair<std::string, double>> perturb = {};  ///< NAME, bound in percent
  std::uint64_t seed = 2008;  ///< draws the perturbation and the sensor noise (separate streams "plant" and "sensors")
  double velocity_cutoff_hz = 20.0;  ///< rotor only
  /// Every optional set (the defaults filled in). ArgumentError, naming the option (--t-end,
  /// --rate, --noise, --resolution), for a t_end or rate that is not > 0, a negative noise or
  /// resolution, a non-finite value, fewer than 10 samples, a cut-off outside (0, rate / 2).
  VirtualExperimentOptions resolved() const;
};

/// A virtual experiment's outcome: the log its sensors recorded and how it was made.
struct VirtualExperiment {
  VirtualExperimentOptions options;  ///< resolved: every optional set
  ExperimentLog log;                 ///< the measured signals on the sensor grid (input, outputs, validation)
  LogSpec spec;                      ///< the columns of `log`, for --spec-out
  PerturbationReport perturbation;   ///< the deviation drawn for each perturbed parameter of the simulated plant
  std::string description() const;  ///< a few lines: virtual, sensors, perturbation
};

/// Simulates the perturbed plant (event-driven), applies the sensors. ArgumentError for bad
/// options; std::runtime_error if the plant's simulation fails (its report).
VirtualExperiment run_virtual_experiment(const VirtualExperimentOptions& options);

/// The columns a virtual experiment writes (what --spec defaults to).
LogSpec default_log_spec(PaperSystem system);

/// The paper's observer run over a log (estimate_on_log): the estimates and how the log was fed to it.
struct LogEstimate {
  EstimateTrace trace;                        ///< xhat and its validation error at each sample of `observed`
  std::vector<std::string> state_names;       ///< q1.. / x1..
  std::vector<std::string> validation_names;  ///< the log's validation columns
  double sample_period = 0.0;  ///< the observer's period [s]: the log's mean step if uniform, else its median step
  bool held = false;        ///< the log was not uniform and was held on a uniform grid
  HoldReport hold;          ///< when held
  ExperimentLog observed;   ///< the log as the observer saw it (held, if it was held)
};

/// Runs the sampled observer (SampledPwlObserver / SampledLureObserver, period = the log's median
/// step) over the log from the paper's xhat0; a non-uniform log is held on a uniform grid first.
/// Beam: outputs = {y1}, validation (optional) = {y2}; rotor: outputs = {x1}, validation
/// (optional) = {x2, x3}. ArgumentError for other channel counts. Uncertified gains are allowed
/// (the caller flags them). std::runtime_error if the Lur'e step fails to converge.
LogEstimate estimate_on_log(PaperSystem system, const ExperimentLog& log, const ObserverGains& gains);

/// The beam's comparison (Fig. 3(e)-(f)): e_o = yhat2 - y_m2 against e_m = y2 - y_m2, where y2 is
/// the NOMINAL model run open-loop on the log's input (held, from the paper's x0) and y_m2 the
/// log's validation column; maxima over t >= steady_from.
struct BeamComparison {
  double steady_from = 0.0;  ///< start of the steady-state window [s]
  double max_abs_e_o = 0.0;  ///< max |e_o| = |yhat2 - y_m2| over the window: the observer's error
  double max_abs_e_m = 0.0;  ///< max |e_m| = |y2 - y_m2| over the window: the nominal model's error
  double ratio() const { return max_abs_e_m / max_abs_e_o; }  ///< the paper: >= 3
};
/// The comparison on estimate.observed, the log as the observer saw it (`log` itself is not read).
BeamComparison compare_beam(const ExperimentLog& log, const LogEstimate& estimate, double steady_from);

/// The rotor's comparison (Fig. 6(d)): e'e with e = (x1_measured, x2, x3) - xhat against the
/// certified bound from the initial error; the largest ratio, where it is, and e'e at the end.
/// The bound is the nominal, noise-free model's: on a perturbed plant with quantised encoders e'e
/// settles on a floor while the bound keeps decaying, so it is crossed once the bound is below it.
struct RotorComparison {
  double first_above_bound = -1.0;  ///< first t with e'e > bound (-1: never)
  double floor = 0.0;               ///< max e'e over the last quarter of the log
  double max_ratio_to_bound = 0.0;  ///< max e'e / bound over the log (infinite where the bound is 0)
  double at = 0.0;                  ///< the time of that maximum [s]
  double final_squared_error = 0.0; ///< e'e at the last sample
  double final_bound = 0.0;         ///< the bound at the last sample
};
/// The comparison on estimate.observed against gains.bound, from the log's first sample (`log` itself is not read).
RotorComparison compare_rotor(const ExperimentLog& log, const LogEstimate& estimate, const ObserverGains& gains);

/// Section V's trade-off: the design parameter each sweep point fixes.
enum class SweepParameter { mu, nu, alpha };
/// One point of the trade-off: the gains designed for a parameter value and how they perform on a virtual experiment.
struct TradeOffPoint {
  double value = 0.0;            ///< the swept parameter's value (mu, nu, or the gain bound for alpha)
  bool certified = false;        ///< the gains' certificate passed (trade_off_point: if not, no run; settling, steady NaN)
  double gain_norm = 0.0;        ///< max_j ||L_j|| (beam), ||L|| (rotor)
  double settling_time = 0.0;    ///< settling_time_to_band of |e|, band max(5 % of its peak, 1.5 x steady max), from t0
  double steady_error = 0.0;     ///< max |e| over the last quarter of the run (under noise)
};
/// Designs gains for `value` (mu: beam min_gain at that mu; nu: rotor min_gain at that nu;
/// alpha: beam max_decay with gain_bound = value), runs a virtual experiment (noise from `seed`)
/// and the observer on it. |e|: |e_y2| (beam), |(e_x2, e_x3)| (rotor).
TradeOffPoint trade_off_point(PaperSystem system, SweepParameter parameter, double value, std::uint64_t seed,
                              const VirtualExperimentOptions& experiment);
/// The same figures for given gains (the paper's, to place them on the plot).
TradeOffPoint trade_off_for_gains(PaperSystem system, const ObserverGains& gains, std::uint64_t seed,
                                  const VirtualExperimentOptions& experiment);

}  // namespace hysim::experiments
