// (14) for given gains by a Riccati inequality in the part of P the equality leaves free.
#include "hysim/observers/lure_riccati_certificate.hpp"

#include <fmt/format.h>

#include <Eigen/LU>
#include <Eigen/QR>
#include <chrono>
#include <cmath>
#include <complex>
#include <limits>

#include "hysim/core/errors.hpp"
#include "hysim/core/lmi/eigen_checks.hpp"
#include "hysim/core/lmi/riccati.hpp"

namespace hysim {
namespace {

using Clock = std::chrono::steady_clock;

// Everything that does not depend on alpha: the closed loop in z = T^-1 x and the fixed part of
// T^T P T.
struct Split {
  int l = 0, r = 0;
  Matrix T, T_inverse;
  Matrix Az;  // T^-1 Abar T
  Matrix Pc;  // [W G  W N; (W N)^T  0]
};

// The reduced Riccati data at alpha, or a reason why the test fails before the Hamiltonian.
struct Reduced {
  Matrix F, R, Q;
  std::string failure;
};

Reduced reduce(const Split& s, double alpha) {
  Reduced out;
  const Matrix Fc = s.Az.transpose() * s.Pc + s.Pc * s.Az + alpha * s.Pc;
  const Matrix F11 = Fc.topLeftCorner(s.l, s.l);
  const double top = lmi::max_eigenvalue(F11);
  if (!(top < 0.0)) {
    out.failure = fmt::format("the block of the LMI the equality fixes (G^T-part) is not negative definite (largest eigenvalue {:.3g})", top);
    return out;
  }
  if (s.r == 0) return out;
  const Matrix M = (-F11).inverse();
  const Matrix A21 = s.Az.bottomLeftCorner(s.r, s.l), A22 = s.Az.bottomRightCorner(s.r, s.r);
  const Matrix F12 = Fc.topRightCorner(s.l, s.r), F22 = Fc.bottomRightCorner(s.r, s.r);
  out.F = A22 + 0.5 * alpha * Matrix::Identity(s.r, s.r) + A21 * M * F12;
  out.R = A21 * M * A21.transpose();
  out.Q = F22 + F12.transpose() * M * F12;
  out.R = 0.5 * (out.R + out.R.transpose()).eval();
  out.Q = 0.5 * (out.Q + out.Q.transpose()).eval();
  return out;
}

}  // namespace

std::string LureRiccatiOptions::validate() const {
  std::string problems;
  auto note = [&](const std::string& line) { problems += (problems.empty() ? "" : "\n") + line; };
  if (!std::isfinite(loop_slope)) note(fmt::format("LureRiccatiOptions: loop_slope = {} must be finite", loop_slope));
  if (!(relative_tolerance >= 1e-9 && relative_tolerance <= 0.5))
    note(fmt::format("LureRiccatiOptions: relative_tolerance = {} must be in [1e-9, 0.5]", relative_tolerance));
  if (!(axis_tolerance > 0.0 && axis_tolerance <= 1e-3))
    note(fmt::format("LureRiccatiOptions: axis_tolerance = {} must be in (0, 1e-3]", axis_tolerance));
  if (!(check_tolerance > 0.0) || check_tolerance > 1e-3)
    note(fmt::format("LureRiccatiOptions: check_tolerance = {} must be in (0, 1e-3]", check_tolerance));
  return problems;
}

std::string LureRiccatiCertificate::brief_report() const {
  const LureCertificate& c = design.certificate;
  return fmt::format("Lur'e observer {} (verification of given gains, (14) by a Riccati inequality): {}; alpha in [{:.6g}, {:.6g}] 1/s, "
                     "max eig (14) {:.3g} (scale {:.3g}), equality residual {:.2g}, lambda_min(P) = {:.4g}; {} Hamiltonian tests, "
                     "Riccati residual {:.2g}; {:.3f} s",
                     to_string(design.status), design.message, alpha_feasible, alpha_infeasible, c.max_eig_lmi, c.lmi_scale,
                     c.equality_residual, c.lambda_min_P, hamiltonian_tests, riccati_residual, design.solve_time_s);
}

LureRiccatiCertificate certify_lure_gains(const LureSystem& system, const Matrix& L, const Matrix& K, const LureRiccatiOptions& options) {
  const auto t0 = Clock::now();
  system.validate();
  if (const std::string bad = options.validate(); !bad.empty()) throw ArgumentError(bad);
  const int n = system.state_dim(), p = system.output_dim(), l = system.multiplier_dim();
  if (L.rows() != n || L.cols() != p || !L.allFinite())
    throw ArgumentError(fmt::format("certify_lure_gains: L is {}x{}, expected finite {}x{}", L.rows(), L.cols(), n, p));
  if (K.rows() != l || K.cols() != p || !K.allFinite())
    throw ArgumentError(fmt::format("certify_lure_gains: K is {}x{}, expected finite {}x{}", K.rows(), K.cols(), l, p));

  LureRiccatiCertificate out;
  LureObserverDesign& d = out.design;
  d.verification = true;
  d.L = L;
  d.K = K;
  d.loop_slope = options.loop_slope;
  d.A_tilde = system.A - options.loop_slope * system.G * system.H;
  d.gain_norm_L = lmi::spectral_norm(L);
  d.gain_norm_K = K.size() ? lmi::spectral_norm(K) : 0.0;
  auto finish = [&](DesignStatus status, std::string message) {
    d.status = status;
    d.message = std::move(message);
    d.solve_time_s = std::chrono::duration<double>(Clock::now() - t0).count();
    return out;
  };

  const Matrix Abar = d.A_tilde - L * system.C;
  const Matrix W = system.H - K * system.C;
  const Matrix WG = W * system.G;
  const double asymmetry = (WG - WG.transpose()).cwiseAbs().maxCoeff();
  if (asymmetry > 1e-12 * std::max(1.0, WG.cwiseAbs().maxCoeff()))
    return finish(DesignStatus::infeasible,
                  fmt::format("G^T P = H - K C needs (H - K C) G = G^T P G symmetric; it is not (asymmetry {:.3g}): no P exists", asymmetry));
  const Matrix WGs = 0.5 * (WG + WG.transpose());
  if (!(lmi::min_eigenvalue(WGs) > 0.0))
    return finish(DesignStatus::infeasible,
                  fmt::format("G^T P = H - K C needs (H - K C) G = G^T P G positive definite; its smallest eigenvalue is {:.3g}: no P exists",
                              lmi::min_eigenvalue(WGs)));
  const double abscissa = lmi::spectral_abscissa(Abar);
  if (!(abscissa < 0.0))
    return finish(DesignStatus::infeasible,
                  fmt::format("A_tilde - L C is not Hurwitz (abscissa {:.6g} 1/s): no P exists", abscissa));

  Split s;
  s.l = l;
  s.r = n - l;
  const Eigen::HouseholderQR<Matrix> qr(system.G);
  const Matrix Qfull = qr.householderQ() * Matrix::Identity(n, n);
  const Matrix N = Qfull.rightCols(s.r);
  s.T.resize(n, n);
  s.T << system.G, N;
  s.T_inverse.resize(n, n);
  s.T_inverse << (system.G.transpose() * system.G).ldlt().solve(system.G.transpose()), N.transpose();
  s.Az = s.T_inverse * Abar * s.T;
  s.Pc = Matrix::Zero(n, n);
  s.Pc.topLeftCorner(l, l) = WGs;
  s.Pc.topRightCorner(l, s.r) = W * N;
  s.Pc.bottomLeftCorner(s.r, l) = (W * N).transpose();

  auto passes = [&](double alpha) {
    ++out.hamiltonian_tests;
    const Reduced red = reduce(s, alpha);
    if (!red.failure.empty()) {
      out.upper_reason = red.failure;
      return false;
    }
    if (s.r == 0) return true;
    const Matrix Ham = lmi::hamiltonian(red.F, red.R, red.Q);
    const std::complex<double> nearest = lmi::eigenvalue_nearest_imaginary_axis(Ham);
    const double scale = std::max(1.0, Ham.cwiseAbs().maxCoeff());
    if (std::isfinite(nearest.real()) && std::abs(nearest.real()) > options.axis_tolerance * scale) return true;
    out.upper_reason = fmt::format("the reduced Riccati inequality's Hamiltonian has an eigenvalue on the imaginary axis (at {:.6g} rad/s)",
                                   std::abs(nearest.imag()));
    return false;
  };
  double hi = -2.0 * abscissa;
  out.upper_reason = fmt::format("alpha/2 reaches the decay rate of A_tilde - L C ({:.6g} 1/s)", -abscissa);
  if (!passes(0.0)) {
    out.alpha_infeasible = 0.0;
    return finish(DesignStatus::infeasible, "(14) has no solution for these gains: " + out.upper_reason);
  }
  double lo = 0.0;
  while (hi - lo > options.relative_tolerance * hi) {
    const double mid = 0.5 * (lo + hi);
    if (passes(mid))
      lo = mid;
    else
      hi = mid;
  }
  out.alpha_feasible = lo;
  out.alpha_infeasible = hi;

  // S from the Riccati equation with Q + eps I at the feasible end (a little inside if needed).
  std::string failures;
  for (double alpha : {lo, lo - 4.0 * (hi - lo), lo - 32.0 * (hi - lo)}) {
    if (alpha < 0.0) alpha = 0.0;
    const Reduced red = reduce(s, alpha);
    if (!red.failure.empty()) continue;
    Matrix Pz = s.Pc;
    bool solved = s.r == 0;
    for (double eps = 1e-2; !solved && eps >= 1e-10; eps *= 0.01) {
      const double q = std::max(red.Q.cwiseAbs().maxCoeff(), 1e-300);
      const lmi::RiccatiSolution sol = lmi::stabilizing_riccati_solution(red.F, red.R, red.Q + eps * q * Matrix::Identity(s.r, s.r));
      if (!sol.ok()) {
        failures += (failures.empty() ? "" : "; ") + sol.failure;
        continue;
      }
      out.riccati_residual = sol.residual;
      Pz.bottomRightCorner(s.r, s.r) = sol.X;
      solved = true;
    }
    if (!solved) continue;
    const Matrix P = s.T_inverse.transpose() * Pz * s.T_inverse;
    d.certificate = check_lure_certificate(system, options.loop_slope, L, K, 0.5 * (P + P.transpose()),
                                           std::numeric_limits<double>::infinity(), options.check_tolerance);
    if (d.certificate.passed) break;
    failures += (failures.empty() ? "" : "; ") + d.certificate.failure;
  }
  d.bound = lure_error_bound(d.certificate);
  if (!d.certificate.passed)
    return finish(DesignStatus::certificate_rejected,
                  "the Hamiltonian test passed, but no Riccati solution gave a P that passes the re-check: " + failures);
  return finish(DesignStatus::certified, fmt::format("certified: alpha = {:.6g} 1/s, nu = {:.6g} (the exact test fails at {:.6g} 1/s: {})",
                                                     d.certificate.alpha, d.certificate.nu, hi, out.upper_reason));
}

}  // namespace hysim
