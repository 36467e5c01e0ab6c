#pragma once
// Certificate checks for the LMI tests that trust nothing of the library: every LMI matrix is
// assembled here from the problem's own data and the certificate (P, gains, multipliers, mu),
// and its eigenvalues come from Eigen's SelfAdjointEigenSolver / GeneralizedSelfAdjointEigenSolver
// directly, not from hysim::lmi's eigen_checks nor from the certificate's own max_eigenvalue.
//
// Every comparison carries a rounding bound derived from the data, not a chosen tolerance:
//  - forming a product in floating point: |fl(A B) - A B| <= gamma_k |A| |B| entrywise, with
//    gamma_k = k u / (1 - k u), k the inner dimension and u the unit roundoff (Higham, Accuracy
//    and Stability of Numerical Algorithms, Sec. 3.5); sums and differences add u |result|;
//  - the symmetric eigensolver is backward stable: the computed eigenvalues are exact for S + E
//    with ||E||_2 <= p(n) u ||S||_2 (Golub & Van Loan, Sec. 8.3); Householder tridiagonalisation
//    and the implicit QR sweeps each contribute O(n) roundings per entry, so p(n) = 4 n here;
//  - Weyl: an eigenvalue of a symmetric matrix moves by at most the 2-norm of a symmetric
//    perturbation, bounded by its Frobenius norm.
// The beam's data span 1e-3..1e6, so these bounds are not small in absolute terms; they are
// what the checks can resolve, and each check states its figure against them.
#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <vector>

#include "hysim/core/types.hpp"

namespace hysim::lmi_test {

inline constexpr double unit_roundoff = std::numeric_limits<double>::epsilon() / 2.0;

inline double gamma(int k) { return k * unit_roundoff / (1.0 - k * unit_roundoff); }

inline Matrix symmetric_part(const Matrix& M) { return 0.5 * (M + M.transpose()); }

inline Vector eigenvalues(const Matrix& M) {
  const Eigen::SelfAdjointEigenSolver<Matrix> solver(symmetric_part(M), Eigen::EigenvaluesOnly);
  return solver.eigenvalues();
}
inline double max_eigenvalue(const Matrix& M) { return eigenvalues(M).maxCoeff(); }
inline double min_eigenvalue(const Matrix& M) { return eigenvalues(M).minCoeff(); }

/// The eigensolver's part of the error of every computed eigenvalue of S (backward stability).
inline double eigensolver_error(const Matrix& S) { return 4.0 * static_cast<double>(S.rows()) * unit_roundoff * S.norm(); }

/// Smallest a with Q - a P singular, i.e. the largest a with Q - a P >= 0 (P > 0): Eigen's
/// generalised symmetric solver (Cholesky of P, then the standard problem).
inline double min_generalized_eigenvalue(const Matrix& Q, const Matrix& P) {
  const Eigen::GeneralizedSelfAdjointEigenSolver<Matrix> solver(symmetric_part(Q), symmetric_part(P), Eigen::EigenvaluesOnly);
  return solver.eigenvalues().minCoeff();
}

/// One LMI of Theorem II.1 for an ordered pair of modes (plant in a, estimate in b), with the
/// entrywise error bound of every matrix assembled.
///   F = [ Acl'P + P Acl + mu I    P (A_a - A_b) + lambda/2 H H' ]
///       [ (...)'                  -lambda H H'                   ],   Acl = A_b - L_b C.
/// Because A_a - A_b = d H' (continuity), the off-diagonal block is b H' with b = P d + lambda/2 H,
/// and z'Fz maximised over the scalar s = H'x gives e'(M + b b'/lambda) e: F <= 0 exactly when
/// the n x n Schur complement S = Acl'P + P Acl + mu I + b b'/lambda is (lambda > 0). The full
/// F always has n - 1 zero eigenvalues (x orthogonal to H), so only S resolves mu.
struct PwlPairLmi {
  Matrix M0;           ///< Acl'P + P Acl
  Matrix M0_error;     ///< entrywise bound on the rounding in M0
  Vector b;            ///< P d + lambda/2 H
  Vector b_error;
  Matrix off;          ///< P (A_a - A_b) + lambda/2 H H'
  Matrix off_error;
  Matrix HH;           ///< H H'
  double lambda = 0.0;
  double continuity_residual = 0.0;  ///< max |(A_a - A_b) - d H'|: zero up to rounding for a continuous PWL system
  double continuity_error = 0.0;     ///< what that residual can move an eigenvalue of F or S by

  PwlPairLmi(const Matrix& A_plant, const Matrix& A_estimate, const Matrix& L_estimate, const Matrix& C, const Vector& H,
             const Matrix& P, double multiplier)
      : lambda(multiplier) {
    const int n = static_cast<int>(P.rows());
    const int p = static_cast<int>(C.rows());
    const Matrix LC = L_estimate * C;
    const Matrix Acl = A_estimate - LC;
    const Matrix Acl_bound = A_estimate.cwiseAbs() + L_estimate.cwiseAbs() * C.cwiseAbs();  // |Acl| and its rounding, to first order
    M0 = Acl.transpose() * P + P * Acl;
    // Rounding: of L C (gamma_p), of A_b - L C (u), of the two products (gamma_n), of their sum (u).
    M0_error = (gamma(n) + gamma(p) + 2.0 * unit_roundoff) * (Acl_bound.transpose() * P.cwiseAbs() + P.cwiseAbs() * Acl_bound);
    const Matrix dA = A_plant - A_estimate;
    const Vector d = dA * H / H.squaredNorm();
    const Matrix R = dA - d * H.transpose();
    continuity_residual = R.cwiseAbs().maxCoeff();
    // F as formed uses P (A_a - A_b) = b H' + P R: the rank-one argument holds up to |P| |R|, on
    // both sides of the off-diagonal block.
    continuity_error = 2.0 * (P.cwiseAbs() * R.cwiseAbs()).norm();
    b = P * d + 0.5 * lambda * H;
    b_error = (gamma(n) + gamma(n) + 3.0 * unit_roundoff) * (P.cwiseAbs() * d.cwiseAbs() + 0.5 * std::abs(lambda) * H.cwiseAbs());
    HH = H * H.transpose();
    off = P * dA + 0.5 * lambda * HH;
    off_error = (gamma(n) + 2.0 * unit_roundoff) * (P.cwiseAbs() * dA.cwiseAbs() + 0.5 * std::abs(lambda) * HH.cwiseAbs());
  }

  /// The full 2n x 2n matrix of (4a)/(4b) at mu.
  Matrix full(double mu) const {
    const int n = static_cast<int>(M0.rows());
    Matrix F(2 * n, 2 * n);
    F << M0 + mu * Matrix::Identity(n, n), off, off.transpose(), -lambda * HH;
    return F;
  }
  /// A bound on the error of every computed eigenvalue of full(mu).
  double full_error(double mu) const {
    const int n = static_cast<int>(M0.rows());
    Matrix E(2 * n, 2 * n);
    E << M0_error + unit_roundoff * std::abs(mu) * Matrix::Identity(n, n), off_error, off_error.transpose(),
        gamma(1) * std::abs(lambda) * HH.cwiseAbs();
    const Matrix F = full(mu);
    return E.norm() + continuity_error + eigensolver_error(F);
  }
  /// The Schur complement without mu: S0 = M0 + b b'/lambda (lambda > 0).
  Matrix schur() const { return M0 + b * b.transpose() / lambda; }
  double schur_error() const {
    const Matrix bb_error = (b.cwiseAbs() * b_error.transpose() + b_error * b.cwiseAbs().transpose()) / lambda +
                            3.0 * unit_roundoff * (b.cwiseAbs() * b.cwiseAbs().transpose()) / lambda;
    const Matrix S = schur();
    return (M0_error + bb_error + unit_roundoff * S.cwiseAbs()).norm() + continuity_error + eigensolver_error(S);
  }
  /// The largest mu this block allows: -lambda_max(S0).
  double mu_limit() const { return -max_eigenvalue(schur()); }
  /// The largest a with S0 + a P <= 0 (mu I replaced by a P): the smallest generalised eigenvalue of (-S0, P).
  double alpha_limit(const Matrix& P) const { return min_generalized_eigenvalue(-schur(), P); }
  /// Its error: a = min over e of e'(-S0)e / e'Pe moves by at most (|dS0| + |a| |dP|) / lambda_min(P).
  double alpha_error(const Matrix& P) const {
    const double a = alpha_limit(P);
    return (schur_error() + std::abs(a) * eigensolver_error(P)) / min_eigenvalue(P);
  }
};

}  // namespace hysim::lmi_test

namespace hysim::lmi_test {

/// LMI (14) of Theorem II.2 for (A~ - L C, G, H - K C): P > 0, Q = -((A~ - LC)'P + P(A~ - LC)) >= nu I,
/// G'P = H - K C; with the rounding bounds of forming Q and the equality.
struct LureLmi14 {
  Matrix Q;
  double Q_error = 0.0;            ///< bound on the error of every computed eigenvalue of Q
  double equality_residual = 0.0;  ///< max |G'P - (H - K C)|
  double equality_error = 0.0;     ///< what rounding alone can leave in it

  LureLmi14(const Matrix& A_tilde, const Matrix& L, const Matrix& C, const Matrix& G, const Matrix& H, const Matrix& K, const Matrix& P) {
    const int n = static_cast<int>(P.rows());
    const int p = static_cast<int>(C.rows());
    const Matrix Acl = A_tilde - L * C;
    const Matrix Acl_bound = A_tilde.cwiseAbs() + L.cwiseAbs() * C.cwiseAbs();
    Q = -(Acl.transpose() * P + P * Acl);
    const Matrix E = (gamma(n) + gamma(p) + 2.0 * unit_roundoff) * (Acl_bound.transpose() * P.cwiseAbs() + P.cwiseAbs() * Acl_bound);
    Q_error = E.norm() + eigensolver_error(Q);
    const Matrix residual = G.transpose() * P - (H - K * C);
    equality_residual = residual.cwiseAbs().maxCoeff();
    equality_error = ((gamma(n) + unit_roundoff) * (G.transpose().cwiseAbs() * P.cwiseAbs()) +
                      (gamma(p) + 2.0 * unit_roundoff) * (H.cwiseAbs() + K.cwiseAbs() * C.cwiseAbs()))
                         .maxCoeff();
  }
  /// The bound on the equality residual for a certificate whose equality was imposed by the SDP
  /// through elimination (y = y_p + N z, N a computed null-space basis of the k decision
  /// variables): a backward-stable basis leaves |E y - e| <= 2 k u ||E|| ||y||, with ||E|| <= ||G||
  /// and ||y|| <= ||P|| + ||K|| here, on top of the rounding of evaluating the residual.
  double equality_bound(int decision_variables, const Matrix& G, const Matrix& P, const Matrix& K) const {
    return equality_error + 2.0 * decision_variables * unit_roundoff * G.norm() * (P.norm() + K.norm());
  }
  double nu() const { return min_eigenvalue(Q); }
  /// The smallest generalised eigenvalue of (Q, P): Vdot = -e'Qe <= -alpha e'Pe.
  double alpha(const Matrix& P) const { return min_generalized_eigenvalue(Q, P); }
  double alpha_error(const Matrix& P) const { return (Q_error + std::abs(alpha(P)) * eigensolver_error(P)) / min_eigenvalue(P); }
};

}  // namespace hysim::lmi_test
