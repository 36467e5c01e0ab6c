#pragma once
// A plant and its observer run side by side, the two ways of Doris et al. 2008's experiments, for
// any PWL system (Sec. III) or any Lur'e system with a friction-like map (Sec. IV); the paper's
// beam and rotor are inputs like any other.
//
//   monolithic: plant and observer as one system. PWL: the product automaton of
//     couple_pwl_plant_and_observer on the event-driven solver (its N^2 modes are the error modes
//     of (3), "plant_mode|observer_mode"). Lur'e: the l = 2 inclusion plant_and_observer() by
//     Moreau time-stepping with step h.
//   sampled: the plant alone on the event-driven solver (EventDrivenSimulator::advance_to at each
//     sample t_k = k h, so the plant is as exact as the solver's tolerance), the observer stepped
//     once per sample (SampledPwlObserver, SampledLureObserver) with y(t_k), u(t_k) held.
//
//   PwlExperiment beam{.plant = PwlSystem::from(paper_beam().system()), .gains = {L1, L2},
//                      .validation_output = paper_beam().C2, .input = u_of_t, .input_time_scale = 1 / omega,
//                      .x0 = x0, .xhat0 = xhat0, .t_end = 2.0};
//   PwlExperimentResult r = run_pwl_experiment(beam);
//   r.settling_time_s;  r.mode_time_s["mode1|mode2"];  r.plant_switches;  r.observer_switches;
//
//   LureExperiment rotor{.plant = paper_rotor().inclusion(), .L = L, .K = K, .input = Vector::Constant(1, 2.0),
//                        .x0 = x0, .xhat0 = xhat0, .t_end = 10.0, .integration = ObserverIntegration::sampled, .h = 1e-3, .bound = design.bound};
//   LureExperimentResult r = run_lure_experiment(rotor);
//   r.bound_holds;  r.stick_slip.period_s;  r.error_norm_sq.back();
//
// Definitions used in every figure:
//   settling time: the last time |e_o| exceeds 1 % of its peak |e_o| over the run (arc_analysis.hpp),
//     e_o = yhat2 - y2 with the validation output (C2 for the beam), from the recorded samples.
//   switches: events of the component's mode, not counting the initial mode assignment. In a
//     sampled run the observer's switches are changes of its mode between samples.
//   mode time shares (PWL): seconds in each "plant_mode|observer_mode". Monolithic: from the arc,
//     exact to the event times. Sampled: each sample interval [t_k, t_k+1) counts for the pair of
//     modes at t_k (the plant's as the simulation has it at t_k), so shares are within h per switch.
//   bound: e'e(t) <= bound.squared_error_bound(e'e(0), t); bound_holds checks every recorded sample with
//     an absolute floor of 1e-24 e'e(0) (below it e'e is rounding in x - xhat, not dynamics).
//
// Bad wiring never runs: dimensions of gains, x0, xhat0, the input and the validation output are
// checked first (ModelError / ArgumentError naming the field).
#include <map>
#include <string>
#include <vector>

#include "hysim/core/context.hpp"
#include "hysim/core/arc_analysis.hpp"
#include "hysim/core/lure_inclusion.hpp"
#include "hysim/core/types.hpp"
#include "hysim/observers/observer_design.hpp"
#include "hysim/core/piecewise_linear_system.hpp"

namespace hysim {

/// How plant and observer are integrated: monolithic, as one coupled system by one solver; sampled,
/// the observer updated every h from samples of the plant's output (what a digital implementation runs).
enum class ObserverIntegration { monolithic, sampled };
/// "monolithic" or "sampled".
std::string_view to_string(ObserverIntegration integration);

/// One run of a PWL plant (1) and its switched observer (2): the plant, the gains, the input and how they are integrated.
struct PwlExperiment {
  PwlSystem plant;                 ///< the plant, any number of modes; the observer is built from the same matrices
  std::vector<Matrix> gains;       ///< one n x p gain per mode
  Matrix validation_output;        ///< 1 x n: e_o = validation_output (xhat - x) (C2 for the beam)
  InputSignal input = {};          ///< u(t), m entries (empty: u = 0)
  double input_time_scale = 0.0;   ///< declared to the event-driven solver (1/omega for a sine)
  /// x(0), the plant's initial state: n entries, inside a region of the plant.
  Vector x0, xhat0;                ///< xhat(0), the observer's initial estimate: n entries, inside a region of the plant
  double t_end = 1.0;              ///< end of the run [s]; it starts at t = 0
  ObserverIntegration integration = ObserverIntegration::monolithic;  ///< one coupled system, or the observer stepped per sample
  double h = 1e-4;                 ///< sampled: the observer's sample period; monolithic: the output interval
  /// Relative tolerance of the event-driven solver that runs the plant (both integrations).
  double rtol = 1e-9, atol = 1e-13;  ///< absolute tolerance of that solver
  ExponentialBound bound = {};     ///< certified bound on e'e (design.bound; prefactor 0: none, bound_holds false)
};

/// The recorded samples of a PwlExperiment and what the figures are made of: validation output, e'e against the bound,
/// settling time, mode time shares and switches (definitions above).
struct PwlExperimentResult {
  std::vector<double> t;  ///< sample times [s]: k h when sampled; monolithic, the solver's recorded arc samples
  /// The plant's state x at each sample.
  std::vector<Vector> x, xhat;
  /// \var xhat
  /// The observer's estimate xhat at each sample.
  std::vector<std::string> error_mode;   ///< "plant_mode|observer_mode" at each sample
  /// y2 = validation_output x at each sample.
  std::vector<double> y_validation, yhat_validation, e_o;  ///< y2, yhat2, yhat2 - y2
  /// \var yhat_validation
  /// yhat2 = validation_output xhat at each sample.
  /// \var error_norm_sq
  /// e'e = |xhat - x|^2 at each sample.
  std::vector<double> error_norm_sq, bound;  ///< e'e = |xhat - x|^2 and the certified bound at each sample
  bool bound_holds = false;                  ///< every sample within the bound (false without one)
  double max_bound_ratio = 0.0;              ///< max e'e / (bound + 1e-24 e'e(0))
  double settling_time_s = 0.0;              ///< the last time |e_o| exceeds 1 % of its peak over the run [s]
  std::map<std::string, double> mode_time_s; ///< seconds spent in each "plant_mode|observer_mode"
  /// Mode switches of the plant (events of its mode, the initial assignment not counted).
  long plant_switches = 0, observer_switches = 0;  ///< mode switches of the observer (sampled: changes between samples)
  /// The time of each plant switch [s], exact to the event.
  std::vector<double> plant_switch_times, observer_switch_times;
  /// \var observer_switch_times
  /// The time of each observer switch [s]: the event's when monolithic; sampled, the first sample in the new mode.
  double wall_time_s = 0.0;                  ///< wall-clock time of the run and its evaluation [s]
  std::string solver_report;                 ///< the solver's brief report of the run
};

/// Throws ModelError / ArgumentError for bad wiring (see above); a failed solver run throws
/// std::runtime_error with the solver's report (the figures would be wrong).
PwlExperimentResult run_pwl_experiment(const PwlExperiment& experiment);

/// One run of a Lur'e plant (9) and its observer (10) under a constant input: gains, initial states and how they are integrated.
struct LureExperiment {
  LureInclusion plant;           ///< the physical system (9) and its map, monotone or not (loop-transformed here if not)
  /// L of (10), n x p, for the loop-transformed plant.
  Matrix L, K;                   ///< the observer's gains for the loop-transformed pair
  Vector input;                  ///< constant u (m entries)
  /// x(0), the plant's initial state (n entries).
  Vector x0, xhat0;              ///< xhat(0), the observer's initial estimate (n entries)
  double t_end = 10.0;           ///< end of the run [s]; it starts at t = 0
  ObserverIntegration integration = ObserverIntegration::monolithic;  ///< Moreau on plant and observer together, or sampled
  double h = 1e-3;               ///< Moreau step (monolithic) or the observer's sample period (sampled)
  ExponentialBound bound = {};   ///< certified bound on e'e (prefactor 0: none, bound_holds false)
  ExponentialBound printed_bound = {};  ///< the paper's (12) as printed, for comparison (optional)
  int record_every = 1;          ///< keep every k-th sample in the result
  /// Relative tolerance of the event-driven solver that runs the plant when sampled (Moreau, monolithic, has none).
  double rtol = 1e-10, atol = 1e-12;  ///< absolute tolerance of that solver
};

/// The recorded samples of a LureExperiment: states, e'e against the certified and the printed bound, stick-slip and switches.
struct LureExperimentResult {
  std::vector<double> t;                     ///< recorded sample times [s], one per time (every record_every-th step)
  /// The plant's state x at each recorded sample.
  std::vector<Vector> x, xhat;               ///< the observer's estimate xhat at each recorded sample
  /// e'e = |x - xhat|^2 at each recorded sample.
  std::vector<double> error_norm_sq, bound;  ///< e'e and the certified bound at each sample
  bool bound_holds = false;                  ///< every recorded sample within the certified bound (false without one)
  double max_bound_ratio = 0.0;              ///< max e'e / (bound + the floor above)
  bool printed_bound_exceeded = false;       ///< e'e went above printed_bound (the paper's (12)) at some recorded sample
  double printed_bound_first_exceeded_at = -1.0;  ///< the first such sample's time [s]; -1 if it never happened
  StickSlipCycle stick_slip;                 ///< of the plant
  /// Phase switches of the plant's map: events of the joint map's first l components (monolithic) or of the plant's automaton.
  long plant_switches = 0, observer_switches = 0;  ///< phase switches of the observer's map (sampled: changes between samples)
  double loop_slope = 0.0;                   ///< m used for the observer
  double wall_time_s = 0.0;                  ///< wall-clock time of the run and its evaluation [s]
  std::string solver_report;                 ///< the solver's brief report of the run
  /// e'e at the recorded sample nearest to t (NaN beyond one sample interval outside the run).
  double error_norm_sq_at(double t) const;
};

/// Throws ModelError / ArgumentError for bad wiring; sampled needs l = 1 (the plant's exact
/// stick/slip automaton, run under constant_input(input), so a feedthrough D != 0 is fine). A failed run throws std::runtime_error with the solver's report.
LureExperimentResult run_lure_experiment(const LureExperiment& experiment);

}  // namespace hysim
