#pragma once
// The linear complementarity problem of a contact step:
//
//   w = D z + b,   0 <= w  ⊥  z >= 0,
//
// D (k x k) symmetric positive definite — the Delassus matrix W_a^T Mhat^{-1} W_a of the active
// contacts a, positive definite when their gradients are independent — so the solution exists and
// is unique (D is a P-matrix).
//
// Algorithm: principal pivoting with Murty's least-index rule. A basis is the set of indices with
// z_i free (the others have z_i = 0); each iteration solves D_BB z_B = -b_B by Cholesky, and flips
// the least index that violates z_i >= 0 (in the basis) or w_i >= 0 (out of it). For a P-matrix
// this terminates from any starting basis, so the solver starts from the caller's (warm start:
// the previous step's contacts in compression, which is usually right, so a step costs one
// factorization). Sizes are bounded by the capacity given once: solve() allocates nothing.
// A positive semidefinite D (dependent contacts: two with the same gradient) may still have
// solutions: an index whose pivot fails is taken out of the basis (z_i = 0) and the pivoting goes
// on; if it is then the one to bring back, the problem is reported singular. Whatever the path,
// the residual check decides.
//
// Every solve returns a typed status and its residual is measured afterwards, independently of
// the pivoting: max_i max(-z_i, -w_i, |min(z_i, w_i)|) relative to |b|_inf, with w recomputed
// from z (b = 0 has the solution z = w = 0). A caller must not use z unless status == LcpStatus::solved.
//
//   LcpSolver lcp(64);                                   // capacity: at most 64 unknowns
//   LcpReport r = lcp.solve(D.data(), D.outerStride(), k, b.data(), z.data(), w.data(), basis.data());
//   if (r.status != LcpStatus::solved) ...               // to_string(r.status), r.residual
#include <string_view>
#include <vector>

#include "hysim/core/types.hpp"

namespace hysim {

/// How an LCP solve (LcpSolver, LemkeSolver) ended; only `solved` makes z usable.
enum class LcpStatus {
  solved,           ///< z, w satisfy the complementarity conditions to the tolerance
  pivot_limit,      ///< no solution after the maximum number of pivots
  singular,         ///< a dependent index (its pivot fails) would need z_i > 0: no solution found
  not_finite,       ///< D or b holds a NaN or Inf
  residual_too_large,  ///< the pivoting ended but the recomputed residual exceeds the tolerance
  ray,              ///< Lemke's method ended on a ray (lemke.hpp): for a copositive-plus D, no solution exists
};
/// The enumerator's name, as "pivot_limit"; "unknown" for a value outside the enumeration.
std::string_view to_string(LcpStatus status);

/// The complementarity residual of (z, w): max_i max(-z_i, -w_i, |min(z_i, w_i)|). Both solvers
/// measure their answer by it, with w recomputed from the matrix and z.
double complementarity_residual(int k, const double* z, const double* w);

/// The outcome of one LcpSolver or LemkeSolver solve: the status and how it was reached.
struct LcpReport {
  LcpStatus status = LcpStatus::solved;  ///< solved, or why not; z must not be used unless solved
  int pivots = 0;         ///< basis changes (0: the starting basis was the solution)
  double residual = 0.0;  ///< complementarity residual of the returned (z, w), relative to |b|_inf
  int failed_index = -1;  ///< singular: the index whose pivot failed, else -1
};

/// Principal pivoting (Murty's least-index rule) for an LCP with symmetric positive (semi)definite D, allocation-free.
class LcpSolver {
 public:
  /// Room for problems of up to `capacity` unknowns; `tolerance` bounds the relative residual;
  /// max_pivots 0 means 50 + 20 k for a k x k problem. Throws ArgumentError for capacity < 1, a
  /// tolerance not in (0, 1) or max_pivots < 0.
  explicit LcpSolver(int capacity, double tolerance = 1e-10, int max_pivots = 0);

  /// The largest number of unknowns k solve() accepts, fixed at construction.
  int capacity() const { return capacity_; }

  /// Solves the k x k problem; D column-major with leading dimension ld (only its lower triangle
  /// is read), b, z and w of length k. basis[i] != 0 on entry marks z_i free in the starting basis
  /// (all zero: start from z = 0); on exit it marks the final basis (z_i > 0 or w_i = 0 basic).
  LcpReport solve(const double* D, Eigen::Index ld, int k, const double* b, double* z, double* w, char* basis);

 private:
  bool factorize_basis(const double* D, Eigen::Index ld, int k, const char* basis, int& failed);

  int capacity_;
  double tolerance_;
  int max_pivots_;
  std::vector<int> index_;  // the basis, as indices
  Matrix chol_;             // Cholesky factor of D_BB (lower)
  Vector rhs_;
};

}  // namespace hysim
