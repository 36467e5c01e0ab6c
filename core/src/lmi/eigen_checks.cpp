#include "hysim/core/lmi/eigen_checks.hpp"

#include <fmt/format.h>

#include "hysim/core/errors.hpp"

namespace hysim::lmi {
namespace {

Matrix symmetrised(const Matrix& M, const char* who) {
  if (M.rows() != M.cols() || M.rows() == 0)
    throw ArgumentError(fmt::format("{}: matrix is {}x{}, needs to be square and non-empty", who, M.rows(), M.cols()));
  if (!M.allFinite()) throw ArgumentError(fmt::format("{}: matrix has a NaN or infinite entry", who));
  return 0.5 * (M + M.transpose());
}

}  // namespace

Vector symmetric_eigenvalues(const Matrix& M) {
  Eigen::SelfAdjointEigenSolver<Matrix> solver(symmetrised(M, "symmetric_eigenvalues"), Eigen::EigenvaluesOnly);
  return solver.eigenvalues();
}

double min_eigenvalue(const Matrix& M) { return symmetric_eigenvalues(M).minCoeff(); }
double max_eigenvalue(const Matrix& M) { return symmetric_eigenvalues(M).maxCoeff(); }

double min_generalized_eigenvalue(const Matrix& Q, const Matrix& P) {
  const Matrix Ps = symmetrised(P, "min_generalized_eigenvalue (P)");
  const Matrix Qs = symmetrised(Q, "min_generalized_eigenvalue (Q)");
  if (Ps.rows() != Qs.rows()) throw ArgumentError("min_generalized_eigenvalue: P and Q differ in size");
  // Through the Cholesky factor P = R^T R: a = lambda_min(R^-T Q R^-1), which is also what
  // Eigen's GeneralizedSelfAdjointEigenSolver does, but with an explicit definiteness check.
  Eigen::LLT<Matrix> llt(Ps);
  if (llt.info() != Eigen::Success) throw ArgumentError("min_generalized_eigenvalue: P is not positive definite");
  const Matrix L = llt.matrixL();
  const Matrix Linv_Q = L.triangularView<Eigen::Lower>().solve(Qs);
  const Matrix S = L.triangularView<Eigen::Lower>().solve(Matrix(Linv_Q.transpose()));
  return min_eigenvalue(S);
}

double spectral_abscissa(const Matrix& A) {
  if (A.rows() != A.cols() || A.rows() == 0) throw ArgumentError("spectral_abscissa: matrix must be square and non-empty");
  Eigen::EigenSolver<Matrix> solver(A, false);
  return solver.eigenvalues().real().maxCoeff();
}

double spectral_norm(const Matrix& M) {
  if (M.size() == 0) return 0.0;
  Eigen::JacobiSVD<Matrix> svd(M);
  return svd.singularValues()(0);
}

}  // namespace hysim::lmi
