#pragma once
// Time-stepping for a first-order linear complementarity system (core/complementarity,
// linear_complementarity_system.hpp): the theta-method on the smooth part, the multiplier implicit
// at the step end (as Siconos' EulerMoreauOSI with a linear relation). One step of size h:
//
//   x_{k+1} = x_k + h (A (theta x_{k+1} + (1 - theta) x_k) + e0 + E ubar) + h B lambda_{k+1},
//   w_{k+1} = C x_{k+1} + D lambda_{k+1} + f0 + F u(t_{k+1}),    0 <= w_{k+1}  ⊥  lambda_{k+1} >= 0,
//   ubar = theta u(t_{k+1}) + (1 - theta) u(t_k).
//
// With Wh = I - h theta A and x_free the step end at lambda = 0, x_{k+1} = x_free + h Wh^{-1} B
// lambda, so each step is the LCP  w = M lambda + q,  M = D + h C Wh^{-1} B,  q = C x_free + f0 +
// F u(t_{k+1}), solved by Lemke's method (lemke.hpp), warm-started from the previous step's pairs.
// Every solve is checked (status and recomputed residual); one that fails ends the run with
// Termination::solver_failure and a message naming the step, the time and the pairs. Lemke's ray
// proves that the step has no solution when M is copositive-plus; the summary says whether M is
// monotone (M + M^T >= 0, checked by its eigenvalues when the stepper is set up), and so whether
// the ray is a proof. M is fixed by h: the matrices of the step are formed once per step size.
//
// The arc's modes are the sets of pairs that are on ("off", "D1+D4"); a step in which pairs
// switch is one event at the step end, labelled "D1:off->on" (one pair) or by every switch,
// comma-separated ("D1:on->off,D2:off->on,D3:off->on,D4:on->off": the bridge at a zero of v),
// with x- = x+ = x_{k+1} (the state is continuous; what switches is which relation holds).
//
//   ComplementarityStepOptions opt;  opt.h = 1e-6;  opt.t_end = 1e-3;
//   ComplementarityState s = make_complementarity_state(bridge, x0);
//   HybridArc arc;
//   ComplementaritySummary summary = simulate_complementarity(bridge, s, opt, arc);
//   fmt::print("{}\n", summary.brief_report());
//
// Order: first in general (the multiplier is implicit at the step end: the half-wave rectifier,
// whose multiplier is the charging current, measures first order); second with theta = 1/2 where
// lambda = 0 or carries no smooth part of the motion (the diode bridge, where it carries only the
// difference of the resistor's current: measured second order). The step loop
// allocates nothing beyond what the arc stores (samples reserved up front; the first use of each
// mode and event label).
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "hysim/core/complementarity/linear_complementarity_system.hpp"
#include "hysim/core/hybrid_arc.hpp"
#include "hysim/core/input.hpp"
#include "hysim/core/termination.hpp"

namespace hysim {

/// Settings of the complementarity time-stepping: horizon, step size, theta, recording, LCP tolerance, progress.
struct ComplementarityStepOptions {
  double t_end = 1.0;    ///< where simulate_complementarity ends (finite); ComplementarityStepper::advance_to takes its own
  double h = 1e-3;       ///< step size; the last step is shortened to land on t_end
  double theta = 0.5;    ///< in [1/2, 1], on the smooth part
  int record_every = 1;  ///< store every k-th step (events and the ends always); 0: events only
  long max_steps = 100000000;  ///< advance_to refuses (ArgumentError) a span that needs more steps of h than this, >= 1
  double lcp_tolerance = 1e-10;  ///< relative residual a step's LCP must reach
  /// Called about every progress_interval_s of wall time during a long run: time, switches, steps.
  std::function<void(double t, long switches, long steps)> progress = {};
  double progress_interval_s = 2.0;  ///< wall-clock seconds between progress calls, > 0

  /// Empty when valid, otherwise every problem, one per line.
  std::string validate() const;
};

/// The run-time state; the system stays const.
struct ComplementarityState {
  double t = 0.0;  ///< the time of the state
  Vector x;        ///< the state, system.state_dim() entries
  Vector lambda;           ///< the multipliers of the last step (0 at the start)
  std::vector<char> on;    ///< each pair's phase after the last step
  int jump_index = 0;      ///< events (steps with pair switches) so far
  InputSignal input = {};  ///< u(t); empty means u = 0
  double input_time_scale = 0.0;  ///< input.hpp's contract: a step h longer than it is refused
};

/// The state at (t0, x0), each pair's phase from the LCP at x0 (the multipliers that hold at the
/// start). Throws ArgumentError for a dimension mismatch, a non-finite entry, an input time scale
/// the contract refuses, or an x0 at which that LCP has no solution; ModelError as system.validate().
ComplementarityState make_complementarity_state(const LinearComplementaritySystem& system, const Vector& x0, double t0 = 0.0,
                                                InputSignal input = {}, double input_time_scale = 0.0);

/// What a complementarity run (one advance_to) did: why it ended, where, its step, switch and LCP counts, and a warning.
struct ComplementaritySummary {
  Termination termination = Termination::not_run;  ///< why the run ended
  /// The termination in words: "reached t_end", or the failed step, its time and the pairs that were on.
  std::string message = "simulate_complementarity was never called";
  double t_final = 0.0;  ///< the time of the state at the end
  long steps = 0;        ///< steps completed (a failed step is not counted)
  long switches = 0;          ///< pair phase changes (a step's simultaneous switches are one event)
  long warm_starts = 0;       ///< steps whose LCP the previous step's pairs solved (no pivoting)
  long lcp_pivots = 0;        ///< Lemke pivots in all
  double max_lcp_residual = 0.0;  ///< the largest relative residual of a step's LCP
  bool step_matrix_monotone = false;  ///< M + M^T >= 0 for the step size h: a ray then proves no solution
  /// h_used: options.h (theta_used, on the same line, is options.theta).
  double h_used = 0.0, theta_used = 0.5;  ///< options.theta
  double fastest_rate = 0.0;  ///< rho(A), the spectral radius of A [1/time]
  /// Set when h rho(A) > 1: the step is longer than the fastest motion of the smooth part, which
  /// the theta-method then damps or distorts (stable for theta >= 1/2, but not that motion).
  std::string warning = {};
  double wall_time_s = 0.0;  ///< wall-clock time of the run [s]

  /// True if the run reached its end time.
  bool ok() const { return termination == Termination::reached_end_time; }
  /// One line: theta, h, the termination and message, the counts, whether M is monotone, and the warning if any.
  std::string brief_report() const;
};

/// What one step did (ComplementarityStepper::step()).
struct ComplementarityStepReport {
  bool ok = true;     ///< false: the step's LCP failed or the state is not finite (state unchanged)
  int pivots = 0;         ///< Lemke pivots of the step's LCP (0: the previous step's pairs solved it)
  double residual = 0.0;  ///< the relative residual of the step's LCP solution
  int switches = 0;       ///< pairs that switched in this step (together one event)
};

/// The scheme set up once for a system and options: advance_to() runs a state on (appending to an
/// arc, which may hold an earlier advance_to of the same system); step() takes one step of h and
/// records nothing (online use).
class ComplementarityStepper {
 public:
  /// Throws ArgumentError for invalid options, ModelError as system.validate() or when I - h theta A
  /// is singular.
  ComplementarityStepper(const LinearComplementaritySystem& system, const ComplementarityStepOptions& options);
  ~ComplementarityStepper();
  /// Moves the stepper and its step matrices; the moved-from stepper holds none and may only be assigned to or destroyed.
  ComplementarityStepper(ComplementarityStepper&&) noexcept;
  /// Moves the stepper and its step matrices; the moved-from stepper holds none and may only be assigned to or destroyed.
  ComplementarityStepper& operator=(ComplementarityStepper&&) noexcept;

  /// Advances `state` to t_end (finite, >= state.t) in steps of h, the last one landing on t_end, appending to `arc`. Throws
  /// ArgumentError for a state of another system or not finite, more than max_steps steps or h longer than the state's
  /// declared input time scale; a failed step ends the run (Termination::solver_failure, message as last_failure()).
  ComplementaritySummary advance_to(double t_end, ComplementarityState& state, HybridArc& arc);
  /// One step of size h from state.t; records nothing. Throws ArgumentError as advance_to for the state and input.
  ComplementarityStepReport step(ComplementarityState& state);
  /// Why the last failed step failed ("" after a good one).
  const std::string& last_failure() const;
  /// The step's LCP matrix M = D + h C (I - h theta A)^{-1} B for the step size h.
  const Matrix& step_matrix() const;

  /// The stepper's own copy of the system.
  const LinearComplementaritySystem& system() const;
  /// The options the stepper was made with.
  const ComplementarityStepOptions& options() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// ComplementarityStepper(system, options).advance_to(options.t_end, state, arc).
ComplementaritySummary simulate_complementarity(const LinearComplementaritySystem& system, ComplementarityState& state,
                                                const ComplementarityStepOptions& options, HybridArc& arc);

}  // namespace hysim
