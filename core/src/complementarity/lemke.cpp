#include "hysim/core/complementarity/lemke.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "hysim/core/errors.hpp"

namespace hysim {

LemkeSolver::LemkeSolver(int capacity, double tolerance, int max_pivots)
    : capacity_(capacity), tolerance_(tolerance), max_pivots_(max_pivots) {
  if (capacity < 1) throw ArgumentError(fmt::format("LemkeSolver: capacity must be >= 1, got {}", capacity));
  if (!(tolerance > 0.0 && tolerance < 1.0)) throw ArgumentError(fmt::format("LemkeSolver: tolerance must be in (0, 1), got {}", tolerance));
  if (max_pivots < 0) throw ArgumentError(fmt::format("LemkeSolver: max_pivots must be >= 0, got {}", max_pivots));
  const auto n = static_cast<std::size_t>(capacity);
  tableau_.resize(capacity, 2 * capacity + 2);
  basic_.resize(n);
  ties_.resize(n);
  lu_.resize(capacity, capacity);
  index_.resize(n);
  row_perm_.resize(n);
  rhs_.resize(capacity);
}

// z_B = -M_BB^{-1} q_B by LU with partial pivoting, z_N = 0; true if (z, w = M z + q) is in the
// cone to the tolerance (then z and w hold it).
bool LemkeSolver::try_guess(const double* M, Eigen::Index ld, int k, const double* q, double scale, double* z, double* w,
                            const char* basis) {
  int m = 0;
  for (int i = 0; i < k; ++i)
    if (basis[i]) index_[static_cast<std::size_t>(m++)] = i;
  if (m == 0) return false;  // z = 0 is Lemke's own start
  for (int c = 0; c < m; ++c)
    for (int r = 0; r < m; ++r) lu_(r, c) = M[index_[static_cast<std::size_t>(r)] + index_[static_cast<std::size_t>(c)] * ld];
  for (int r = 0; r < m; ++r) rhs_[r] = -q[index_[static_cast<std::size_t>(r)]];
  for (int c = 0; c < m; ++c) {
    int p = c;
    for (int r = c + 1; r < m; ++r)
      if (std::abs(lu_(r, c)) > std::abs(lu_(p, c))) p = r;
    if (!(std::abs(lu_(p, c)) > 1e-13)) return false;  // singular block: let Lemke decide
    if (p != c) {
      for (int j = 0; j < m; ++j) std::swap(lu_(p, j), lu_(c, j));
      std::swap(rhs_[p], rhs_[c]);
    }
    for (int r = c + 1; r < m; ++r) {
      const double f = lu_(r, c) / lu_(c, c);
      for (int j = c + 1; j < m; ++j) lu_(r, j) -= f * lu_(c, j);
      rhs_[r] -= f * rhs_[c];
    }
  }
  for (int r = m - 1; r >= 0; --r) {
    double s = rhs_[r];
    for (int j = r + 1; j < m; ++j) s -= lu_(r, j) * rhs_[j];
    rhs_[r] = s / lu_(r, r);
  }
  const double slack = tolerance_ * scale;
  for (int i = 0; i < k; ++i) z[i] = 0.0;
  for (int r = 0; r < m; ++r) {
    if (rhs_[r] < -slack) return false;
    z[index_[static_cast<std::size_t>(r)]] = std::max(rhs_[r], 0.0);
  }
  for (int i = 0; i < k; ++i) {
    double s = q[i];
    for (int j = 0; j < k; ++j)
      if (z[j] != 0.0) s += M[i + j * ld] * z[j];
    if (!basis[i] && s < -slack) return false;
    w[i] = s;
  }
  return true;
}

void LemkeSolver::pivot_on(int row, int column, int k) {
  const int columns = 2 * k + 2;
  const double p = tableau_(row, column);
  for (int j = 0; j < columns; ++j) tableau_(row, j) /= p;
  for (int i = 0; i < k; ++i) {
    if (i == row) continue;
    const double f = tableau_(i, column);
    if (f == 0.0) continue;
    for (int j = 0; j < columns; ++j) tableau_(i, j) -= f * tableau_(row, j);
    tableau_(i, column) = 0.0;
  }
}

LcpReport LemkeSolver::pivot(const double* M, Eigen::Index ld, int k, const double* q, double* z) {
  LcpReport report;
  const int z0 = 2 * k, rhs = 2 * k + 1;
  // I w - M z - d z0 = q, basis w.
  for (int i = 0; i < k; ++i) {
    for (int j = 0; j < k; ++j) {
      tableau_(i, j) = i == j ? 1.0 : 0.0;
      tableau_(i, k + j) = -M[i + j * ld];
    }
    tableau_(i, z0) = -1.0;
    tableau_(i, rhs) = q[i];
    basic_[static_cast<std::size_t>(i)] = i;
  }
  for (int i = 0; i < k; ++i) z[i] = 0.0;
  int row = 0;
  for (int i = 1; i < k; ++i)
    if (q[i] < q[row]) row = i;
  if (q[row] >= 0.0) return report;  // z = 0 solves it
  const int max_pivots = max_pivots_ > 0 ? max_pivots_ : 50 + 20 * k;
  int entering = z0;
  for (;;) {
    const int leaving = basic_[static_cast<std::size_t>(row)];
    pivot_on(row, entering, k);
    basic_[static_cast<std::size_t>(row)] = entering;
    ++report.pivots;
    if (leaving == z0) break;
    entering = leaving < k ? leaving + k : leaving - k;  // the complement of the variable that left
    if (report.pivots >= max_pivots) {
      report.status = LcpStatus::pivot_limit;
      return report;
    }
    // The ratio test over the rows where the entering column is positive, ties broken
    // lexicographically by the columns of B^{-1} (those of w), z0 preferred so that it leaves.
    double column_scale = 0.0;
    for (int i = 0; i < k; ++i) column_scale = std::max(column_scale, std::abs(tableau_(i, entering)));
    const double positive = 1e-12 * column_scale;
    int candidates = 0;
    double best = 0.0;
    for (int i = 0; i < k; ++i) {
      if (!(tableau_(i, entering) > positive)) continue;
      const double ratio = tableau_(i, rhs) / tableau_(i, entering);
      if (candidates == 0 || ratio < best) best = ratio;
      ties_[static_cast<std::size_t>(candidates++)] = i;
    }
    if (candidates == 0) {
      report.status = LcpStatus::ray;
      return report;
    }
    const double tie = 1e-12 * (1.0 + std::abs(best));
    int n = 0;
    for (int c = 0; c < candidates; ++c) {
      const int i = ties_[static_cast<std::size_t>(c)];
      if (tableau_(i, rhs) / tableau_(i, entering) <= best + tie) ties_[static_cast<std::size_t>(n++)] = i;
    }
    row = -1;
    for (int c = 0; c < n; ++c)
      if (basic_[static_cast<std::size_t>(ties_[static_cast<std::size_t>(c)])] == z0) row = ties_[static_cast<std::size_t>(c)];
    for (int j = 0; row < 0 && j < k; ++j) {
      if (n == 1) {
        row = ties_[0];
        break;
      }
      double least = 0.0;
      for (int c = 0; c < n; ++c) {
        const int i = ties_[static_cast<std::size_t>(c)];
        const double v = tableau_(i, j) / tableau_(i, entering);
        if (c == 0 || v < least) least = v;
      }
      int kept = 0;
      for (int c = 0; c < n; ++c) {
        const int i = ties_[static_cast<std::size_t>(c)];
        if (tableau_(i, j) / tableau_(i, entering) <= least + 1e-12 * (1.0 + std::abs(least))) ties_[static_cast<std::size_t>(kept++)] = i;
      }
      n = kept;
    }
    if (row < 0) row = ties_[0];
  }
  for (int i = 0; i < k; ++i) {
    const int v = basic_[static_cast<std::size_t>(i)];
    if (v >= k && v < 2 * k) z[v - k] = std::max(tableau_(i, rhs), 0.0);
  }
  return report;
}

LcpReport LemkeSolver::solve(const double* M, Eigen::Index ld, int k, const double* q, double* z, double* w, char* basis) {
  if (k < 0 || k > capacity_) throw ArgumentError(fmt::format("LemkeSolver::solve: {} unknowns, capacity {}", k, capacity_));
  LcpReport report;
  double scale = 0.0;
  for (int i = 0; i < k; ++i) {
    for (int j = 0; j < k; ++j)
      if (!std::isfinite(M[i + j * ld])) report.status = LcpStatus::not_finite;
    if (!std::isfinite(q[i])) report.status = LcpStatus::not_finite;
    scale = std::max(scale, std::abs(q[i]));
  }
  if (report.status != LcpStatus::solved) return report;
  if (scale == 0.0) {  // z = w = 0 solves it
    for (int i = 0; i < k; ++i) z[i] = w[i] = 0.0, basis[i] = 0;
    return report;
  }
  if (!try_guess(M, ld, k, q, scale, z, w, basis)) {
    report = pivot(M, ld, k, q, z);
    if (report.status != LcpStatus::solved) return report;
  }
  for (int i = 0; i < k; ++i) {
    double s = q[i];
    for (int j = 0; j < k; ++j)
      if (z[j] != 0.0) s += M[i + j * ld] * z[j];
    w[i] = s;
    basis[i] = static_cast<char>(z[i] > 0.0);
  }
  report.residual = complementarity_residual(k, z, w) / scale;
  if (!(report.residual <= tolerance_)) report.status = LcpStatus::residual_too_large;
  // Where both are positive, the smaller is rounding (the residual bounds it): return exact
  // complementarity by zeroing it.
  for (int i = 0; i < k; ++i) {
    if (!(z[i] > 0.0 && w[i] > 0.0)) continue;
    if (z[i] <= w[i]) z[i] = 0.0, basis[i] = 0;
    else w[i] = 0.0;
  }
  return report;
}

}  // namespace hysim
