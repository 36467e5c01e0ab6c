// The independent re-check of an LMI (14) certificate, from the Lur'e system's own matrices.
#include <fmt/format.h>

#include <cmath>

#include "hysim/core/errors.hpp"
#include "hysim/core/lmi/eigen_checks.hpp"
#include "hysim/observers/lure_observer_design.hpp"

namespace hysim {

LureCertificate check_lure_certificate(const LureSystem& system, double loop_slope, const Matrix& L, const Matrix& K, const Matrix& P,
                                       double nu, double tolerance) {
  system.validate();
  const int n = system.state_dim(), p = system.output_dim(), l = system.multiplier_dim();
  if (p < 1) throw ArgumentError("check_lure_certificate: the system has no output (C is empty)");
  if (L.rows() != n || L.cols() != p || !L.allFinite())
    throw ArgumentError(fmt::format("check_lure_certificate: L is {}x{}, expected finite {}x{}", L.rows(), L.cols(), n, p));
  if (K.rows() != l || K.cols() != p || !K.allFinite())
    throw ArgumentError(fmt::format("check_lure_certificate: K is {}x{}, expected finite {}x{}", K.rows(), K.cols(), l, p));
  if (P.rows() != n || P.cols() != n || !P.allFinite()) throw ArgumentError("check_lure_certificate: P must be a finite n x n matrix");

  LureCertificate c;
  c.P = 0.5 * (P + P.transpose());
  const Matrix A_tilde = system.A - loop_slope * system.G * system.H;
  const Matrix Acl = A_tilde - L * system.C;
  const Matrix lyapunov = Acl.transpose() * c.P + c.P * Acl;
  c.Q = -0.5 * (lyapunov + lyapunov.transpose());
  const Vector eigP = lmi::symmetric_eigenvalues(c.P);
  c.lambda_min_P = eigP.minCoeff();
  c.lambda_max_P = eigP.maxCoeff();
  c.lambda_min_Q = lmi::min_eigenvalue(c.Q);
  c.nu = std::isfinite(nu) ? std::min(nu, c.lambda_min_Q) : c.lambda_min_Q;
  const Matrix block = lyapunov + c.nu * Matrix::Identity(n, n);
  c.max_eig_lmi = lmi::max_eigenvalue(block);
  c.lmi_scale = block.cwiseAbs().maxCoeff();
  const Matrix target = system.H - K * system.C;
  c.equality_residual = (system.G.transpose() * c.P - target).cwiseAbs().maxCoeff() / std::max(1.0, target.cwiseAbs().maxCoeff());
  c.closed_loop_abscissa = lmi::spectral_abscissa(Acl);
  if (c.lambda_min_P > 0.0) {
    c.alpha = lmi::min_generalized_eigenvalue(c.Q, c.P);
    c.paper_eq12_rate = c.lambda_min_Q / c.lambda_min_P;
  }

  std::string failure;
  auto fail = [&](const std::string& why) { failure += (failure.empty() ? "" : "; ") + why; };
  if (!(c.lambda_min_P > 0.0)) fail(fmt::format("P is not positive definite (lambda_min = {:.3g})", c.lambda_min_P));
  if (!(c.nu > 0.0)) fail(fmt::format("nu = lambda_min(Q) = {:.6g} is not positive: (A_tilde - L C, G, H - K C) is not strictly passive", c.nu));
  if (c.max_eig_lmi > tolerance * c.lmi_scale) fail(fmt::format("(14) has eigenvalue {:.3g} > 0", c.max_eig_lmi));
  if (!(c.equality_residual <= tolerance)) fail(fmt::format("G'P = H - KC is violated by {:.3g} (relative)", c.equality_residual));
  c.passed = failure.empty();
  c.failure = failure;
  return c;
}

ExponentialBound lure_error_bound(const LureCertificate& c) {
  return ExponentialBound::from_lyapunov(
      c.lambda_min_P, c.lambda_max_P, c.alpha,
      "from V = e'Pe/2 with Vdot <= -e'Qe/2 (proof of Theorem II.2): "
      "prefactor = lambda_max(P)/lambda_min(P), rate = alpha = lambda_min(P^-1 Q) >= lambda_min(Q)/lambda_max(P). "
      "(12) as printed uses the rate lambda_min(Q)/lambda_min(P), valid only when P is a multiple of I");
}

}  // namespace hysim
