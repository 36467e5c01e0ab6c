#pragma once
// Lemke's complementary pivoting method for the general linear complementarity problem
//
//   w = M z + q,   0 <= w  ⊥  z >= 0,
//
// with M any square matrix (not symmetric, not a P-matrix): the step problem of a first-order
// complementarity system with multiplier feedthrough (linear_complementarity_system.hpp; a diode
// bridge's M is monotone, M + M^T positive semidefinite, and singular). lcp.hpp's principal
// pivoting is the faster choice when M is symmetric positive definite (a contact step).
//
// The method adds an artificial variable z0 with covering vector d = 1, w = M z + q + d z0, starts
// from z = 0, z0 = -min q, and pivots by complementarity (the variable entering the basis is the
// complement of the one that just left it) until z0 leaves. Ties in the ratio test are broken
// lexicographically, which rules out cycling on degenerate problems. It ends either with a
// solution or on a ray (the entering column has no positive entry): for M copositive-plus (which
// includes positive semidefinite and positive matrices) a ray proves that no solution exists, and
// is reported as LcpStatus::ray. For other M a ray says only that this method found none.
//
// Warm start: the indices marked in `basis` on entry (a guess of those with z_i > 0, such as the
// previous step's) are tried first by one LU solve of M_BB z_B = -q_B; Lemke's method runs only if
// that point violates a sign condition. Every answer's residual is recomputed from M, q and z
// alone (lcp.hpp's complementarity_residual, relative to |q|_inf), whatever produced it. Sizes are
// bounded by the capacity given once: solve() allocates nothing.
//
//   LemkeSolver lemke(8);
//   std::vector<char> basis(k, 0);
//   LcpReport r = lemke.solve(M.data(), M.outerStride(), k, q.data(), z.data(), w.data(), basis.data());
//   if (r.status != LcpStatus::solved) ...   // ray: no solution (M copositive-plus)
#include <vector>

#include "hysim/core/complementarity/lcp.hpp"
#include "hysim/core/types.hpp"

namespace hysim {

/// Lemke's complementary pivoting for an LCP with any square M, warm-started from a guessed basis, allocation-free.
class LemkeSolver {
 public:
  /// Room for problems of up to `capacity` unknowns; `tolerance` bounds the relative residual;
  /// max_pivots 0 means 50 + 20 k for a k x k problem. Throws ArgumentError for capacity < 1, a
  /// tolerance not in (0, 1) or max_pivots < 0.
  explicit LemkeSolver(int capacity, double tolerance = 1e-10, int max_pivots = 0);

  /// The largest number of unknowns k solve() accepts, fixed at construction.
  int capacity() const { return capacity_; }

  /// Solves the k x k problem; M column-major with leading dimension ld (every entry is read), q,
  /// z and w of length k. basis[i] != 0 on entry marks a guess that z_i > 0 (all zero: no guess);
  /// on exit it marks z_i > 0. LcpReport::pivots counts Lemke's pivots (0: the guess solved it).
  LcpReport solve(const double* M, Eigen::Index ld, int k, const double* q, double* z, double* w, char* basis);

 private:
  bool try_guess(const double* M, Eigen::Index ld, int k, const double* q, double scale, double* z, double* w, const char* basis);
  LcpReport pivot(const double* M, Eigen::Index ld, int k, const double* q, double* z);
  void pivot_on(int row, int column, int k);

  int capacity_;
  double tolerance_;
  int max_pivots_;
  Matrix tableau_;           // k x (2k + 2): the columns of w, z, z0 and the right-hand side
  std::vector<int> basic_;   // the variable basic in each row: w_i = i, z_i = k + i, z0 = 2k
  std::vector<int> ties_;    // rows tied in the ratio test
  Matrix lu_;                // the guess's block, factorized in place
  std::vector<int> index_, row_perm_;
  Vector rhs_;
};

}  // namespace hysim
