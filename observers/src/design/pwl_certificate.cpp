// The PWL observer problem's data checks and the independent re-check of a certificate, from the
// original matrices only (no balancing, no solver).
#include <fmt/format.h>

#include <Eigen/Cholesky>
#include <cmath>
#include <limits>

#include "hysim/core/errors.hpp"
#include "hysim/core/lmi/eigen_checks.hpp"
#include "hysim/observers/pwl_observer_design.hpp"
#include "pwl_pairs.hpp"

namespace hysim {

PwlCertificate check_pwl_certificate(const PwlSystem& problem, const std::vector<Matrix>& gains, const Matrix& P,
                                     const std::vector<double>& lambdas, double mu, double tolerance, const Vector& congruence) {
  problem.validate();
  const auto pairs = design_detail::ordered_pairs(problem);
  const int n = problem.state_dim();
  if (gains.size() != problem.A.size())
    throw ArgumentError(fmt::format("check_pwl_certificate: {} gains for {} modes", gains.size(), problem.A.size()));
  for (const Matrix& L : gains)
    if (L.rows() != n || L.cols() != problem.output_dim() || !L.allFinite())
      throw ArgumentError(fmt::format("check_pwl_certificate: a gain is {}x{}, expected finite {}x{}", L.rows(), L.cols(), n,
                                      problem.output_dim()));
  if (lambdas.size() != pairs.size())
    throw ArgumentError(fmt::format("check_pwl_certificate: {} multipliers for {} ordered mode pairs", lambdas.size(), pairs.size()));
  if (P.rows() != n || P.cols() != n || !P.allFinite()) throw ArgumentError("check_pwl_certificate: P must be a finite n x n matrix");
  const bool scaled = congruence.size() > 0;
  if (scaled && (congruence.size() != n || !(congruence.array() > 0.0).all() || !congruence.allFinite()))
    throw ArgumentError(fmt::format("check_pwl_certificate: the congruence scaling has {} entries, expected {} finite positive ones",
                                    congruence.size(), n));
  // D M D for the definiteness tests: a congruence, so the verdicts are those of M, but computable
  // where the units make M's entries span more decades than double precision holds.
  const Vector Dv = scaled ? congruence : Vector::Ones(n);
  auto congruent = [&](const Matrix& M) -> Matrix { return scaled ? Matrix(Dv.asDiagonal() * M * Dv.asDiagonal()) : M; };

  PwlCertificate cert;
  cert.P = 0.5 * (P + P.transpose());
  const Matrix P_D = congruent(cert.P);
  const Vector eigP = lmi::symmetric_eigenvalues(P_D);
  if (scaled) {
    // lambda_max(P) directly; lambda_min(P) = 1 / lambda_max(P^-1), P^-1 = D (D P D)^-1 D, each
    // the largest eigenvalue of a matrix computed without cancellation.
    cert.lambda_max_P = lmi::max_eigenvalue(cert.P);
    cert.lambda_min_P = eigP.minCoeff();
    if (cert.lambda_min_P > 0.0) {
      const Eigen::LLT<Matrix> llt(P_D);
      const Matrix inverse = Dv.asDiagonal() * llt.solve(Matrix::Identity(n, n)) * Dv.asDiagonal();
      cert.lambda_min_P = llt.info() == Eigen::Success ? 1.0 / lmi::max_eigenvalue(inverse) : cert.lambda_min_P;
    }
  } else {
    cert.lambda_min_P = eigP.minCoeff();
    cert.lambda_max_P = eigP.maxCoeff();
  }
  for (std::size_t j = 0; j < problem.A.size(); ++j)
    cert.closed_loop_abscissa.push_back(lmi::spectral_abscissa(problem.A[j] - gains[j] * problem.C));

  const double inf = std::numeric_limits<double>::infinity();
  double mu_limit = inf, alpha = inf;
  std::vector<Matrix> M0(pairs.size());
  std::vector<Matrix> offdiag(pairs.size());
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    const auto& pair = pairs[k];
    const Matrix Acl = problem.A[pair.estimate_mode] - gains[pair.estimate_mode] * problem.C;
    const Matrix dA = problem.A[pair.plant_mode] - problem.A[pair.estimate_mode];
    const Vector& H = pair.H;
    const double lambda = lambdas[k];
    M0[k] = Acl.transpose() * cert.P + cert.P * Acl;
    offdiag[k] = cert.P * dA + 0.5 * lambda * H * H.transpose();
    // The compression onto [e; H^T x]: exact, because the x-part of the full LMI only sees H^T x.
    const Vector d = dA * H / H.squaredNorm();
    const Vector b = cert.P * d + 0.5 * lambda * H;
    double block_mu = -inf, block_alpha = -inf;
    const double yardstick = std::max(M0[k].cwiseAbs().maxCoeff(), 1e-300);
    // With a congruence, alpha (congruence-invariant) is computed from D S D and D P D, and mu is
    // bounded below by alpha lambda_min(P) (S <= -alpha P <= -alpha lambda_min(P) I): mu I is not
    // invariant, and at full order its smallest eigenvalue is below rounding in original units.
    auto block_rates = [&](const Matrix& S) {
      if (cert.lambda_min_P > 0.0) block_alpha = lmi::min_generalized_eigenvalue(-congruent(S), P_D);
      block_mu = scaled ? (cert.lambda_min_P > 0.0 ? block_alpha * cert.lambda_min_P : -inf) : -lmi::max_eigenvalue(S);
    };
    if (lambda > 0.0) {
      block_rates(M0[k] + b * b.transpose() / lambda);  // Schur complement of the -lambda corner
    } else if (b.cwiseAbs().maxCoeff() <= tolerance * yardstick) {
      block_rates(M0[k]);
    }
    cert.lmis.push_back({design_detail::pair_name(problem, pair), pair.plant_mode, pair.estimate_mode, lambda, 0.0, 0.0, block_mu});
    mu_limit = std::min(mu_limit, block_mu);
    alpha = std::min(alpha, block_alpha);
  }
  cert.mu = std::isfinite(mu) ? std::min(mu, mu_limit) : mu_limit;
  cert.alpha = alpha;
  // A block with no admissible mu (-inf: lambda = 0 with a cross term) is still evaluated, at the
  // claimed mu (or 0), so that its eigenvalue shows by how much it fails.
  const double mu_evaluated = std::isfinite(cert.mu) ? cert.mu : (std::isfinite(mu) ? mu : 0.0);
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    const Vector& H = pairs[k].H;
    Matrix full(2 * n, 2 * n);
    full << M0[k] + mu_evaluated * Matrix::Identity(n, n), offdiag[k], offdiag[k].transpose(), -lambdas[k] * H * H.transpose();
    if (scaled) {
      Vector D2(2 * n);
      D2 << Dv, Dv;
      full = D2.asDiagonal() * full * D2.asDiagonal();
    }
    cert.lmis[k].max_eigenvalue = lmi::max_eigenvalue(full);
    cert.lmis[k].scale = full.cwiseAbs().maxCoeff();
  }

  std::string failure;
  auto fail = [&](const std::string& why) { failure += (failure.empty() ? "" : "; ") + why; };
  // P > 0 must hold above the eigenvalue solver's rounding (n eps |P|), or it is not decided.
  const double rounding = static_cast<double>(n) * std::numeric_limits<double>::epsilon() * eigP.cwiseAbs().maxCoeff();
  if (!(eigP.minCoeff() > rounding))
    fail(fmt::format("P is not positive definite above rounding (lambda_min = {:.3g}{}, rounding {:.2g})", eigP.minCoeff(),
                     scaled ? " after the congruence" : "", rounding));
  for (std::size_t k = 0; k < pairs.size(); ++k)
    if (!(lambdas[k] >= 0.0)) fail(fmt::format("multiplier of {} is negative ({:.3g})", cert.lmis[k].name, lambdas[k]));
  if (!(cert.mu > 0.0)) fail(fmt::format("mu = {:.6g} is not positive: no decrease (5) is certified", cert.mu));
  for (const auto& block : cert.lmis)
    if (block.max_eigenvalue > tolerance * block.scale)
      fail(fmt::format("{} has eigenvalue {:.3g} > 0 (tolerance {:.2g})", block.name, block.max_eigenvalue, tolerance * block.scale));
  cert.passed = failure.empty();
  cert.failure = failure;
  return cert;
}

ExponentialBound pwl_error_bound(const PwlCertificate& c) {
  return ExponentialBound::from_lyapunov(
      c.lambda_min_P, c.lambda_max_P, c.alpha,
      "from V = e'Pe with Vdot <= -mu e'e (5) sharpened to Vdot <= -alpha V: "
      "prefactor = lambda_max(P)/lambda_min(P), rate = alpha = largest a such that every LMI holds with mu I replaced by a P "
      "(alpha >= mu/lambda_max(P))");
}

}  // namespace hysim
