#pragma once
// Internal: a sparse square system solved as a band matrix after a reverse Cuthill-McKee
// reordering, by LU with partial pivoting (LAPACK's dgbtf2 / dgbtrs, written out). All storage is
// sized once from the pattern, so set_zero / add / factorize / solve never allocate: that is why
// it is used instead of Eigen's SparseLU, whose factorize() and solve() allocate work arrays on
// every call. Cost: factorize O(size kl (kl + ku)), solve O(size (2 kl + ku)), for the bandwidths
// kl, ku of the reordered pattern (a few for a chain; the caller decides whether it pays).
//
//   BandSystem s({{0, 0}, {0, 1}, {1, 0}, {1, 1}}, 2);   // pattern (row, col), size
//   s.set_zero(); s.add(0, 0, 4.0); s.add(0, 1, 1.0); s.add(1, 0, 1.0); s.add(1, 1, 3.0);
//   if (s.factorize()) s.solve(b);                       // b overwritten by the solution
#include <utility>
#include <vector>

#include "hysim/core/lure_system.hpp"

namespace hysim::detail {

class BandSystem {
 public:
  BandSystem() = default;
  /// `pattern`: every (row, col) that add() may touch (duplicates allowed), all in [0, size).
  BandSystem(const std::vector<std::pair<int, int>>& pattern, int size);

  int size() const { return size_; }
  int lower_bandwidth() const { return kl_; }
  int upper_bandwidth() const { return ku_; }
  /// Doubles of band storage, (2 kl + ku + 1) size: what factorize() touches.
  long band_storage() const { return static_cast<long>(ldab_) * size_; }

  void set_zero();
  /// A(row, col) += value; (row, col) must be in the pattern (not checked).
  void add(int row, int col, double value) { band_(kv_ + pos_[row] - pos_[col], pos_[col]) += value; }
  /// False if a pivot is exactly zero (A singular).
  bool factorize();
  /// min |u_jj| / max |u_jj| of the last factorization (a cheap singularity indicator).
  double pivot_ratio() const { return pivot_ratio_; }
  /// b := A^{-1} b, after factorize().
  void solve(VectorRef b);
  /// The same for two right-hand sides at once (one pass over the factors).
  void solve(VectorRef b, VectorRef c);

 private:
  void substitute(int count);

  int size_ = 0, kl_ = 0, ku_ = 0, kv_ = 0, ldab_ = 1;
  std::vector<int> perm_;  // perm_[k]: the original index at band position k
  std::vector<int> pos_;   // pos_[i]: the band position of original index i
  std::vector<int> pivots_;
  Matrix band_;  // band_(kv + i - j, j) = A(i, j) in band positions (LAPACK's AB with room for fill)
  Vector work_;
  Vector inverse_diagonal_;  // 1 / u_jj
  double pivot_ratio_ = 0.0;
};

/// Reverse Cuthill-McKee order of the symmetrized pattern, one breadth-first search per connected
/// component from a vertex of least degree: order[k] is the vertex placed at position k.
std::vector<int> reverse_cuthill_mckee(const std::vector<std::pair<int, int>>& pattern, int size);

}  // namespace hysim::detail
