#pragma once
// The Lur'e observer (10) as it runs next to an experiment: one call per sample of period h, fed
// the measured y_k and the applied u_k, held over [t_k, t_k + h) (zero-order hold). One step is a
// Moreau step of the observer's inclusion (LureObserver::observer_inclusion()), backward Euler in the
// linear part and implicit in the set-valued part:
//
//   xhat_{k+1} = W xhat_k + h W ([B L] [u_k; y_k]) - h W G w_{k+1},    W = (I - h (A - L C))^{-1}
//   w_{k+1} in rho(v_{k+1}),   v_{k+1} = (H - K C) xhat_{k+1} + [D K] [u_k; y_k].
//
// That is the Moreau step with theta = 1 (core/set_valued/moreau_step_problem.hpp) of the
// observer's inclusion with its input (u_k, y_k) held over the sample, and this class runs exactly
// that step, so it gives the numbers of MoreauStepper (theta = 1, default Newton options) on
// observer_inclusion() with that input held; observers/ does not link the solvers, so the step lives
// in core. The step problem v_free in v + M rho(v), M = h (H - K C) W G, is solved by substitution
// with the scalar resolvents when M is triangular (l = 1 always), else by semismooth Newton from
// the previous multiplier; a solve that does not converge is reported, not hidden.
//
// Against the observer fed the continuous y, the error is O(h) (hold of y, Euler step).
//
//   SampledLureObserver observer(LureObserver(loop.inclusion, L, K), /*h=*/1e-3);
//   SampledObserverState s = observer.make_state(xhat0, y0, u0);
//   for (...) { if (!observer.step(s, y_k, u_k).converged) stop(); use(s.xhat); }  // allocates nothing
#include <string>
#include <vector>

#include "hysim/core/set_valued/moreau_step_problem.hpp"
#include "hysim/observers/lure_observer.hpp"
#include "hysim/observers/sampled_observer_state.hpp"

namespace hysim {

/// How one step's problem v_free in v + M rho(v) was solved.
struct SampledLureStepReport {
  bool converged = true;  ///< false: the solve failed and the state was left as it was
  int iterations = 0;     ///< Newton iterations of a coupled M; 1 for a substitution (triangular M, l = 1)
  double residual = 0.0;  ///< |v - v_free + M w|_inf + dist(w, rho(v)) of the step problem
};

/// The defaults are MoreauOptions' (newton_max_iterations, newton_tolerance).
struct SampledLureOptions {
  int max_iterations = 50;   ///< coupled M only
  double tolerance = 1e-12;  ///< coupled M: |Phi|_inf <= tolerance (1 + |v_free|_inf)
};

/// The Lur'e observer (10) stepped once per sample by a Moreau step (theta = 1) of its inclusion, with (u, y) held.
class SampledLureObserver {
 public:
  /// Throws ArgumentError for h not finite and > 0 or invalid options, ModelError if I - h (A - L C)
  /// is singular or M has a non-positive diagonal entry (the multiplier would not oppose v).
  SampledLureObserver(LureObserver observer, double h, SampledLureOptions options = {});

  /// The state at (t0, xhat0) with the multiplier the least-norm element of rho(v_hat(0)), where
  /// v_hat(0) = (H - K C) xhat0 + [D K] [u0; y0], and its phase. Throws ArgumentError for wrong sizes
  /// or non-finite entries.
  SampledObserverState make_state(const Vector& xhat0, const Vector& y0, const Vector& u0, double t0 = 0.0) const;

  /// Advances `state` by one sample: t += h. A step problem that does not converge leaves the
  /// state as it was (report.converged is false). Throws ArgumentError for y or u of the wrong
  /// size or not finite, or a state of the wrong size. Allocation-free.
  SampledLureStepReport step(SampledObserverState& state, ConstVectorRef y, ConstVectorRef u);

  /// h [s], the period every step() advances by.
  double sample_period() const { return h_; }
  /// The observer description (plant and gains L, K) it steps.
  const LureObserver& observer() const { return observer_; }
  /// Names of the phases state.mode indexes (DiagonalMap::phase_names()).
  const std::vector<std::string>& phase_names() const { return phase_names_; }
  /// The step's linear part (W, M and the structure that decides how the step problem is solved).
  const MoreauStepOperator& step_operator() const { return op_; }

 private:
  LureObserver observer_;
  LureSystem system_;  // the observer's inclusion, input (u, y)
  double h_;
  SampledLureOptions options_;
  std::vector<std::string> phase_names_;
  MoreauStepOperator op_;
  MoreauStepSolver solver_;
  Vector held_, x_free_, v_free_, v_, x_next_, lambda_;
  std::vector<int> regions_;
};

}  // namespace hysim
