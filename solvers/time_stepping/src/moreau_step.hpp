#pragma once
// Internal: the precomputed linear step and the one-step generalized-equation solver of the
// Moreau scheme (see moreau.hpp for the formulas). Everything a step needs is allocated here,
// once, so the step loop itself allocates nothing.
#include <Eigen/LU>
#include <vector>

#include "hysim/core/lure_system.hpp"
#include "hysim/core/set_valued/diagonal_map.hpp"

namespace hysim::detail {

/// How the step problem  v = v_free - M lambda, lambda in rho(v)  can be solved.
enum class StepStructure {
  /// M lower triangular (l = 1, decoupled contacts with a diagonal M, a plant + observer stacking
  /// whose W is block lower triangular): component i only sees the multipliers j < i, so forward
  /// substitution with one scalar resolvent per component is the exact solution.
  lower_triangular,
  upper_triangular,  ///< the same, backward
  coupled,           ///< anything else: semismooth Newton
};

/// Off-triangle entries of M with |M_ij| <= kStructureTolerance max|M| count as zero. A structurally
/// zero entry of H W G comes out of the factorization of I - h theta A as exactly 0 or as rounding
/// of a few ulps of the largest entry (pivoting mixes the blocks); a real coupling that small moves
/// v by less than 1e-14 |M| |lambda|, two orders below the Newton tolerance (1e-12 (1 + |v_free|))
/// the coupled solve would stop at, so treating it as zero gives the same answer to that tolerance.
inline constexpr double kStructureTolerance = 1e-14;

/// The structure of an l x l step matrix M (tolerance kStructureTolerance relative to max|M|).
StepStructure detect_structure(const Matrix& M);

/// x_{k+1} = propagate x_k + input_gain u_theta - WG lambda,  v = H x_{k+1} + D u_{k+1}.
struct StepOperator {
  double h = 0.0;
  Matrix propagate;   ///< W (I + h (1 - theta) A),  W = (I - h theta A)^{-1}
  Matrix input_gain;  ///< h W B
  Matrix WG;          ///< h W G: how the multiplier moves the state over one step
  Matrix M;           ///< H WG: how it moves v (the Delassus operator of the step problem)
  StepStructure structure = StepStructure::coupled;  ///< detect_structure(M)
};

/// dst = M x. For the small matrices of a few contacts (at most 64 entries) a plain loop over the
/// column-major storage, row by row with one accumulator per entry (the order of lazyProduct):
/// Eigen's dynamic-size products (GEMV dispatch, or lazyProduct's evaluator and Ref set-up) cost
/// several times the arithmetic there. The blocked kernel for large matrices.
void multiply(const Matrix& M, ConstVectorRef x, VectorRef dst);
/// out = x - M lambda, with M lambda summed as multiply() sums it (M of at most 64 entries).
void subtract_product(const Matrix& M, const double* lambda, const double* x, double* out);
/// True if predict_small() applies: op.propagate, op.input_gain, op.WG and system.H each have at
/// most 64 entries (so multiply() would take its plain loop for every one of them).
bool small_prediction(const StepOperator& op, const LureSystem& system);
/// The dense prediction without a theta split: x_free = propagate x + input_gain u_theta,
/// v_free = H x_free + D u_next, in one pass with exactly the sums (and so the rounding) of
/// multiply() for each product. Requires small_prediction(op, system).
void predict_small(const StepOperator& op, const LureSystem& system, const double* x, const double* u_theta,
                   ConstVectorRef u_next, double* x_free, VectorRef v_free);

/// Throws ModelError if I - h theta A is singular or M has a non-positive diagonal entry (then the
/// multiplier does not oppose v and the step problem has no unique solution).
StepOperator make_step_operator(const LureSystem& system, double h, double theta);

struct StepResult {
  bool converged = true;
  int iterations = 0;
  double residual = 0.0;  ///< |v - v_free + M lambda|_inf + dist(lambda, rho(v))
};

/// Solves  v = v_free - M lambda,  lambda in rho(v): by substitution when op.structure is
/// triangular, else by semismooth Newton (or always by Newton with `force_newton`, for tests).
class StepSolver {
 public:
  StepSolver(const DiagonalMap& rho, int max_iterations, double tolerance);
  /// `lambda` holds the previous multiplier on entry (the Newton start for a coupled M).
  StepResult solve(const StepOperator& op, ConstVectorRef v_free, VectorRef v, VectorRef lambda, bool force_newton = false);

 private:
  StepResult solve_lower(const StepOperator& op, ConstVectorRef v_free, VectorRef v, VectorRef lambda) const;
  StepResult solve_upper(const StepOperator& op, ConstVectorRef v_free, VectorRef v, VectorRef lambda) const;
  StepResult solve_coupled(const StepOperator& op, ConstVectorRef v_free, VectorRef v, VectorRef lambda);
  // Phi(lambda) into phi_, the resolvent point into v_; returns |Phi|_2.
  double evaluate(const StepOperator& op, ConstVectorRef v_free, ConstVectorRef lambda);
  // |v - v_free + M lambda|_inf + dist(lambda, rho(v)) for a substitution solve.
  double substitution_residual(const StepOperator& op, ConstVectorRef v_free, ConstVectorRef v, ConstVectorRef lambda) const;

  const DiagonalMap& rho_;
  std::vector<const ScalarSetValuedMap*> maps_;  // rho_'s components, without the shared_ptr and bounds check per call
  int max_iterations_;
  double tolerance_;
  Vector gamma_, v_, w_, resolved_, phi_, step_, trial_, slopes_;
  Matrix jacobian_;
  Eigen::PartialPivLU<Matrix> lu_;
};

}  // namespace hysim::detail
