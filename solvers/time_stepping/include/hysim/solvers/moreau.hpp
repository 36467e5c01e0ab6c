#pragma once
// Moreau-type time-stepping for the Lur'e inclusion
//
//   xdot in A x + B u(t) - G rho(H x + D u),   rho maximal monotone (a DiagonalMap),
//
// theta-method in the linear part, fully implicit in the set-valued part. One step of size h:
//
//   (I - h theta A) x_{k+1} = (I + h (1 - theta) A) x_k + h B (theta u_{k+1} + (1 - theta) u_k) - h G lambda_{k+1}
//   lambda_{k+1} in rho(v_{k+1}),   v_{k+1} = H x_{k+1} + D u_{k+1}
//
// With W = (I - h theta A)^{-1} (factorized once per step size) this is x_{k+1} = x_free - h W G lambda,
// v = v_free - M lambda, M = h H W G: the one-step generalized equation  v_free in v + M rho(v).
//   l = 1:  v = (I + M rho)^{-1}(v_free), the resolvent of the map (exact for piecewise-linear maps).
//   l > 1:  semismooth Newton on  Phi(lambda)_i = v_i - (I + g_i rho_i)^{-1}(v_i + g_i lambda_i),
//           v = v_free - M lambda, g_i = M_ii, with a backtracking line search; its residual is reported.
//
// Phases: each step is classified by where v lies (ScalarSetValuedMap::region): on a set-valued
// point ("stick": the multiplier is inside a set value) or on a branch ("slip+", "slip-"). The arc's
// modes are DiagonalMap::phase_names(); a phase change between steps k and k+1 is logged as an event
// at t_{k+1} (x- = x+ = x_{k+1}) labelled "<from>-><to>", the same labels as the transitions of
// make_stick_slip_automaton(), so event logs of the two paradigms compare directly. The transition
// time is thus known to within one step h, and the arc's sample just before such a jump holds
// x_{k+1} under the old phase's name. A velocity reversal (slip- straight to slip+) may show as
// slip- -> stick -> slip+ with a stick of one step, when the bracketing step ends exactly on v = 0.
//
// Stuck components are exact: the resolvent returns s itself, and when a row of H has a single
// non-zero entry the corresponding state entry is set so that H x + D u = s holds in floating point
// (an implicit scheme has no chattering; rounding would otherwise leave |v| ~ 1e-17).
//
//   MoreauOptions opt;  opt.h = 1e-3;  opt.t_end = 10.0;
//   MoreauState state = make_moreau_state(relay_system, SignMap(-1, 1), x0);
//   HybridArc arc;
//   MoreauSummary s = simulate_moreau(relay_system, SignMap(-1, 1), state, opt, arc);
//   fmt::print("{}\n", s.brief_report());
//
// Misuse throws: invalid options or state (ArgumentError), an inconsistent system or a map that is
// not monotone (ModelError: the message gives the slope found and says a loop transformation is
// needed, see loop_transformation.hpp). The loop allocates nothing beyond the arc's own storage
// (reserved up front for the expected samples) and the first use of each event label.
#include <memory>
#include <string>

#include "hysim/core/constant_input.hpp"
#include "hysim/core/context.hpp"
#include "hysim/core/hybrid_arc.hpp"
#include "hysim/core/lure_system.hpp"
#include "hysim/core/set_valued/diagonal_map.hpp"
#include "hysim/core/set_valued/monotonicity.hpp"
#include "hysim/core/termination.hpp"

namespace hysim {

struct MoreauOptions {
  double t_end = 1.0;
  double h = 1e-3;             ///< step size; the last step is shortened to land on t_end
  double theta = 1.0;          ///< in [1/2, 1]: 1 is backward Euler, 1/2 the trapezoidal rule (linear part only)
  int record_every = 1;        ///< store every record_every-th step (phase changes and t_end always)
  long max_steps = 100000000;  ///< refuse runs that would need more steps than this
  int newton_max_iterations = 50;  ///< l > 1 only
  double newton_tolerance = 1e-12;  ///< l > 1: |Phi|_inf <= tol (1 + |v_free|_inf)
  MonotonicityScan monotonicity = {};  ///< how rho is checked before the run

  /// Empty when valid, otherwise every problem, one per line.
  std::string validate() const;
};

/// The run-time state: everything that changes during a run. The system and the map stay const.
struct MoreauState {
  double t = 0.0;
  Vector x;
  Vector lambda;          ///< the last multiplier (lambda_k in rho(v_k))
  std::size_t phase = 0;  ///< DiagonalMap::phase(v_k)
  int jump_index = 0;     ///< phase changes so far
  InputSignal input = {};  ///< u(t); empty means u = 0
};

/// A state at (t0, x0) with lambda the least-norm selection of rho(v0), v0 = H x0 + D u(t0), and the
/// phase of v0. For l = 1 with v0 on a set-valued point, the phase and lambda come from the
/// multiplier that would hold v still, H (A x0 + B u) / (H G): stick if it lies in rho(v0), else the
/// slip phase on the side it pushes to (as stick_slip_initial_mode() does for the automaton). Throws
/// ArgumentError on a dimension mismatch or non-finite x0 / t0, ModelError for an invalid system.
MoreauState make_moreau_state(const LureSystem& system, const DiagonalMap& rho, const Vector& x0, double t0 = 0.0,
                              InputSignal input = {});

struct MoreauSummary {
  Termination termination = Termination::not_run;
  std::string message = "simulate_moreau was never called";
  double t_final = 0.0;
  long steps = 0;
  long phase_changes = 0;
  long stick_steps = 0;          ///< steps that ended in a stick phase
  double max_step_residual = 0.0;  ///< max over steps of |v - v_free + M lambda| + dist(lambda, rho(v))
  long newton_iterations = 0;    ///< l > 1: total semismooth Newton iterations
  double h_used = 0.0;
  double theta_used = 1.0;
  double wall_time_s = 0.0;

  bool ok() const { return termination == Termination::reached_end_time; }
  std::string brief_report() const;
  /// One line per figure.
  std::string full_report() const;
};

/// Runs state to options.t_end: MoreauStepper(system, rho, options).advance_to(options.t_end, ...).
MoreauSummary simulate_moreau(const LureSystem& system, const DiagonalMap& rho, MoreauState& state,
                              const MoreauOptions& options, HybridArc& arc);

/// The same scheme, set up once for many runs or for a run in pieces (co-simulation, restarts):
/// the constructor validates the options, the system and the map, refuses a non-monotone map and
/// factorizes the step; advance_to() then only steps (options.t_end is not used by it).
///
///   MoreauStepper stepper(system, rho, options);
///   for (double t = 0.1; t <= 10.0; t += 0.1) stepper.advance_to(t, state, arc);  // one arc, appended
class MoreauStepper {
 public:
  MoreauStepper(LureSystem system, DiagonalMap rho, const MoreauOptions& options);
  ~MoreauStepper();
  MoreauStepper(MoreauStepper&&) noexcept;
  MoreauStepper& operator=(MoreauStepper&&) noexcept;

  /// Advances `state` to t_end (>= state.t) and appends to `arc`. Throws ArgumentError for a state
  /// of the wrong size, non-finite, or past t_end.
  MoreauSummary advance_to(double t_end, MoreauState& state, HybridArc& arc);

  const LureSystem& system() const;
  const DiagonalMap& map() const;
  const MoreauOptions& options() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace hysim
