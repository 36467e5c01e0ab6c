#pragma once
// Internal: the precomputed linear step and the one-step generalized-equation solver of the
// Moreau scheme (see moreau.hpp for the formulas). Everything a step needs is allocated here,
// once, so the step loop itself allocates nothing.
#include <Eigen/LU>

#include "hysim/core/lure_system.hpp"
#include "hysim/core/set_valued/diagonal_map.hpp"

namespace hysim::detail {

/// x_{k+1} = propagate x_k + input_gain u_theta - WG lambda,  v = H x_{k+1} + D u_{k+1}.
struct StepOperator {
  double h = 0.0;
  Matrix propagate;   ///< W (I + h (1 - theta) A),  W = (I - h theta A)^{-1}
  Matrix input_gain;  ///< h W B
  Matrix WG;          ///< h W G: how the multiplier moves the state over one step
  Matrix M;           ///< H WG: how it moves v (the Delassus operator of the step problem)
};

/// Throws ModelError if I - h theta A is singular or M has a non-positive diagonal entry (then the
/// multiplier does not oppose v and the step problem has no unique solution).
StepOperator make_step_operator(const LureSystem& system, double h, double theta);

struct StepResult {
  bool converged = true;
  int iterations = 0;
  double residual = 0.0;  ///< |v - v_free + M lambda|_inf + dist(lambda, rho(v))
};

/// Solves  v = v_free - M lambda,  lambda in rho(v).
class StepSolver {
 public:
  StepSolver(const DiagonalMap& rho, int max_iterations, double tolerance);
  /// `lambda` holds the previous multiplier on entry (the Newton start for l > 1).
  StepResult solve(const StepOperator& op, ConstVectorRef v_free, VectorRef v, VectorRef lambda);

 private:
  StepResult solve_scalar(const StepOperator& op, ConstVectorRef v_free, VectorRef v, VectorRef lambda) const;
  StepResult solve_coupled(const StepOperator& op, ConstVectorRef v_free, VectorRef v, VectorRef lambda);
  // Phi(lambda) into phi_, the resolvent point into v_; returns |Phi|_2.
  double evaluate(const StepOperator& op, ConstVectorRef v_free, ConstVectorRef lambda);

  const DiagonalMap& rho_;
  int max_iterations_;
  double tolerance_;
  Vector gamma_, v_, w_, resolved_, phi_, step_, trial_, slopes_;
  Matrix jacobian_;
  Eigen::PartialPivLU<Matrix> lu_;
};

}  // namespace hysim::detail
