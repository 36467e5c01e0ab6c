#include "balancing.hpp"

#include <fmt/format.h>

#include <cmath>
#include <complex>

namespace hysim::design_detail {
namespace {

double power_of_two(double v) { return std::exp2(std::round(std::log2(v))); }

}  // namespace

Matrix Balancing::system(const Matrix& A) const { return T_inverse() * A * T() / omega; }
Matrix Balancing::output(const Matrix& C) const { return C * T() / output_scale; }
Matrix Balancing::identity_weight() const { return Matrix(t.cwiseAbs2().asDiagonal()) / omega; }
Matrix Balancing::gain_from_balanced(const Matrix& L_s) const { return (omega / output_scale) * T() * L_s; }
Matrix Balancing::gain_to_balanced(const Matrix& L) const { return (output_scale / omega) * T_inverse() * L; }
Matrix Balancing::lyapunov_from_balanced(const Matrix& P_s) const { return T_inverse() * P_s * T_inverse(); }

Balancing balance(const std::vector<Matrix>& A, const Matrix& C, bool enabled) {
  const int n = static_cast<int>(A.front().rows());
  Balancing b;
  b.t = Vector::Ones(n);
  if (!enabled) return b;
  Matrix S = Matrix::Zero(n, n);
  for (const Matrix& Aj : A) S += Aj.cwiseAbs();
  for (int sweep = 0; sweep < 50; ++sweep) {
    bool changed = false;
    for (int i = 0; i < n; ++i) {
      double row = 0.0, col = 0.0;
      for (int k = 0; k < n; ++k) {
        if (k == i) continue;
        row += S(i, k) * b.t[k] / b.t[i];
        col += S(k, i) * b.t[i] / b.t[k];
      }
      if (row <= 0.0 || col <= 0.0) continue;
      const double f = std::sqrt(row / col);
      if (std::abs(f - 1.0) > 1e-3) changed = true;
      b.t[i] *= f;
    }
    if (!changed) break;
  }
  b.t /= b.t.minCoeff();
  for (int i = 0; i < n; ++i) b.t[i] = power_of_two(b.t[i]);
  double largest = 0.0;
  for (const Matrix& Aj : A) largest = std::max(largest, (b.T_inverse() * Aj * b.T()).cwiseAbs().maxCoeff());
  b.omega = largest > 0.0 ? power_of_two(largest) : 1.0;
  const double c = (C * b.T()).cwiseAbs().maxCoeff();
  b.output_scale = c > 0.0 ? power_of_two(c) : 1.0;
  return b;
}

std::string undetectable_mode(const std::vector<Matrix>& A, const Matrix& C, double omega, std::string* note) {
  using Complex = std::complex<double>;
  for (std::size_t j = 0; j < A.size(); ++j) {
    const int n = static_cast<int>(A[j].rows());
    Eigen::EigenSolver<Matrix> eig(A[j], false);
    Matrix stacked(n + C.rows(), n);
    stacked << A[j], C;
    const double size = std::max(1.0, stacked.norm());
    for (int k = 0; k < n; ++k) {
      const Complex s = eig.eigenvalues()[k];
      Eigen::MatrixXcd pbh(n + C.rows(), n);
      pbh.topRows(n) = A[j].cast<Complex>() - s * Eigen::MatrixXcd::Identity(n, n);
      pbh.bottomRows(C.rows()) = C.cast<Complex>();
      Eigen::JacobiSVD<Eigen::MatrixXcd> svd(pbh);
      const double smallest = svd.singularValues()(n - 1);
      if (smallest > 1e-9 * size) continue;
      const std::string what = fmt::format("mode {}: eigenvalue {:.6g}{:+.6g}i of A is unobservable from C (PBH rank test, "
                                           "relative singular value {:.2g})",
                                           j + 1, omega * s.real(), omega * s.imag(), smallest / size);
      if (s.real() >= -1e-9 * std::max(1.0, std::abs(s))) return what + " and not stable, so no gain can make A - L C Hurwitz";
      if (note) *note += (note->empty() ? "" : "; ") + what + " (stable, so detectable)";
    }
  }
  return {};
}

}  // namespace hysim::design_detail
