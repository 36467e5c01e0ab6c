// Common-gain PWL observers by the circle criterion: Hamiltonian eigenvalue tests for the decay
// rate, Riccati equations for P and for the gain, the SDP designs' re-check for the certificate.
#include "hysim/observers/pwl_circle_design.hpp"

#include <fmt/format.h>

#include <Eigen/Cholesky>
#include <chrono>
#include <cmath>
#include <limits>

#include "balancing.hpp"
#include "hysim/core/errors.hpp"
#include "hysim/core/lmi/eigen_checks.hpp"
#include "hysim/core/lmi/riccati.hpp"
#include "pwl_pairs.hpp"

namespace hysim {
namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// The sector form of the first ordered pair (plant in a, estimate in b) in balanced coordinates:
// e' = (A_b - L C) e + d phi, phi in [0, H^T e], |H| = 1. The multiplier is fixed at lambda = 2|d|
// (the LMI is homogeneous in (P, lambda)), which makes the Hamiltonian's two off-diagonal blocks
// the same size.
struct SectorForm {
  design_detail::Balancing balancing;
  Matrix Ab, C;
  Vector d, H;
  double H_norm = 1.0;  // |T^T H| of the original H
  double lambda = 1.0;
  int n = 0;
};

SectorForm sector_form(const PwlSystem& plant, bool balance) {
  if (plant.mode_count() != 2 || plant.boundaries.size() != 1)
    throw ModelError(fmt::format("the circle-criterion design needs a bimodal PWL system (2 modes, 1 boundary); this one has {} modes and {} "
                                 "boundaries (use design_pwl_observer, the SDP design, for it)",
                                 plant.mode_count(), plant.boundaries.size()));
  SectorForm s;
  s.balancing = design_detail::balance(plant.A, plant.C, balance);
  const auto pair = design_detail::ordered_pairs(plant).front();
  s.Ab = s.balancing.system(plant.A[pair.estimate_mode]);
  const Matrix Aa = s.balancing.system(plant.A[pair.plant_mode]);
  s.C = s.balancing.output(plant.C);
  const Vector TH = s.balancing.T() * pair.H;
  s.H_norm = TH.norm();
  s.H = TH / s.H_norm;
  s.d = (Aa - s.Ab) * s.H;
  s.n = plant.state_dim();
  s.lambda = 2.0 * s.d.norm();
  if (!(s.lambda > 0.0)) throw ModelError("the two modes have the same matrix: there is nothing to certify beyond one linear observer");
  return s;
}

Matrix identity(int n) { return Matrix::Identity(n, n); }

// The analysis Hamiltonian for the closed loop Abar at shift alpha (balanced units).
Matrix analysis_hamiltonian(const SectorForm& s, const Matrix& Abar, double alpha) {
  const Matrix F = Abar + 0.5 * alpha * identity(s.n) + 0.5 * s.d * s.H.transpose();
  return lmi::hamiltonian(F, s.d * s.d.transpose() / s.lambda, 0.25 * s.lambda * s.H * s.H.transpose());
}

struct Analysis {
  bool feasible = false;
  std::string reason;  // why not (or the upper end's reason)
  CircleCriterionSearch search;  // alphas in balanced units until converted
};

// The largest alpha with a certificate for Abar (balanced), by bisection on the Hamiltonian test,
// starting from a known feasible lower end `lo` (0 if none is known).
Analysis analyse(const SectorForm& s, const Matrix& L_s, const CircleDesignOptions& o, double known_feasible) {
  Analysis a;
  const Matrix Abar = s.Ab - L_s * s.C;
  const double abscissa = std::max(lmi::spectral_abscissa(Abar), lmi::spectral_abscissa(Abar + s.d * s.H.transpose()));
  const double omega = s.balancing.omega;
  if (!(abscissa < 0.0)) {
    a.reason = fmt::format("a frozen error mode A_j - L C is not Hurwitz (abscissa {:.6g} 1/s): no common Lyapunov matrix exists",
                           abscissa * omega);
    a.search.alpha_infeasible = 0.0;
    a.search.upper_reason = a.reason;
    return a;
  }
  double hi = -2.0 * abscissa;
  a.search.upper_reason = fmt::format("alpha/2 reaches the decay rate of a frozen error mode A_j - L C ({:.6g} 1/s)", -abscissa * omega);
  auto passes = [&](double alpha) {
    ++a.search.hamiltonian_tests;
    const Matrix Ham = analysis_hamiltonian(s, Abar, alpha);
    const std::complex<double> nearest = lmi::eigenvalue_nearest_imaginary_axis(Ham);
    const double scale = std::max(1.0, Ham.cwiseAbs().maxCoeff());
    const bool ok = std::isfinite(nearest.real()) && std::abs(nearest.real()) > o.axis_tolerance * scale;
    if (!ok)
      a.search.upper_reason = fmt::format("the Hamiltonian has an eigenvalue on the imaginary axis: 1 - Re G(jw - alpha/2) vanishes at "
                                          "w = {:.6g} rad/s",
                                          std::abs(nearest.imag()) * omega);
    return ok;
  };
  double lo = 0.0;
  if (known_feasible > 0.0 && known_feasible < hi && passes(known_feasible)) {
    lo = known_feasible;
  } else if (!passes(0.0)) {
    a.reason = "no common Lyapunov matrix exists for this gain (circle criterion violated at alpha = 0, to the eigenvalue test's "
               "tolerance): " + a.search.upper_reason;
    a.search.alpha_infeasible = 0.0;
    return a;
  }
  while (hi - lo > o.relative_tolerance * hi) {
    const double mid = 0.5 * (lo + hi);
    if (passes(mid))
      lo = mid;
    else
      hi = mid;
  }
  a.search.alpha_feasible = lo;
  a.search.alpha_infeasible = hi;
  a.feasible = true;
  return a;
}

// P for the shift alpha (balanced): the stabilizing solution of the Riccati equation with
// Q = lambda/4 H H^T + eps I. The eps I term makes P positive definite in the directions H^T does
// not see (the beam's antisymmetric modes leave mid-span at rest) and the LMI's Schur complement
// -eps I, i.e. strict. The largest eps the Hamiltonian test admits keeps P best conditioned (the
// fast modes' part of P is of the order of eps).
struct LyapunovMatrix {
  Matrix P_s;
  double eps = 0.0;
  double residual = 0.0;
  int sign_iterations = 0;
  int tests = 0;
  bool ill_conditioned = false;  // a P was found but is not positive definite above rounding
  std::string failure;
};

LyapunovMatrix lyapunov_matrix(const SectorForm& s, const Matrix& Abar, double alpha, const CircleDesignOptions& o) {
  LyapunovMatrix out;
  const Matrix F = Abar + 0.5 * alpha * identity(s.n) + 0.5 * s.d * s.H.transpose();
  const Matrix R = s.d * s.d.transpose() / s.lambda;
  const Matrix Q0 = 0.25 * s.lambda * s.H * s.H.transpose();
  // The regularisation is weighted by each coordinate's rate (the row sums of |F|): a slow
  // coordinate then gets a term as small as its rate, which the Hamiltonian test tolerates, and
  // every part of P comes out of the same order instead of spanning the stiffness ratio.
  const Vector rates = F.cwiseAbs().rowwise().sum();
  const Matrix W = Matrix((rates / rates.maxCoeff()).asDiagonal());
  for (double eps = 1e-1; eps >= 1e-12; eps *= 0.1) {
    const Matrix Q = Q0 + eps * Q0.norm() * W;
    ++out.tests;
    if (lmi::has_imaginary_axis_eigenvalue(lmi::hamiltonian(F, R, Q), o.axis_tolerance)) continue;
    const lmi::RiccatiSolution r = lmi::stabilizing_riccati_solution(F, R, Q);
    out.sign_iterations += r.sign_iterations;
    out.residual = r.residual;
    if (!r.ok()) {
      out.failure = r.failure;
      continue;
    }
    // P must be positive definite well above the rounding of its own eigenvalues; the smallest
    // eigenvalue grows with eps, so a smaller eps cannot help: the caller backs off alpha instead.
    const Vector eigP = lmi::symmetric_eigenvalues(r.X);
    if (!(eigP.minCoeff() > 100.0 * s.n * std::numeric_limits<double>::epsilon() * eigP.cwiseAbs().maxCoeff())) {
      out.failure = fmt::format("P is too ill-conditioned for double precision (eigenvalues {:.3g} .. {:.3g}, eps = {:.0e})",
                                eigP.minCoeff(), eigP.maxCoeff(), eps);
      out.ill_conditioned = true;
      return out;
    }
    out.P_s = r.X;
    out.eps = eps;
    out.failure.clear();
    return out;
  }
  if (out.failure.empty()) out.failure = "no eps in [1e-12, 0.1] leaves the Hamiltonian without imaginary-axis eigenvalues";
  return out;
}

struct Attempt {
  CircleObserverDesign out;
  bool ill_conditioned = false;  // every P the Riccati equations gave was numerically singular
};

// `stop_if_ill_conditioned`: give up at the first numerically singular P instead of backing off
// alpha (the caller then tries the eigen-basis, which keeps the whole rate).
Attempt attempt_certificate(const PwlSystem& plant, const SectorForm& s, const Matrix& L_s, const CircleDesignOptions& o,
                            double known_feasible, bool stop_if_ill_conditioned) {
  Attempt result;
  CircleObserverDesign& out = result.out;
  PwlObserverDesign& d = out.design;
  d.objective = DesignObjective::max_decay;
  d.state_scaling = s.balancing.t;
  d.time_scaling = s.balancing.omega;
  const Matrix L = s.balancing.gain_from_balanced(L_s);
  d.L = {L, L};
  d.gain_norms = {lmi::spectral_norm(L), lmi::spectral_norm(L)};
  const auto t0 = Clock::now();
  Analysis a = analyse(s, L_s, o, known_feasible);
  out.certification_time_s = seconds_since(t0);
  a.search.alpha_feasible *= s.balancing.omega;
  a.search.alpha_infeasible *= s.balancing.omega;
  out.search = a.search;
  if (!a.feasible) {
    d.status = DesignStatus::infeasible;
    d.message = a.reason;
    return result;
  }
  // The certificate at the bracket's feasible end; should its P fail the re-check (rounding at
  // the edge of feasibility), again a little further inside.
  const Matrix Abar = s.Ab - L_s * s.C;
  const double lambda = s.lambda * s.balancing.omega / (s.H_norm * s.H_norm);
  const double lo = a.search.alpha_feasible / s.balancing.omega,
               width = (a.search.alpha_infeasible - a.search.alpha_feasible) / s.balancing.omega;
  std::string failures;
  for (double backoff : {0.0, 4.0, 32.0, 0.02 * lo / std::max(width, 1e-300), 0.1 * lo / std::max(width, 1e-300), 0.3 * lo / std::max(width, 1e-300)}) {
    const double alpha_p = std::max(0.0, lo - backoff * width);
    const auto t1 = Clock::now();
    const LyapunovMatrix m = lyapunov_matrix(s, Abar, alpha_p, o);
    out.certification_time_s += seconds_since(t1);
    out.search.riccati_residual = m.residual;
    out.search.sign_iterations += m.sign_iterations;
    out.search.hamiltonian_tests += m.tests;
    result.ill_conditioned = m.ill_conditioned;
    if (m.P_s.size() == 0) {
      failures += fmt::format("{}at alpha = {:.6g} 1/s: {}", failures.empty() ? "" : "; ", alpha_p * s.balancing.omega, m.failure);
      if (m.ill_conditioned && stop_if_ill_conditioned) break;
      continue;
    }
    const auto t2 = Clock::now();
    d.certificate = check_pwl_certificate(plant, d.L, s.balancing.lyapunov_from_balanced(m.P_s), {lambda, lambda},
                                          std::numeric_limits<double>::infinity(), o.check_tolerance, s.balancing.t);
    out.check_time_s += seconds_since(t2);
    if (d.certificate.passed) break;
    result.ill_conditioned = false;
    failures += fmt::format("{}at alpha = {:.6g} 1/s: {}", failures.empty() ? "" : "; ", alpha_p * s.balancing.omega, d.certificate.failure);
  }
  d.bound = pwl_error_bound(d.certificate);
  if (!d.certificate.passed) {
    d.status = d.certificate.P.size() ? DesignStatus::certificate_rejected : DesignStatus::solver_failed;
    d.message = "the Hamiltonian test passed, but no Riccati solution gave a P that passes the re-check: " + failures;
    return result;
  }
  d.status = DesignStatus::certified;
  d.message = fmt::format("certified: alpha = {:.6g} 1/s (the exact test fails at {:.6g} 1/s: {}), |L| = {:.4g}", d.certificate.alpha,
                          out.search.alpha_infeasible, out.search.upper_reason, d.gain_norms.front());
  return result;
}

// The real block-diagonal (pseudo-eigenvector) basis of the error dynamics' midpoint A_b - L C +
// d H^T / 2, columns of unit length: in it the stiff, overdamped element modes are near-normal
// 2 x 2 blocks instead of 1e4 : 1 shears, and the certificate's P is well conditioned.
Matrix eigen_basis(const PwlSystem& plant, const Matrix& L) {
  const auto pair = design_detail::ordered_pairs(plant).front();
  const Matrix& Ab = plant.A[pair.estimate_mode];
  const Vector d = (plant.A[pair.plant_mode] - Ab) * pair.H / pair.H.squaredNorm();
  const Eigen::EigenSolver<Matrix> eigen(Ab - L * plant.C + 0.5 * d * pair.H.transpose(), true);
  if (eigen.info() != Eigen::Success) return {};
  Matrix V = eigen.pseudoEigenvectors();
  for (Eigen::Index k = 0; k < V.cols(); ++k) {
    const double norm = V.col(k).norm();
    if (!(norm > 0.0)) return {};
    V.col(k) /= norm;
  }
  return V;
}

// The certificate, in the plant's (balanced) coordinates first; if every P found there is
// numerically singular, in the eigen-basis z = V^-1 x, where it is re-checked on the plant
// transformed there (in_basis), and the bound is converted back to e'e with cond(V)^2.
CircleObserverDesign certify(const PwlSystem& plant, const SectorForm& s, const Matrix& L_s, const CircleDesignOptions& o,
                             double known_feasible) {
  Attempt first = attempt_certificate(plant, s, L_s, o, known_feasible, o.eigen_basis);
  if (first.out.ok() || !first.ill_conditioned || !o.eigen_basis) return std::move(first.out);
  // What the plant's own coordinates give when the eigen-basis fails too: alpha backed off.
  auto fallback = [&](const std::string& why) {
    Attempt again = attempt_certificate(plant, s, L_s, o, known_feasible, false);
    if (!again.out.ok()) again.out.design.message += "; " + why;
    return std::move(again.out);
  };
  const auto t0 = Clock::now();
  const Matrix L = s.balancing.gain_from_balanced(L_s);
  const Matrix V = eigen_basis(plant, L);
  const Eigen::PartialPivLU<Matrix> lu(V.size() ? V : Matrix::Identity(1, 1));
  if (V.size() == 0 || !(lu.rcond() > 1e-12)) return fallback("the eigen-basis to try instead is singular or not computable");
  const PwlSystem z = in_basis(plant, V);
  const Matrix Lz = lu.solve(L);
  const SectorForm sz = sector_form(z, o.balance);
  const double known_z = first.out.search.alpha_feasible / sz.balancing.omega;
  Attempt second = attempt_certificate(z, sz, sz.balancing.gain_to_balanced(Lz), o, known_z, false);
  if (!second.out.ok()) return fallback("in the eigen-basis: " + second.out.design.message);
  CircleObserverDesign& out = second.out;
  out.basis = V;
  out.basis_condition = lmi::spectral_norm(V) * lmi::spectral_norm(lu.inverse());
  out.similarity_residual = 0.0;
  for (int j = 0; j < plant.mode_count(); ++j)
    out.similarity_residual =
        std::max(out.similarity_residual, (plant.A[j] * V - V * z.A[j]).norm() / std::max(plant.A[j].norm() * V.norm(), 1e-300));
  out.design.L = {L, L};
  out.design.gain_norms = first.out.design.gain_norms;
  const double second_check_s = out.check_time_s;
  out.certification_time_s = first.out.certification_time_s + seconds_since(t0) - second_check_s;
  out.check_time_s = first.out.check_time_s + second_check_s;
  out.search.hamiltonian_tests += first.out.search.hamiltonian_tests;
  out.search.sign_iterations += first.out.search.sign_iterations;
  // e = V z: e'e <= |V|^2 z'z and z(0)'z(0) <= |V^-1|^2 e(0)'e(0).
  const double c2 = out.basis_condition * out.basis_condition;
  out.design.bound.prefactor *= c2;
  out.design.bound.formula += fmt::format("; certified in the eigen-basis z = V^-1 e, so the prefactor includes cond(V)^2 = {:.3g}", c2);
  out.design.message = fmt::format(
      "certified: alpha = {:.6g} 1/s (the exact test fails at {:.6g} 1/s: {}), |L| = {:.4g}; certified in the eigen-basis z = V^-1 x "
      "of A_b - L C + d H^T/2 (cond(V) = {:.3g}, similarity residual {:.2g}): in the plant's own coordinates every P was numerically "
      "singular",
      out.design.certificate.alpha, out.search.alpha_infeasible, out.search.upper_reason, out.design.gain_norms.front(),
      out.basis_condition, out.similarity_residual);
  return out;
}

// The filter Riccati gain for shift alpha (balanced), or nullopt-like empty matrix.
Matrix filter_gain(const SectorForm& s, double alpha, double gamma) {
  const Matrix At = s.Ab + 0.5 * alpha * identity(s.n) + 0.5 * s.d * s.H.transpose();
  const Matrix R = 0.25 * s.lambda * s.H * s.H.transpose() - gamma * s.C.transpose() * s.C;
  const Matrix Q0 = s.d * s.d.transpose() / s.lambda;
  const Matrix Q = Q0 + 1e-6 * std::max(Q0.norm(), 1e-12) * identity(s.n);
  const lmi::RiccatiSolution r = lmi::stabilizing_riccati_solution(At.transpose(), R, Q);
  if (!r.ok()) return {};
  const Eigen::LLT<Matrix> llt(r.X);
  if (llt.info() != Eigen::Success) return {};
  return 0.5 * gamma * r.X * s.C.transpose();
}

}  // namespace

PwlSystem in_basis(const PwlSystem& plant, const Matrix& V) {
  plant.validate();
  const int n = plant.state_dim();
  if (V.rows() != n || V.cols() != n || !V.allFinite())
    throw ArgumentError(fmt::format("in_basis: V is {}x{}, expected a finite {}x{} matrix", V.rows(), V.cols(), n, n));
  const Eigen::PartialPivLU<Matrix> lu(V);
  if (!(lu.rcond() > 1e-14)) throw ArgumentError(fmt::format("in_basis: V is singular (reciprocal condition {:.2g})", lu.rcond()));
  PwlSystem z = plant;
  for (Matrix& A : z.A) A = lu.solve(A * V);
  z.B = lu.solve(plant.B);
  z.C = plant.C * V;
  for (PwlBoundary& b : z.boundaries) b.H = V.transpose() * b.H;
  return z;
}

std::string CircleDesignOptions::validate() const {
  std::string problems;
  auto note = [&](const std::string& line) { problems += (problems.empty() ? "" : "\n") + line; };
  if (!(gain_weight > 0.0) || !std::isfinite(gain_weight))
    note(fmt::format("CircleDesignOptions: gain_weight = {} must be finite and > 0", gain_weight));
  if (!(relative_tolerance >= 1e-9 && relative_tolerance <= 0.5))
    note(fmt::format("CircleDesignOptions: relative_tolerance = {} must be in [1e-9, 0.5]", relative_tolerance));
  if (!(axis_tolerance > 0.0 && axis_tolerance <= 1e-3))
    note(fmt::format("CircleDesignOptions: axis_tolerance = {} must be in (0, 1e-3]", axis_tolerance));
  if (!(check_tolerance > 0.0) || check_tolerance > 1e-3)
    note(fmt::format("CircleDesignOptions: check_tolerance = {} must be in (0, 1e-3]", check_tolerance));
  if (!(target_alpha >= 0.0) || !std::isfinite(target_alpha))
    note(fmt::format("CircleDesignOptions: target_alpha = {} must be finite and >= 0", target_alpha));
  return problems;
}

std::string CircleObserverDesign::brief_report() const {
  const PwlCertificate& c = design.certificate;
  std::string lmis;
  for (const PwlLmiCheck& l : c.lmis) lmis += fmt::format("{}{} max eig {:.3g}", lmis.empty() ? "" : ", ", l.name, l.max_eigenvalue);
  const std::string weight = gain_weight_used > 0.0 ? fmt::format(", gain weight {:g}", gain_weight_used) : "";
  return fmt::format("PWL observer {} ({}{}, common gain, circle criterion): {}; alpha in [{:.6g}, {:.6g}] 1/s, {}{}|L| = {:.4g}; "
                     "{} Hamiltonian tests, Riccati residual {:.2g}; {:.3f} s (synthesis {:.3f}, certificate {:.3f}, re-check {:.3f})",
                     to_string(design.status), design.verification ? "verification of a given gain" : "synthesis", weight, design.message,
                     search.alpha_feasible, search.alpha_infeasible, lmis, lmis.empty() ? "" : "; ",
                     design.gain_norms.empty() ? 0.0 : design.gain_norms.front(), search.hamiltonian_tests, search.riccati_residual,
                     design.solve_time_s, synthesis_time_s, certification_time_s, check_time_s);
}

CircleObserverDesign certify_common_gain(const PwlSystem& plant, const Matrix& L, const CircleDesignOptions& options) {
  const auto t0 = Clock::now();
  plant.validate();
  if (const std::string bad = options.validate(); !bad.empty()) throw ArgumentError(bad);
  if (L.rows() != plant.state_dim() || L.cols() != plant.output_dim() || !L.allFinite())
    throw ArgumentError(fmt::format("certify_common_gain: L is {}x{}, expected finite {}x{}", L.rows(), L.cols(), plant.state_dim(),
                                    plant.output_dim()));
  const SectorForm s = sector_form(plant, options.balance);
  CircleObserverDesign out = certify(plant, s, s.balancing.gain_to_balanced(L), options, 0.0);
  out.design.verification = true;
  out.design.L = {L, L};
  out.design.solve_time_s = seconds_since(t0);
  return out;
}

CircleObserverDesign design_pwl_observer_circle(const PwlSystem& plant, const CircleDesignOptions& options) {
  const auto t0 = Clock::now();
  plant.validate();
  if (const std::string bad = options.validate(); !bad.empty()) throw ArgumentError(bad);
  const SectorForm s = sector_form(plant, options.balance);
  // gamma: the options' gain weight, raised tenfold (four times at most) while the filter Riccati
  // equation has no solution even at alpha = 0: a plant whose output sees the contact only weakly
  // needs more injection before any common gain exists.
  double gamma = options.gain_weight;
  int solves = 0;
  auto gain_at = [&](double alpha) {
    ++solves;
    return filter_gain(s, alpha, gamma);
  };
  Matrix best = gain_at(0.0);
  for (int raise = 0; raise < 4 && best.size() == 0; ++raise) {
    gamma *= 10.0;
    best = gain_at(0.0);
  }
  auto no_gain = [&](std::string why) {
    CircleObserverDesign out;
    out.design.status = DesignStatus::infeasible;
    out.design.message = std::move(why);
    out.gain_weight_used = gamma;
    out.synthesis_riccati_solves = solves;
    out.design.solve_time_s = out.synthesis_time_s = seconds_since(t0);
    return out;
  };
  if (best.size() == 0)
    return no_gain(fmt::format(
        "the filter Riccati equation has no stabilizing positive definite solution even at alpha = 0 for gain weights {:g} to {:g}: no "
        "common-gain design found (design_pwl_observer, with a gain per mode, may still find one)",
        options.gain_weight, gamma));
  // The rate of the first gain, exactly: the synthesis then tries to beat it (or, with a target
  // rate, the gain is built for that shift alone).
  double lo = 0.0;
  if (options.target_alpha > 0.0) {
    lo = options.target_alpha / s.balancing.omega;
    best = gain_at(lo);
    if (best.size() == 0)
      return no_gain(fmt::format("the filter Riccati equation has no stabilizing positive definite solution at the target alpha = {:g} "
                                 "1/s (gain weight {:g}): ask for a slower rate or a larger gain_weight",
                                 options.target_alpha, gamma));
  } else {
    CircleDesignOptions coarse = options;
    coarse.relative_tolerance = 0.05;
    const Analysis a = analyse(s, best, coarse, 0.0);
    lo = 0.0;
    double probe = a.feasible ? std::max(a.search.alpha_feasible, 1e-12) : 0.0;
    double hi = std::numeric_limits<double>::infinity();
    // Grow the shift while the Riccati design still succeeds, then bisect coarsely (10 %).
    for (int k = 0; probe > 0.0 && k < 8; ++k) {
      Matrix g = gain_at(probe);
      if (g.size() == 0) {
        hi = probe;
        break;
      }
      best = std::move(g);
      lo = probe;
      probe *= 2.0;
    }
    while (std::isfinite(hi) && hi - lo > 0.1 * hi) {
      const double mid = 0.5 * (lo + hi);
      Matrix g = gain_at(mid);
      if (g.size() == 0) {
        hi = mid;
      } else {
        best = std::move(g);
        lo = mid;
      }
    }
  }
  const double synthesis_s = seconds_since(t0);
  CircleObserverDesign out = certify(plant, s, best, options, lo);
  out.synthesis_alpha = lo * s.balancing.omega;
  out.gain_weight_used = gamma;
  out.synthesis_riccati_solves = solves;
  out.synthesis_time_s = synthesis_s;
  out.design.solve_time_s = seconds_since(t0);
  return out;
}

}  // namespace hysim
