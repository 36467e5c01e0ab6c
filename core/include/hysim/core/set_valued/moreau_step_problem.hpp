#pragma once
// One step of the Moreau scheme for a Lur'e inclusion  xdot in A x + B u - G rho(H x + D u): the
// linear part precomputed for a step size (MoreauStepOperator) and the solver of the step problem
//
//   v = v_free - M lambda,   lambda in rho(v),   M = h H (I - h theta A)^{-1} G,
//
// (MoreauStepSolver). A step from (t_k, x_k) with inputs u_k, u_{k+1}:
//
//   x_free  = W (I + h (1 - theta) A) x_k + h W B u_theta,   u_theta = theta u_{k+1} + (1 - theta) u_k
//   v_free  = H x_free + D u_{k+1}
//   solve   v = v_free - M lambda, lambda in rho(v)
//   x_{k+1} = x_free - h W G lambda,   W = (I - h theta A)^{-1}
//
// and for a row i of H that reads one state entry j only, while v_i sits on a set-valued point
// of rho_i (stuck), x_{k+1}[j] = (v_i - D_i u_{k+1}) / H_ij exactly, so a stuck velocity is the
// point itself and not the point plus rounding. MoreauStepper (solvers/time_stepping) runs this
// step, adding the theta-splitting of a law's smooth part, the phase bookkeeping and the
// recording; SampledLureObserver (observers/) is this step with theta = 1 for the observer's
// inclusion with its input (u_k, y_k) held over the sample. Everything here is plain Eigen.
//
//   const MoreauStepOperator op = make_moreau_step_operator(system, /*h=*/1e-3, /*theta=*/1.0);
//   MoreauStepSolver solver(rho);                   // its work memory, sized for rho once
//   Vector x_free(n), v_free(l), v(l), lambda = lambda_k;   // lambda_k: the Newton start
//   std::vector<int> regions(l);
//   op.predict(system, x, u_theta, u_next, x_free, v_free);   // allocates nothing from here on
//   if (!solver.solve(op, v_free, v, lambda).converged) stop();
//   op.correct(x_free, lambda, x_next);
//   rho.regions(v, regions);
//   op.impose_stuck(system, regions, v, u_next, x_next);
//
// A triangular M (one contact; decoupled contacts; a plant and its observer stacked, whose W is
// block lower triangular) is solved exactly by substitution, one scalar resolvent per component.
// Any other M goes by semismooth Newton on Phi(lambda) = v - (I + g rho)^{-1}(v + g lambda),
// g = diag(M), with a backtracking line search on |Phi|; it starts from the lambda passed in
// (the previous step's multiplier is a good start). The problem has one solution when rho is
// maximal monotone and M is positive definite (or triangular with a positive diagonal).
#include <span>
#include <string_view>
#include <vector>

#include <Eigen/LU>

#include "hysim/core/lure_system.hpp"
#include "hysim/core/set_valued/diagonal_map.hpp"
#include "hysim/core/types.hpp"

namespace hysim {

/// How the step problem can be solved.
enum class MoreauStepStructure {
  /// M lower triangular: component i only sees the multipliers j < i, so forward substitution
  /// with one scalar resolvent per component is the exact solution.
  lower_triangular,
  upper_triangular,  ///< the same, backward
  coupled,           ///< anything else: semismooth Newton
};

/// The enumerator's name: "lower_triangular", "upper_triangular" or "coupled".
std::string_view to_string(MoreauStepStructure structure);

/// Off-triangle entries of M with |M_ij| <= kMoreauStructureTolerance max|M| count as zero. A
/// structurally zero entry of H W G comes out of the factorization of I - h theta A as exactly 0
/// or as rounding of a few ulps of the largest entry (pivoting mixes the blocks); a real coupling
/// that small moves v by less than 1e-14 |M| |lambda|, two orders below the Newton tolerance
/// (1e-12 (1 + |v_free|)) the coupled solve would stop at, so treating it as zero gives the same
/// answer to that tolerance.
inline constexpr double kMoreauStructureTolerance = 1e-14;

/// The structure of an l x l step matrix M (tolerance kMoreauStructureTolerance relative to max|M|).
MoreauStepStructure detect_step_structure(const Matrix& M);

/// Per row i of H: the one state entry j it reads (H_ij the only non-zero of the row), or -1.
std::vector<Eigen::Index> single_entry_rows(const Matrix& H);

/// The linear part of one step of size h. A description: const once made, shared by any number
/// of runs; the per-run work memory is the caller's (and MoreauStepSolver's).
struct MoreauStepOperator {
  double h = 0.0;      ///< The step size the operator was made for (time units of the system).
  double theta = 1.0;  ///< Weight of x_{k+1} in the theta-method on the linear part (1: implicit Euler).
  Matrix propagate;   ///< W (I + h (1 - theta) A),  W = (I - h theta A)^{-1}
  Matrix input_gain;  ///< h W B
  Matrix WG;          ///< h W G: how the multiplier moves the state over one step
  Matrix M;           ///< H WG: how it moves v (the Delassus operator of the step problem)
  MoreauStepStructure structure = MoreauStepStructure::coupled;  ///< detect_step_structure(M)
  std::vector<Eigen::Index> exact_entry;  ///< single_entry_rows(H): where impose_stuck() writes

  /// x_free = propagate x + input_gain u_theta,  v_free = H x_free + D u_next. For the small
  /// matrices of a few states and contacts (each product at most 64 entries) one pass of plain
  /// loops, with the sums (and so the rounding) of detail::multiply(); Eigen's kernels beyond.
  void predict(const LureSystem& system, ConstVectorRef x, ConstVectorRef u_theta, ConstVectorRef u_next,
               VectorRef x_free, VectorRef v_free) const;
  /// x_next = x_free - WG lambda (x_next must not alias x_free or lambda).
  void correct(ConstVectorRef x_free, ConstVectorRef lambda, VectorRef x_next) const;
  /// For each row i in exact_entry whose component sticks (regions[i] a stick region of rho_i:
  /// pass rho.regions(v)), x_next[j] = (v_i - D_i u_next) / H_ij.
  void impose_stuck(const LureSystem& system, std::span<const int> regions, ConstVectorRef v, ConstVectorRef u_next,
                    VectorRef x_next) const;
};

/// Factorizes I - h theta A once. Throws ModelError, its message starting with `caller`, if
/// I - h theta A is singular (reciprocal condition <= 1e-14) or M has a diagonal entry that is not
/// > 0 (then the multiplier does not oppose v and the step problem has no unique solution).
MoreauStepOperator make_moreau_step_operator(const LureSystem& system, double h, double theta = 1.0,
                                             std::string_view caller = "make_moreau_step_operator");

/// The outcome of one MoreauStepSolver::solve().
struct MoreauStepSolverReport {
  bool converged = true;  ///< Always true for a substitution; for Newton, whether |Phi|_inf met the tolerance within max_iterations
  int iterations = 0;     ///< Newton iterations of a coupled solve; 1 for a substitution
  double residual = 0.0;  ///< |v - v_free + M lambda|_inf + dist(lambda, rho(v))
};

/// Solves  v = v_free - M lambda,  lambda in rho(v)  for any MoreauStepOperator of a system with
/// this map: by substitution when op.structure is triangular, else by semismooth Newton. Holds
/// the work memory (sized once, for rho): solve() allocates nothing. Keeps its own copy of rho
/// (copies of a DiagonalMap share the components), so it may be copied and moved.
class MoreauStepSolver {
 public:
  /// Newton stops when |Phi|_inf <= tolerance (1 + |v_free|_inf), or fails after max_iterations.
  /// Throws ArgumentError for an empty map, max_iterations < 1 or tolerance not > 0.
  explicit MoreauStepSolver(DiagonalMap rho, int max_iterations = 50, double tolerance = 1e-12);

  /// `lambda` holds the Newton start on entry (the previous multiplier; ignored by substitution)
  /// and the multiplier on exit; v the resolvent point (a stuck component exactly on its point).
  /// `force_newton` takes the Newton path whatever the structure of a map of two or more components
  /// (for tests of the two paths); a one-component map always takes its closed-form resolvent.
  MoreauStepSolverReport solve(const MoreauStepOperator& op, ConstVectorRef v_free, VectorRef v, VectorRef lambda,
                               bool force_newton = false);
  /// The same on the vectors' storage (each of size l), for a step loop: no Ref made per call.
  MoreauStepSolverReport solve(const MoreauStepOperator& op, const double* v_free, double* v, double* lambda);

  /// The solver's copy of rho (sharing the components of the map it was made with).
  const DiagonalMap& map() const { return rho_; }
  /// The Newton iteration limit given at construction (>= 1).
  int max_iterations() const { return max_iterations_; }
  /// The relative Newton tolerance given at construction: stop when |Phi|_inf <= tolerance (1 + |v_free|_inf).
  double tolerance() const { return tolerance_; }

 private:
  MoreauStepSolverReport solve_lower(const MoreauStepOperator& op, const double* v_free, double* v, double* lambda);
  MoreauStepSolverReport solve_upper(const MoreauStepOperator& op, const double* v_free, double* v, double* lambda);
  MoreauStepSolverReport solve_coupled(const MoreauStepOperator& op, ConstVectorRef v_free, VectorRef v, VectorRef lambda);
  // Phi(lambda) into phi_, the resolvent point into resolved_; returns |Phi|_2.
  double evaluate(const MoreauStepOperator& op, ConstVectorRef v_free, ConstVectorRef lambda);
  // |v - v_free + M lambda|_inf + dist(lambda, rho(v)) for a substitution solve, rho(v) as the
  // resolvents left it in resolved_values_.
  double substitution_residual(const MoreauStepOperator& op, const double* v_free, const double* v,
                               const double* lambda) const;

  DiagonalMap rho_;
  std::vector<const ScalarSetValuedMap*> maps_;  // rho_'s components, without the shared_ptr and bounds check per call
  std::vector<Interval> resolved_values_;  // per component: rho_i(v_i) at the last substitution's resolvent point
  int max_iterations_;
  double tolerance_;
  Vector gamma_, v_, w_, resolved_, phi_, step_, trial_, slopes_;
  Matrix jacobian_;
  Eigen::PartialPivLU<Matrix> lu_;
};

/// Kernels shared by MoreauStepOperator and MoreauStepper, so that every path of a step sums its
/// products in one order; not API (they may change).
namespace detail {
/// dst = M x. For M of at most 64 entries a plain loop over the column-major storage, row by row
/// with one accumulator per entry: Eigen's dynamic-size products (GEMV dispatch, or lazyProduct's
/// evaluator and Ref set-up) cost several times the arithmetic there. Eigen's kernel beyond.
void multiply(const Matrix& M, ConstVectorRef x, VectorRef dst);
/// out = x - M lambda, with M lambda summed as multiply() sums it (M of at most 64 entries).
void subtract_product(const Matrix& M, const double* lambda, const double* x, double* out);
// MoreauStepOperator's predict, correct and impose_stuck on the vectors' storage (sizes as there).
// The methods only forward to these; MoreauStepper's loop calls them directly, since a
// Ref<const Vector> made per call (and its empty copy buffer released) is a few per cent of a
// small system's step.
void predict(const MoreauStepOperator& op, const LureSystem& system, const double* x, const double* u_theta,
             const double* u_next, double* x_free, double* v_free);
void correct(const MoreauStepOperator& op, const double* x_free, const double* lambda, double* x_next);
/// predict() and correct() in every case (feedthrough D u, any size).
void predict_any_size(const MoreauStepOperator& op, const LureSystem& system, const double* x, const double* u_theta,
                      const double* u_next, double* x_free, double* v_free);
void correct_any_size(const MoreauStepOperator& op, const double* x_free, const double* lambda, double* x_next);
/// Their kernels for a state of n <= 8 entries, indexed by n (0 unused; sums in multiply()'s
/// order), so that the dispatch below inlines into a step loop.
using PredictKernel = void (*)(const double* propagate, const double* input_gain, const double* H, Eigen::Index m,
                               Eigen::Index l, const double* x, const double* u_theta, double* x_free, double* v_free);
using CorrectKernel = void (*)(const double* WG, Eigen::Index l, const double* lambda, const double* x_free, double* x_next);
extern const PredictKernel predict_fixed_size_kernels[9];
extern const CorrectKernel correct_fixed_size_kernels[9];
void impose_stuck(const MoreauStepOperator& op, const LureSystem& system, const int* regions, const double* v,
                  const double* u_next, double* x_next);
}  // namespace detail

inline void detail::predict(const MoreauStepOperator& op, const LureSystem& system, const double* x, const double* u_theta,
                            const double* u_next, double* x_free, double* v_free) {
  const Eigen::Index n = op.propagate.rows();
  if (n <= 8 && op.input_gain.size() <= 64 && system.H.size() <= 64 && system.D.size() == 0) {
    predict_fixed_size_kernels[n](op.propagate.data(), op.input_gain.data(), system.H.data(), op.input_gain.cols(),
                                  system.H.rows(), x, u_theta, x_free, v_free);
    return;
  }
  predict_any_size(op, system, x, u_theta, u_next, x_free, v_free);
}

inline void detail::correct(const MoreauStepOperator& op, const double* x_free, const double* lambda, double* x_next) {
  if (op.WG.rows() <= 8 && op.WG.size() <= 64) {
    correct_fixed_size_kernels[op.WG.rows()](op.WG.data(), op.WG.cols(), lambda, x_free, x_next);
    return;
  }
  correct_any_size(op, x_free, lambda, x_next);
}

inline void MoreauStepOperator::predict(const LureSystem& system, ConstVectorRef x, ConstVectorRef u_theta,
                                        ConstVectorRef u_next, VectorRef x_free, VectorRef v_free) const {
  detail::predict(*this, system, x.data(), u_theta.data(), u_next.data(), x_free.data(), v_free.data());
}
inline void MoreauStepOperator::correct(ConstVectorRef x_free, ConstVectorRef lambda, VectorRef x_next) const {
  detail::correct(*this, x_free.data(), lambda.data(), x_next.data());
}
inline void MoreauStepOperator::impose_stuck(const LureSystem& system, std::span<const int> regions, ConstVectorRef v,
                                             ConstVectorRef u_next, VectorRef x_next) const {
  detail::impose_stuck(*this, system, regions.data(), v.data(), u_next.data(), x_next.data());
}

}  // namespace hysim
