#pragma once
// Exact propagation of piecewise-linear systems under a sinusoidal input: the third paradigm next
// to event-driven integration and time-stepping. The sine u(t) = u0 sin(omega t) becomes an
// exosystem state, so each mode is an autonomous linear system
//
//   z = [x; s; c],   x' = A_q x + b s,   s' = omega c,   c' = -omega s,   s(t) = u0 sin(omega t),
//
// whose solution is z(t + tau) = exp(A_aug,q tau) z(t) - no truncation error between switches.
//
//   const auto beam = models::paper_beam();
//   ExactPwlOptions opt;  opt.t_end = 2.0;
//   HybridArc arc;
//   ExactPwlSummary s = simulate_pwl_exact(PwlSystem::from(beam.system()),
//                                          {.amplitude = 50.0, .angular_frequency = 2 * pi * 35}, 0.0, beam.x0, opt, arc);
//   // arc has the modes "mode1"/"mode2" and events "enter_mode1"/"enter_mode2" of
//   // to_hybrid_automaton(PwlSystem::from(beam.system())), so its log compares directly with the event-driven one.
//   // Any other sign-switched system (SignSwitchedLinearSystem, e.g. a plant and its observer
//   // stacked by sign_switched_plant_and_observer in hysim/observers) runs through ExactPwlSimulator.
//
// One run, as pseudocode:
//
//   set-up, per mode q (once, in the constructor):
//     rho(q) = max |eigenvalue| of A_aug,q (this includes omega)
//     h_q = step_fraction * 2 pi / rho(q)          (the bracketing step: step_fraction of the
//                                                   shortest period among the eigenvalues)
//     E_q = exp(A_aug,q h_q)                      (Eigen's MatrixFunctions, scaling and squaring)
//     R_q,i = rows H_i^T (A_aug,q h_q)^k / k!, k = 0..taylor_degree, for every plane i
//   flow from (t, z) in mode q:
//     c = R_q,i z: the Taylor coefficients of the guard g_i(t + sigma h_q) in sigma in [0, 1]
//     on the plane at the step's start (|g_i| <= 64 eps (|H_i|_1 |x|_inf + sum_k |c_k|), e.g. after the
//       switch across it): the leading non-zero coefficient tells the side; pointing out of the
//       mode -> the switch happens now, else the root at sigma = 0 is divided out and the search
//       continues on the quotient; clearly outside (a crossing rounded past a step end) -> now
//     exit search on [0, sigma_end]: first the whole-step exclusion |c_0| > sum_k>0 |c_k| (the
//       guard cannot reach zero), otherwise a left-first bisection of the interval in which a
//       sub-interval is discarded when the guard's Taylor expansion at its midpoint proves it
//       keeps its sign on it; the first sub-interval (width <= 1/64 of the step) whose end lies
//       on the exit side is the bracket; tangencies narrower than 2^-40 of a step do not switch
//     refine the bracket by safeguarded Newton on the polynomial (bisection when Newton leaves
//       the bracket) to 4 ulp of sigma
//     no exit -> z <- E_q z, t <- t + h_q (one matrix-vector product); the last step to t_end
//       and output samples use the Taylor series of exp(A_aug,q tau) z (tau <= h_q); after every
//       step the exosystem entries are reset to u0 sin(omega t), u0 cos(omega t) (no drift)
//     exit at sigma* -> z(t + sigma* h_q) by the Taylor series, flip the plane's bit of q, record
//       the event (x- = x+, no reset) and two samples, as the event-driven solver does
//   until t_end or max_jumps
//
// The guarantee of the bracketing rule: on one step every eigenvalue satisfies |lambda| h_q <=
// rho_step = 2 pi step_fraction (0.39 at the default 1/16), so the degree-d Taylor polynomial of
// g_i on the step differs from the exact guard by at most rho_step^(d+1)/(d+1)! e^rho_step times
// sum_k |alpha_k| (g = sum_k alpha_k e^{lambda_k t}, diagonalisable case): 1e-34 relative at the
// default d = 24. Every sign change of that polynomial on the step is found (the exclusion tests
// are rigorous bounds on a polynomial, up to rounding), so pairs of crossings closer together than
// a step are not lost, unlike a sign check at step ends; the only crossings not reported are
// tangencies (a double root within 2^-40 of a step), which do not change the side.
// The price: on stiff systems (a fast real eigenvalue, e.g. stiffness-proportional damping of
// high finite-element modes) rho is large and the steps are tiny; this paradigm is for small to
// moderate, non-stiff PWL systems.
//
// Allocation: the constructor allocates everything; run() allocates only when it appends to the
// arc beyond its reserved capacity.
#include <string>
#include <vector>

#include "hysim/core/hybrid_arc.hpp"
#include "hysim/core/piecewise_linear_system.hpp"
#include "hysim/core/sign_switched_linear_system.hpp"
#include "hysim/core/termination.hpp"
#include "hysim/core/types.hpp"

namespace hysim {

/// u(t) = amplitude sin(angular_frequency t), acting through the single input column.
struct SinusoidalInput {
  double amplitude = 0.0;          ///< u0, in the input's units; finite, any sign
  double angular_frequency = 0.0;  ///< rad/s; 0 gives u = 0
};

/// Settings of ExactPwlSimulator: end time, bracketing step, Taylor degree, output sampling and jump limit.
struct ExactPwlOptions {
  double t_end = 1.0;  ///< End time of run() (finite; run() requires t0 <= t_end)
  /// Bracketing step as a fraction of the shortest period 2 pi / max|lambda| of each mode's
  /// augmented matrix (see the guarantee in the header comment). In (0, 1/4].
  double step_fraction = 1.0 / 16.0;
  int taylor_degree = 24;      ///< of the guard polynomial and of the series for exp(A tau) z; 8..40
  double output_interval = 0.0;  ///< 0: only initial, event and final samples
  long max_jumps = 1000000;  ///< >= 0; run() stops with Termination::jump_limit once this many switches are recorded
  /// Empty string when valid, otherwise every problem, one per line.
  std::string validate() const;
};

/// What one ExactPwlSimulator::run() did: why it stopped, where, and its work counts.
struct ExactPwlSummary {
  Termination termination = Termination::not_run;  ///< reached_end_time, jump_limit, zeno or non_finite_state after a run
  std::string message = "ExactPwlSimulator::run was never called";  ///< Why it stopped early; empty after a run that reached t_end
  double t_final = 0.0;      ///< Time at which the run stopped (t_end unless it stopped early)
  long steps = 0;            ///< bracketing steps (matrix-vector products with E_q)
  long searched_steps = 0;   ///< steps where the whole-step exclusion failed and the bisection ran
  long jumps = 0;            ///< switches across a plane (events recorded in the arc)
  long newton_iterations = 0;  ///< iterations of the safeguarded root refinement, summed over all brackets
  double wall_time_s = 0.0;  ///< wall-clock time of run(), in seconds
  /// True when the run reached t_end.
  bool ok() const { return termination == Termination::reached_end_time; }
  /// One line: termination, t_final, steps (searched), jumps, Newton iterations, time in ms and the message if any.
  std::string brief_report() const;
};

/// The precomputed propagators of one system and input; run() may be called many times.
class ExactPwlSimulator {
 public:
  /// Validates system and options (ModelError / ArgumentError) and precomputes per mode.
  ExactPwlSimulator(SignSwitchedLinearSystem system, SinusoidalInput input, ExactPwlOptions options);

  /// Runs from (t0, x0) to options.t_end and appends to `arc` (reset to this system's modes if it
  /// is empty or has other modes). The initial mode follows the signs of H_i^T x0 (<= 0: bit
  /// clear); on a plane (within rounding) it is the side the flow moves into under the input, the
  /// sign of the first significant Taylor coefficient of H_i^T x(t) (the beam at rest moves into
  /// H^T x > 0 by u'(0) > 0), and the side H_i^T x <= 0 if the flow stays on the plane. Throws
  /// ArgumentError for a wrong-sized or non-finite x0, and for x0 on a plane that both sides'
  /// flows leave (either could be the start) or that both enter (sliding).
  ExactPwlSummary run(double t0, const Vector& x0, HybridArc& arc);

  /// The system the propagators were computed for (the simulator's own copy).
  const SignSwitchedLinearSystem& system() const { return system_; }
  /// h_q of each mode.
  const std::vector<double>& bracketing_steps() const { return steps_; }

 private:
  // Taylor series of exp(A_aug,q tau) z into out (uses work_ vectors).
  void propagate_series(int q, double tau, const Vector& z, Vector& out);
  // The mode of the state in z_ (see run()).
  int start_mode();
  // Which way H_i^T x moves from z_ under mode q's flow: the sign of its first coefficient beyond
  // rounding (0: none, at rest on the plane); on_plane says whether g itself is within rounding.
  int leaving_side(int q, std::size_t i, bool& on_plane);
  SignSwitchedLinearSystem system_;
  SinusoidalInput input_;
  ExactPwlOptions options_;
  int n_ = 0;
  std::vector<double> steps_;
  std::vector<Matrix> A_aug_;
  std::vector<Matrix> E_;
  std::vector<Matrix> R_;  // per mode: (k * (d + 1)) x (n + 2), plane i's rows at i * (d + 1)
  Vector z_, z_next_, term_, term_next_, coeffs_, shifted_;
};

/// One-call form for a PWL system of two modes (SignSwitchedLinearSystem::from(system)).
ExactPwlSummary simulate_pwl_exact(const PwlSystem& system, const SinusoidalInput& input, double t0,
                                   const Vector& x0, const ExactPwlOptions& options, HybridArc& arc);

}  // namespace hysim
