#include "hysim/models/random_systems.hpp"

#include <fmt/format.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <random>

#include "hysim/core/errors.hpp"

namespace hysim::models {
namespace {

Matrix random_matrix(std::mt19937& rng, int rows, int cols, double scale) {
  std::normal_distribution<double> normal(0.0, 1.0);
  Matrix M(rows, cols);
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < cols; ++j) M(i, j) = scale * normal(rng);
  return M;
}

}  // namespace

PwlSystem random_rank_one_pwl(int n, unsigned seed, double coupling) {
  if (n < 1) throw ArgumentError(fmt::format("random_rank_one_pwl: n = {} must be >= 1", n));
  if (!(coupling >= 0.0) || !std::isfinite(coupling))
    throw ArgumentError(fmt::format("random_rank_one_pwl: coupling = {} must be finite and >= 0", coupling));
  std::mt19937 rng(seed);
  const Matrix S = random_matrix(rng, n, n, 1.0 / std::sqrt(static_cast<double>(n)));
  const double abscissa = Eigen::EigenSolver<Matrix>(S, false).eigenvalues().real().maxCoeff();
  const Matrix A2 = S - (abscissa + 0.5) * Matrix::Identity(n, n);
  Vector d = random_matrix(rng, n, 1, 1.0).col(0), H = random_matrix(rng, n, 1, 1.0).col(0);
  PwlSystem s;
  s.C = random_matrix(rng, 1, n, 1.0);
  d *= coupling / d.norm();
  H /= H.norm();
  s.A = {A2 + d * H.transpose(), A2};
  s.B = Matrix::Zero(n, 0);
  s.boundaries = {PwlBoundary{0, 1, H}};
  return s;
}

PwlSystem pwl_without_common_lyapunov(int n, unsigned seed) {
  if (n < 2) throw ArgumentError(fmt::format("pwl_without_common_lyapunov: n = {} must be >= 2", n));
  PwlSystem s = random_rank_one_pwl(n, seed, 0.0);
  Matrix A2 = s.A[1];
  A2.topRows(2).setZero();
  A2.leftCols(2).setZero();
  A2(0, 1) = 1.0;
  A2(1, 0) = -1.0;
  A2(1, 1) = -0.1;
  Vector d = Vector::Zero(n), H = Vector::Zero(n);
  d[1] = 0.5;
  H[0] = 1.0;
  s.A = {A2 + d * H.transpose(), A2};
  s.boundaries = {PwlBoundary{0, 1, H}};
  return s;
}

LureSystem random_passive_lure(int n, int l, unsigned seed, double* rate_with_identity) {
  if (n < 1 || l < 1 || l > n) throw ArgumentError(fmt::format("random_passive_lure: n = {}, l = {}: need n >= 1 and 1 <= l <= n", n, l));
  std::mt19937 rng(seed);
  const Matrix J = random_matrix(rng, n, n, 1.0);
  const Matrix X = random_matrix(rng, n, n, 1.0 / std::sqrt(static_cast<double>(n)));
  LureSystem s;
  s.C = random_matrix(rng, 1, n, 1.0);
  s.G = random_matrix(rng, n, l, 1.0);
  const Matrix R = X * X.transpose() + 0.2 * Matrix::Identity(n, n);
  if (rate_with_identity) *rate_with_identity = 2.0 * Eigen::SelfAdjointEigenSolver<Matrix>(R, Eigen::EigenvaluesOnly).eigenvalues().minCoeff();
  s.A = 0.5 * (J - J.transpose()) - R;
  s.B = Matrix::Zero(n, 0);
  s.H = s.G.transpose();
  return s;
}

}  // namespace hysim::models
