// Hamiltonian eigenvalue test and the stabilizing Riccati solution by the matrix sign function.
#include "hysim/core/lmi/riccati.hpp"

#include <fmt/format.h>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/QR>
#include <complex>
#include <cmath>
#include <limits>

#include "hysim/core/errors.hpp"

namespace hysim::lmi {
namespace {

void require_square(const Matrix& M, Eigen::Index n, const char* name) {
  if (M.rows() != n || M.cols() != n)
    throw ArgumentError(fmt::format("riccati: {} is {}x{}, expected {}x{}", name, M.rows(), M.cols(), n, n));
  if (!M.allFinite()) throw ArgumentError(fmt::format("riccati: {} has a non-finite entry", name));
}

// Solves M^T D + D M = -E (E symmetric, M Hurwitz) by Bartels-Stewart on the complex Schur form
// M = U T U^*: T^* Y + Y T = -U^* E U, column by column (each a lower-triangular solve).
Matrix lyapunov_solution(const Matrix& M, const Matrix& E) {
  using CMatrix = Eigen::MatrixXcd;
  const Eigen::ComplexSchur<Matrix> schur(M);
  const CMatrix& U = schur.matrixU();
  const CMatrix& T = schur.matrixT();
  const Eigen::Index n = M.rows();
  const CMatrix rhs = -(U.adjoint() * E.cast<std::complex<double>>() * U);
  const CMatrix Th = T.adjoint();
  CMatrix Y(n, n);
  for (Eigen::Index j = 0; j < n; ++j) {
    Eigen::VectorXcd b = rhs.col(j);
    if (j > 0) b.noalias() -= Y.leftCols(j) * T.col(j).head(j);
    CMatrix A = Th;
    A.diagonal().array() += T(j, j);
    Y.col(j) = A.triangularView<Eigen::Lower>().solve(b);
  }
  const Matrix D = (U * Y * U.adjoint()).real();
  return 0.5 * (D + D.transpose());
}

Matrix riccati_residual(const Matrix& F, const Matrix& R, const Matrix& Q, const Matrix& X) {
  return F.transpose() * X + X * F + X * R * X + Q;
}

double relative_residual(const Matrix& F, const Matrix& R, const Matrix& Q, const Matrix& X) {
  const double xn = X.norm();
  return riccati_residual(F, R, Q, X).norm() / std::max(Q.norm() + 2.0 * F.norm() * xn + R.norm() * xn * xn, 1e-300);
}

}  // namespace

Matrix hamiltonian(const Matrix& F, const Matrix& R, const Matrix& Q) {
  const Eigen::Index n = F.rows();
  require_square(F, n, "F");
  require_square(R, n, "R");
  require_square(Q, n, "Q");
  Matrix Ham(2 * n, 2 * n);
  Ham << F, R, -Q, -F.transpose();
  return Ham;
}

std::complex<double> eigenvalue_nearest_imaginary_axis(const Matrix& M) {
  if (M.rows() != M.cols() || M.rows() == 0 || !M.allFinite())
    throw ArgumentError(fmt::format("eigenvalue_nearest_imaginary_axis: expected a finite non-empty square matrix, got {}x{}", M.rows(),
                                    M.cols()));
  const Eigen::EigenSolver<Matrix> eigen(M, false);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (eigen.info() != Eigen::Success) return {nan, nan};
  Eigen::Index k = 0;
  eigen.eigenvalues().real().cwiseAbs().minCoeff(&k);
  return eigen.eigenvalues()[k];
}

double imaginary_axis_distance(const Matrix& Ham) {
  if (Ham.rows() != Ham.cols() || Ham.rows() % 2 != 0 || !Ham.allFinite())
    throw ArgumentError("imaginary_axis_distance: expected a finite 2n x 2n matrix");
  if (Ham.size() == 0) return std::numeric_limits<double>::infinity();
  const double scale = std::max(1.0, Ham.cwiseAbs().maxCoeff());
  const std::complex<double> nearest = eigenvalue_nearest_imaginary_axis(Ham);
  if (!std::isfinite(nearest.real())) return 0.0;  // no verdict: count it as on the axis
  return std::abs(nearest.real()) / scale;
}

bool has_imaginary_axis_eigenvalue(const Matrix& Ham, double tolerance) { return imaginary_axis_distance(Ham) <= tolerance; }

RiccatiSolution stabilizing_riccati_solution(const Matrix& F, const Matrix& R, const Matrix& Q) {
  const Matrix Ham = hamiltonian(F, R, Q);
  const Eigen::Index n = F.rows();
  RiccatiSolution out;
  if (n == 0) {
    out.failure = "empty system";
    return out;
  }
  // Newton's iteration Z <- (c Z + (c Z)^-1) / 2 with c = |det Z|^(-1/2n): converges to sign(Ham)
  // quadratically once the scaled eigenvalues are near +-1, and does not converge when an
  // eigenvalue sits on the imaginary axis.
  Matrix Z = Ham;
  bool converged = false;
  double previous_change = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 100; ++k) {
    const Eigen::PartialPivLU<Matrix> lu(Z);
    const Matrix Zinv = lu.inverse();
    if (!Zinv.allFinite()) {
      out.failure = "the Hamiltonian is singular (an eigenvalue at 0, on the imaginary axis)";
      return out;
    }
    // Scaling only while far from convergence: near it, plain Newton converges quadratically.
    double c = 1.0;
    if (previous_change > 1e-2) {
      double log_det = 0.0;
      const Matrix& LU = lu.matrixLU();
      for (Eigen::Index i = 0; i < LU.rows(); ++i) log_det += std::log(std::abs(LU(i, i)));
      c = std::exp(-log_det / static_cast<double>(2 * n));
      if (!std::isfinite(c) || c <= 0.0) c = 1.0;
    }
    Matrix next = 0.5 * (c * Z + Zinv / c);
    const double change = (next - Z).lpNorm<1>() / std::max(next.lpNorm<1>(), 1e-300);
    Z.swap(next);
    out.sign_iterations = k + 1;
    // Converged: the change is at rounding level, or it stopped shrinking once small (rounding in
    // the inverse of an ill-conditioned Z sets a floor; the residual check below judges the result).
    if (change <= 1e-13 || (change <= 1e-6 && change > 0.5 * previous_change)) {
      converged = true;
      break;
    }
    previous_change = change;
  }
  if (!converged || !Z.allFinite()) {
    out.failure = fmt::format("the sign iteration did not converge in {} steps (an eigenvalue on or near the imaginary axis)",
                              out.sign_iterations);
    return out;
  }
  // (sign(Ham) + I) [I; X] = 0 on the stable subspace: [S12; S22 + I] X = -[S11 + I; S21].
  const Matrix I = Matrix::Identity(n, n);
  Matrix lhs(2 * n, n), rhs(2 * n, n);
  lhs << Z.topRightCorner(n, n), Z.bottomRightCorner(n, n) + I;
  rhs << -(Z.topLeftCorner(n, n) + I), -Z.bottomLeftCorner(n, n);
  const Eigen::ColPivHouseholderQR<Matrix> qr(lhs);
  if (qr.rank() < n) {
    out.failure = "the stable invariant subspace is not a graph [I; X] (no stabilizing solution)";
    return out;
  }
  Matrix X = qr.solve(rhs);
  X = 0.5 * (X + X.transpose()).eval();
  if (!X.allFinite()) {
    out.failure = "the stabilizing solution is not finite";
    return out;
  }
  // Newton's method on the equation itself (each step a Lyapunov equation with the closed loop
  // F + R X) recovers the accuracy the sign function loses when eigenvalues are near the axis.
  out.residual = relative_residual(F, R, Q, X);
  for (int step = 0; step < 4 && out.residual > 1e-14; ++step) {
    const Matrix closed_loop = F + R * X;
    if (!(Eigen::EigenSolver<Matrix>(closed_loop, false).eigenvalues().real().maxCoeff() < 0.0)) break;
    const Matrix candidate = X + lyapunov_solution(closed_loop, riccati_residual(F, R, Q, X));
    if (!candidate.allFinite()) break;
    const double r = relative_residual(F, R, Q, candidate);
    if (!(r < out.residual)) break;
    X = candidate;
    out.residual = r;
  }
  out.closed_loop_abscissa = Eigen::EigenSolver<Matrix>(F + R * X, false).eigenvalues().real().maxCoeff();
  if (!(out.closed_loop_abscissa < 0.0)) {
    out.failure = fmt::format("F + R X is not Hurwitz (abscissa {:.3g})", out.closed_loop_abscissa);
    return out;
  }
  if (!(out.residual < 1e-8)) {
    out.failure = fmt::format("the Riccati residual {:.3g} is too large to trust the solution", out.residual);
    return out;
  }
  out.X = std::move(X);
  return out;
}

}  // namespace hysim::lmi
