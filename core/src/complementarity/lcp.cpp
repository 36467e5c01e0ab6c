#include "hysim/core/complementarity/lcp.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "hysim/core/errors.hpp"

namespace hysim {

std::string_view to_string(LcpStatus status) {
  switch (status) {
    case LcpStatus::solved: return "solved";
    case LcpStatus::pivot_limit: return "pivot_limit";
    case LcpStatus::singular: return "singular";
    case LcpStatus::not_finite: return "not_finite";
    case LcpStatus::residual_too_large: return "residual_too_large";
    case LcpStatus::ray: return "ray";
  }
  return "unknown";
}

double complementarity_residual(int k, const double* z, const double* w) {
  double residual = 0.0;
  for (int i = 0; i < k; ++i) residual = std::max({residual, -z[i], -w[i], std::abs(std::min(z[i], w[i]))});
  return residual;
}

LcpSolver::LcpSolver(int capacity, double tolerance, int max_pivots)
    : capacity_(capacity), tolerance_(tolerance), max_pivots_(max_pivots) {
  if (capacity < 1) throw ArgumentError(fmt::format("LcpSolver: capacity must be >= 1, got {}", capacity));
  if (!(tolerance > 0.0 && tolerance < 1.0)) throw ArgumentError(fmt::format("LcpSolver: tolerance must be in (0, 1), got {}", tolerance));
  if (max_pivots < 0) throw ArgumentError(fmt::format("LcpSolver: max_pivots must be >= 0, got {}", max_pivots));
  index_.resize(static_cast<std::size_t>(capacity));
  chol_.resize(capacity, capacity);
  rhs_.resize(capacity);
}

// Cholesky of D_BB into chol_ (lower), in the order of index_. False if a pivot is not positive
// (relative to the block's diagonal): D_BB is then not positive definite to working precision.
bool LcpSolver::factorize_basis(const double* D, Eigen::Index ld, int k, const char* basis, int& failed) {
  int m = 0;
  for (int i = 0; i < k; ++i)
    if (basis[i]) index_[static_cast<std::size_t>(m++)] = i;
  for (int c = 0; c < m; ++c) {
    const int ic = index_[static_cast<std::size_t>(c)];
    for (int r = c; r < m; ++r) {
      const int ir = index_[static_cast<std::size_t>(r)];
      // the lower triangle of D: D(max, min)
      double s = D[std::max(ir, ic) + std::min(ir, ic) * ld];
      for (int p = 0; p < c; ++p) s -= chol_(r, p) * chol_(c, p);
      if (r == c) {
        const double diagonal = D[ic + ic * ld];
        if (!(s > 1e-13 * diagonal)) {
          failed = ic;
          return false;
        }
        chol_(c, c) = std::sqrt(s);
      } else {
        chol_(r, c) = s / chol_(c, c);
      }
    }
  }
  return true;
}

LcpReport LcpSolver::solve(const double* D, Eigen::Index ld, int k, const double* b, double* z, double* w, char* basis) {
  if (k < 0 || k > capacity_) throw ArgumentError(fmt::format("LcpSolver::solve: {} unknowns, capacity {}", k, capacity_));
  LcpReport report;
  double scale = 0.0;
  for (int i = 0; i < k; ++i) {
    for (int j = 0; j <= i; ++j)
      if (!std::isfinite(D[i + j * ld])) report.status = LcpStatus::not_finite;
    if (!std::isfinite(b[i])) report.status = LcpStatus::not_finite;
    scale = std::max(scale, std::abs(b[i]));
  }
  if (report.status != LcpStatus::solved) return report;
  if (scale == 0.0) {  // z = w = 0 solves it
    for (int i = 0; i < k; ++i) z[i] = w[i] = 0.0, basis[i] = 0;
    return report;
  }
  const double pivot_tolerance = 1e-13 * scale;
  const int max_pivots = max_pivots_ > 0 ? max_pivots_ : 50 + 20 * k;
  const auto D_at = [&](int i, int j) { return D[std::max(i, j) + std::min(i, j) * ld]; };
  int dropped = -1;  // the index last taken out of the basis because it made D_BB singular
  for (;;) {
    int failed = -1;
    if (!factorize_basis(D, ld, k, basis, failed)) {
      // D_BB is singular: z_failed's column depends on the basic ones before it (two contacts
      // with the same gradient, say). A positive semidefinite D can still have solutions with
      // z_failed = 0, so take it out and go on; the pivot limit and the residual check below
      // bound where this heuristic may lead.
      if (report.pivots == max_pivots) {
        report.status = LcpStatus::singular;
        report.failed_index = failed;
        return report;
      }
      basis[failed] = 0;
      dropped = failed;
      ++report.pivots;
      continue;
    }
    // z_B = -D_BB^{-1} b_B by the two triangular solves; z_N = 0.
    int m = 0;
    for (int i = 0; i < k; ++i)
      if (basis[i]) rhs_[m++] = -b[i];
    for (int r = 0; r < m; ++r) {
      double s = rhs_[r];
      for (int p = 0; p < r; ++p) s -= chol_(r, p) * rhs_[p];
      rhs_[r] = s / chol_(r, r);
    }
    for (int r = m - 1; r >= 0; --r) {
      double s = rhs_[r];
      for (int p = r + 1; p < m; ++p) s -= chol_(p, r) * rhs_[p];
      rhs_[r] = s / chol_(r, r);
    }
    for (int i = 0; i < k; ++i) z[i] = 0.0;
    for (int r = 0; r < m; ++r) z[index_[static_cast<std::size_t>(r)]] = rhs_[r];
    for (int i = 0; i < k; ++i) {
      double s = b[i];
      for (int j = 0; j < k; ++j)
        if (z[j] != 0.0) s += D_at(i, j) * z[j];
      w[i] = basis[i] ? 0.0 : s;
    }
    int violator = -1;
    for (int i = 0; i < k && violator < 0; ++i)
      if (basis[i] ? z[i] < -pivot_tolerance : w[i] < -pivot_tolerance) violator = i;
    if (violator < 0) break;
    if (violator == dropped) {
      // It needs z > 0 but depends on the basis: no solution from here (D = 0 with b < 0 has none).
      report.status = LcpStatus::singular;
      report.failed_index = violator;
      return report;
    }
    dropped = -1;
    if (report.pivots == max_pivots) {
      report.status = LcpStatus::pivot_limit;
      return report;
    }
    basis[violator] = static_cast<char>(!basis[violator]);
    ++report.pivots;
  }
  // The accepted point, clamped to the cone (a basic z_i within rounding of 0 is 0), and its
  // residual recomputed from D and b alone.
  for (int i = 0; i < k; ++i) z[i] = std::max(z[i], 0.0);
  for (int i = 0; i < k; ++i) {
    double s = b[i];
    for (int j = 0; j < k; ++j)
      if (z[j] != 0.0) s += D_at(i, j) * z[j];
    w[i] = s;
  }
  report.residual = complementarity_residual(k, z, w) / scale;
  if (!(report.residual <= tolerance_)) report.status = LcpStatus::residual_too_large;
  // A basic w_i is zero up to rounding: return the exact complementary value.
  for (int i = 0; i < k; ++i)
    if (basis[i]) w[i] = z[i] > 0.0 ? 0.0 : std::max(w[i], 0.0);
  return report;
}

}  // namespace hysim
