#pragma once
// Internal: the Moreau step for large sparse systems (moreau.hpp, "Linear algebra"), which never
// forms W = (I - h theta A)^{-1}, the dense propagator or the dense Delassus operator M = h H W G.
//
//   predict:  (I - h theta A) x_free = (I + h (1 - theta) A) x_k + h B u_theta - h G lambda_explicit
//             v_free = H x_free + D u_{k+1}          (lambda_explicit: the theta-splitting's
//             (1 - theta) phi(v_k), empty without splitting; the map is the step map then)
//   solve:    the semismooth Newton of the dense path (MoreauStepSolver, core/set_valued/moreau_step_problem.hpp), the same iterates and line
//             search, carried in (x, lambda) with x = x_free - (I - h theta A)^{-1} h G lambda kept
//             exact. Its Newton system  J dlambda = -Phi,  J = -(I - S) M - S diag(g),  is
//             solved through the augmented sparse system
//                 [ I - h theta A        h G      ] [dx     ]   [  0   ]
//                 [ (I - S) H         -S diag(g)  ] [dlambda] = [ -Phi ]
//             (S = diag of the resolvent derivatives, g = diag(M)), whose pattern is fixed: its
//             first block row keeps dx = -W h G dlambda, so H dx = -M dlambda and the second block
//             row is exactly J dlambda = -Phi. The factorization depends only on (h, S): it is
//             kept while S repeats, which for piecewise-linear maps is every step between phase
//             changes (then a Newton iteration is one band solve).
//   l = 1:    the resolvent of the dense path, with M and W h G computed once per step size.
//
// Both systems are band systems after a reverse Cuthill-McKee reordering (band_lu.hpp): for a
// chain of N masses with a contact each the bandwidths are constants, so a step costs O(N).
// diag(M) costs l band solves once per step size (O(l n) for a chain).
#include <utility>
#include <vector>

#include <Eigen/SparseCore>

#include "band_lu.hpp"
#include "hysim/core/lure_system.hpp"
#include "hysim/core/set_valued/diagonal_map.hpp"
#include "hysim/core/set_valued/moreau_step_problem.hpp"

namespace hysim::detail {

/// The automatic choice of moreau.hpp: n >= 32, A at most 10 % non-zero, and the band storage
/// of the reordered augmented system at most a quarter of its dense storage.
bool sparse_step_pays(const LureSystem& system);

class SparseStepper {
 public:
  /// Factorizes for step size h; throws ModelError as make_moreau_step_operator() does (I - h theta A
  /// singular, or a non-positive diagonal entry of M).
  SparseStepper(const LureSystem& system, const DiagonalMap& rho, double h, double theta, int max_iterations,
                double tolerance);

  /// Factorizes for step size h now (as the dense path does before a run's shortened last step),
  /// so that the step loop does not. Only the first step size and the latest other one are kept.
  void prepare(double h) { step_size(h); }
  /// x_free and v_free of a step of size h (u_theta = theta u_{k+1} + (1 - theta) u_k), with
  /// x_free -= W h G explicit_lambda unless that is empty (the theta-splitting's explicit part),
  /// and the state x_free - W h G lambda_start of the Newton start (same band pass).
  void predict(double h, ConstVectorRef x, ConstVectorRef lambda_start, ConstVectorRef u_theta, ConstVectorRef u_next,
               ConstVectorRef explicit_lambda, VectorRef x_free, VectorRef v_free);
  /// v = H x + D u with the sparse H and D.
  void feedback(ConstVectorRef x, ConstVectorRef u, VectorRef v) const;
  /// v = v_free - M lambda, lambda in rho(v); `lambda` holds on entry the lambda_start of the
  /// predict() just before. x_new is x_free - W h G lambda; v the resolvent point (stuck
  /// components exactly on their point).
  MoreauStepSolverReport solve(double h, ConstVectorRef x_free, ConstVectorRef v_free, ConstVectorRef u_next, VectorRef lambda,
                   VectorRef v, VectorRef x_new);

  /// Factorizations of the augmented Newton system so far (the only work that depends on the phases).
  long newton_factorizations() const { return newton_factorizations_; }
  int augmented_lower_bandwidth() const { return augmented_.lower_bandwidth(); }
  int augmented_upper_bandwidth() const { return augmented_.upper_bandwidth(); }

 private:
  using Sparse = Eigen::SparseMatrix<double, Eigen::RowMajor>;
  struct StepSize {
    double h = 0.0;
    BandSystem implicit;  // I - h theta A
    Vector gamma;         // diag(M)
    Vector wg;            // W h G for l = 1
  };
  StepSize make_step_size(double h) const;
  StepSize& step_size(double h);  // a step size other than the first is factorized once per new size
  // v_ = H x + D u, w_ = v_ + g lambda, resolved_ = the resolvent of w_, phi_ = v_ - resolved_; |phi_|_2.
  double evaluate(const StepSize& op, ConstVectorRef x, ConstVectorRef u_next, ConstVectorRef lambda);
  bool factorize_newton(const StepSize& op);

  const DiagonalMap& rho_;
  int n_ = 0, l_ = 0, m_ = 0;
  double theta_ = 1.0;
  int max_iterations_ = 50;
  double tolerance_ = 1e-12;
  Sparse A_, B_, G_, H_, D_;
  StepSize regular_, other_;
  BandSystem augmented_;
  bool augmented_valid_ = false;
  double augmented_h_ = 0.0;
  Vector augmented_slopes_;
  long newton_factorizations_ = 0;
  Vector v_, w_, resolved_, phi_, slopes_, trial_lambda_, x_, trial_x_, rhs_;
};

}  // namespace hysim::detail
