// Synthesis and verification of PWL observer gains: LMIs (4a)-(4b) and their N-mode form, built
// in balanced coordinates, solved with hysim::sdp, mapped back and re-checked.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "balancing.hpp"
#include "lmi_blocks.hpp"
#include "design_objectives.hpp"
#include "hysim/core/errors.hpp"
#include "hysim/core/lmi/eigen_checks.hpp"
#include "hysim/core/lmi/lmi_problem.hpp"
#include "hysim/observers/pwl_observer_design.hpp"
#include "pwl_pairs.hpp"

namespace hysim {
namespace {

using lmi::AffineMatrix;

using design_detail::constant;
using design_detail::eye;

// What the SDP is asked: which objective, and which quantities are decision variables.
struct PwlFormulation {
  DesignObjective objective = DesignObjective::max_mu;
  std::optional<std::vector<Matrix>> fixed_gains_balanced;  // verification: L_s,j given
  double mu = 0.0;                                          // used when mu is not a variable
  bool mu_is_variable = true;
  std::optional<double> alpha_balanced;                     // max_decay: the alpha tried, in balanced time
  // feasibility and max_decay maximise a margin t (the LMIs hold with t I to spare), capped at 1.
  bool rate_verification = false;                           // gains given, alpha bisected (verify_pwl_gains_rate)
  bool uses_margin() const {
    return rate_verification ||
           ((objective == DesignObjective::feasibility || objective == DesignObjective::max_decay) && !fixed_gains_balanced);
  }
};

struct PwlSdp {
  lmi::LmiProblem lmi;
  AffineMatrix P;
  std::vector<AffineMatrix> Y;       // P_s L_s,j
  std::vector<AffineMatrix> lambda;  // balanced multipliers, one per ordered pair
  AffineMatrix mu;                   // variable or constant 1x1
  AffineMatrix margin;               // feasibility margin t (constant 0 otherwise)
  AffineMatrix gamma;                // gain bound (variable for min_gain)
};

struct BalancedPwl {
  design_detail::Balancing balancing;
  std::vector<Matrix> A;
  Matrix C;
  Matrix W;                    // T^T T / omega
  std::vector<design_detail::OrderedPair> pairs;  // H normalised, in balanced coordinates
  std::vector<double> H_norm;  // |T^T H| per pair
  std::vector<std::string> names;  // "(4a)", ... per pair
};

BalancedPwl balance_problem(const PwlSystem& problem, bool enabled) {
  BalancedPwl b;
  b.balancing = design_detail::balance(problem.A, problem.C, enabled);
  for (const Matrix& A : problem.A) b.A.push_back(b.balancing.system(A));
  b.C = b.balancing.output(problem.C);
  b.W = b.balancing.identity_weight();
  b.pairs = design_detail::ordered_pairs(problem);
  for (const auto& pair : b.pairs) b.names.push_back(design_detail::pair_name(problem, pair));
  for (auto& pair : b.pairs) {
    const Vector TtH = b.balancing.T() * pair.H;  // T is diagonal, so T^T H = T H
    b.H_norm.push_back(TtH.norm());
    pair.H = TtH / TtH.norm();
  }
  return b;
}

PwlSdp build_sdp(const BalancedPwl& b, const PwlFormulation& f, const PwlDesignOptions& options) {
  PwlSdp s;
  const int n = static_cast<int>(b.C.cols());
  const int p = static_cast<int>(b.C.rows());
  const int modes = static_cast<int>(b.A.size());
  s.P = s.lmi.symmetric("P", n);
  s.lmi.require_psd("P >= I", s.P - eye(n));
  s.lmi.require_psd("P <= kappa I", AffineMatrix(Matrix(options.conditioning_bound * eye(n))) - s.P);
  for (int j = 0; j < modes; ++j) {
    if (f.fixed_gains_balanced)
      s.Y.push_back(s.P * (*f.fixed_gains_balanced)[j]);
    else
      s.Y.push_back(s.lmi.matrix(fmt::format("Y{}", j + 1), n, p));
  }
  s.mu = f.mu_is_variable ? s.lmi.scalar("mu") : constant(f.mu);
  s.margin = f.uses_margin() ? s.lmi.scalar("t") : constant(0.0);
  if (!s.margin.is_constant()) s.lmi.require_psd("t <= 1", constant(1.0) - s.margin);

  for (std::size_t k = 0; k < b.pairs.size(); ++k) {
    const auto& pair = b.pairs[k];
    s.lambda.push_back(s.lmi.scalar(fmt::format("lambda{}", k + 1)));
    s.lmi.require_psd(fmt::format("lambda{} >= 0", k + 1), s.lambda.back());
    const Matrix& Ab = b.A[pair.estimate_mode];
    const Matrix dA = b.A[pair.plant_mode] - Ab;
    const Vector d = dA * pair.H;  // |H_s| = 1
    const AffineMatrix& Y = s.Y[pair.estimate_mode];
    const AffineMatrix lyapunov = Ab.transpose() * s.P + s.P * Ab - b.C.transpose() * Y.transpose() - Y * b.C;
    // alpha P of the original coordinates is (alpha / omega) P_s here, i.e. alpha_balanced P_s.
    const AffineMatrix M = f.alpha_balanced ? lyapunov + *f.alpha_balanced * s.P : lyapunov + s.mu * b.W;
    const AffineMatrix cross = s.P * Matrix(d) + 0.5 * (s.lambda.back() * Matrix(pair.H));
    const AffineMatrix reduced = AffineMatrix::blocks({{M, cross}, {cross.transpose(), -s.lambda.back()}});
    AffineMatrix negated = -reduced;
    if (!s.margin.is_constant()) negated -= s.margin * eye(n + 1);
    s.lmi.require_psd(b.names[k], negated);
  }
  // Modes with no boundary still need A_j - L_j C to decrease V.
  for (int j = 0; j < modes; ++j) {
    bool covered = false;
    for (const auto& pair : b.pairs) covered = covered || pair.estimate_mode == j;
    if (covered) continue;
    const AffineMatrix lyapunov = b.A[j].transpose() * s.P + s.P * b.A[j] - b.C.transpose() * s.Y[j].transpose() - s.Y[j] * b.C;
    s.lmi.require_psd(fmt::format("mode {} alone", j + 1),
                      -(f.alpha_balanced ? lyapunov + *f.alpha_balanced * s.P : lyapunov + s.mu * b.W) - s.margin * eye(n));
  }
  if (!f.fixed_gains_balanced) {
    s.gamma = f.objective == DesignObjective::min_gain ? s.lmi.scalar("gamma") : constant(options.gain_bound);
    for (int j = 0; j < modes; ++j)
      s.lmi.require_psd(fmt::format("|Y{}| <= gamma", j + 1),
                        AffineMatrix::blocks({{s.gamma * eye(p), s.Y[j].transpose()}, {s.Y[j], s.gamma * eye(n)}}));
  }
  if (f.rate_verification)
    s.lmi.maximize(s.margin);
  else if (f.fixed_gains_balanced || f.objective == DesignObjective::max_mu)
    s.lmi.maximize(s.mu);
  else if (f.objective == DesignObjective::min_gain)
    s.lmi.minimize(s.gamma);
  else
    s.lmi.maximize(s.margin);
  return s;
}

std::vector<double> norms(const std::vector<Matrix>& gains) {
  std::vector<double> out;
  for (const Matrix& L : gains) out.push_back(lmi::spectral_norm(L));
  return out;
}

// One SDP solve and everything after it: mapping back, re-check, status.
PwlObserverDesign solve_once(const PwlSystem& problem, const BalancedPwl& b, const PwlFormulation& f,
                             const PwlDesignOptions& options, const std::vector<Matrix>* given_gains) {
  PwlObserverDesign design;
  design.objective = f.objective;
  design.verification = given_gains != nullptr;
  design.state_scaling = b.balancing.t;
  design.time_scaling = b.balancing.omega;
  PwlSdp sdp = build_sdp(b, f, options);
  const SdpSolution solution = solve_sdp(sdp.lmi, options.sdp);
  design.solver = solution.summary;
  design.solve_time_s = solution.summary.solve_time_s;
  if (!solution.summary.usable()) {
    design.status = solution.summary.status == SdpStatus::infeasible ? DesignStatus::infeasible : DesignStatus::solver_failed;
    design.message = fmt::format("SDP {}: {}", to_string(solution.summary.status), solution.summary.message);
    if (given_gains) design.L = *given_gains;
    return design;
  }
  const Vector& y = solution.y;
  const Matrix P_s = sdp.P.evaluate(y);
  const double mu = sdp.mu.evaluate(y)(0, 0);
  std::vector<Matrix> gains;
  if (given_gains) {
    gains = *given_gains;
  } else {
    const Eigen::LLT<Matrix> llt(0.5 * (P_s + P_s.transpose()));
    for (const AffineMatrix& Y : sdp.Y) gains.push_back(b.balancing.gain_from_balanced(llt.solve(Y.evaluate(y))));
  }
  std::vector<double> lambdas;
  for (std::size_t k = 0; k < sdp.lambda.size(); ++k)
    lambdas.push_back(sdp.lambda[k].evaluate(y)(0, 0) * b.balancing.omega / (b.H_norm[k] * b.H_norm[k]));
  const Matrix P = b.balancing.lyapunov_from_balanced(P_s);
  design.L = gains;
  design.gain_norms = norms(gains);
  // The mu the certificate is checked with: the solver's when mu was optimised, the requested one
  // for min_gain, and whatever the point supports for feasibility (its margin makes it positive).
  const double mu_claimed = f.uses_margin() ? std::numeric_limits<double>::infinity() : mu;
  design.certificate = check_pwl_certificate(problem, gains, P, lambdas, mu_claimed, options.check_tolerance);
  design.bound = pwl_error_bound(design.certificate);
  const double margin = sdp.margin.evaluate(y)(0, 0);

  const bool positive = f.uses_margin() ? margin > 0.0 : design.certificate.mu > 0.0;
  if (!positive) {
    design.status = DesignStatus::infeasible;
    // The re-checked mu is the margin of the P the solver returns; where mu is the objective, the
    // solver's optimum (its objective minimises -mu) is the best margin, which that P misses by the
    // solver's tolerance (1.3 % for the paper's beam gains): both are stated, to three digits (the
    // beam's blocks, 2e6 against mu ~ 2e-4, leave the re-checked mu no more).
    const bool mu_is_objective = f.mu_is_variable && (f.fixed_gains_balanced || f.objective == DesignObjective::max_mu);
    const std::string optimum =
        mu_is_objective ? fmt::format("best margin: the SDP's optimum is mu = {:.3g}; ", -solution.summary.dual_objective) : "";
    design.message = f.uses_margin()
                         ? fmt::format("no strictly feasible point: the best margin is {:.6g} <= 0", margin)
                         : fmt::format("the LMIs hold only with mu = {:.3g} <= 0 at the solver's P ({}P normalised by I <= T'PT <= {:g} I)",
                                       design.certificate.mu, optimum, options.conditioning_bound);
    if (!given_gains) {
      design.L.clear();
      design.gain_norms.clear();
    }
    return design;
  }
  if (!design.certificate.passed) {
    design.status = DesignStatus::certificate_rejected;
    design.message = "the solver's point fails the re-check in original coordinates: " + design.certificate.failure;
    if (!given_gains) {
      design.L.clear();
      design.gain_norms.clear();
    }
    return design;
  }
  design.status = DesignStatus::certified;
  design.message = fmt::format("certified: mu = {:.6g}, alpha = {:.6g} 1/s, max |L_j| = {:.4g}", design.certificate.mu,
                               design.certificate.alpha, *std::max_element(design.gain_norms.begin(), design.gain_norms.end()));
  return design;
}

PwlObserverDesign detectability_failure(const BalancedPwl& b, const PwlDesignOptions& options, std::string* note) {
  PwlObserverDesign design;
  design.objective = options.objective;
  const std::string bad = design_detail::undetectable_mode(b.A, b.C, b.balancing.omega, note);
  if (!bad.empty()) {
    design.status = DesignStatus::not_detectable;
    design.message = bad;
  }
  return design;
}

// Largest alpha by bisection: each step is a feasibility problem with margin; alpha is feasible
// when the margin is positive and the point passes the re-check. Solver failures count as "not
// feasible" (conservative); the result is the last certified design.
PwlObserverDesign maximize_rate(const PwlSystem& problem, const BalancedPwl& b, const PwlDesignOptions& options) {
  PwlFormulation f;
  f.objective = DesignObjective::max_decay;
  f.mu_is_variable = false;
  return detail::maximise_decay_by_bisection<PwlObserverDesign>(
      [&](double alpha_s) {
        f.alpha_balanced = alpha_s;
        return solve_once(problem, b, f, options, nullptr);
      },
      b.balancing.omega);
}

}  // namespace

std::string PwlDesignOptions::validate() const {
  std::string problems;
  auto note = [&](const std::string& line) { problems += (problems.empty() ? "" : "\n") + line; };
  if (!(mu >= 0.0) || !std::isfinite(mu)) note(fmt::format("PwlDesignOptions: mu = {} must be finite and >= 0", mu));
  if (!(conditioning_bound > 1.0) || !std::isfinite(conditioning_bound))
    note(fmt::format("PwlDesignOptions: conditioning_bound = {} must be finite and > 1", conditioning_bound));
  if (!(gain_bound > 0.0) || !std::isfinite(gain_bound)) note(fmt::format("PwlDesignOptions: gain_bound = {} must be finite and > 0", gain_bound));
  if (!(check_tolerance > 0.0) || check_tolerance > 1e-3)
    note(fmt::format("PwlDesignOptions: check_tolerance = {} must be in (0, 1e-3]", check_tolerance));
  if (const std::string sdp_problems = sdp.validate(); !sdp_problems.empty()) note(sdp_problems);
  return problems;
}

std::string PwlObserverDesign::brief_report() const {
  std::string gains;
  for (std::size_t j = 0; j < gain_norms.size(); ++j) gains += fmt::format("{}|L{}| = {:.4g}", j ? ", " : "", j + 1, gain_norms[j]);
  return fmt::format("PWL observer {} ({}{}): {}; mu = {:.6g}, alpha = {:.6g} 1/s, lambda_min(P) = {:.4g}, {}; SDP {} in {:.3f} s",
                     to_string(status), verification ? "verification of given gains" : "synthesis, ",
                     verification ? "" : to_string(objective), message, certificate.mu, certificate.alpha, certificate.lambda_min_P,
                     gains.empty() ? "no gains" : gains, to_string(solver.status), solve_time_s);
}

PwlObserverDesign design_pwl_observer(const PwlSystem& problem, const PwlDesignOptions& options) {
  problem.validate();
  if (const std::string bad = options.validate(); !bad.empty()) throw ArgumentError(bad);
  const BalancedPwl b = balance_problem(problem, options.balance);
  std::string note;
  if (PwlObserverDesign failed = detectability_failure(b, options, &note); failed.status != DesignStatus::not_run) return failed;

  if (options.objective == DesignObjective::max_decay) {
    PwlObserverDesign design = maximize_rate(problem, b, options);
    if (!note.empty()) design.message += " (note: " + note + ")";
    return design;
  }
  PwlObserverDesign design = detail::solve_for_rate_objective<PwlObserverDesign>(
      options.objective, options.mu, "mu", [&] { return solve_once(problem, b, PwlFormulation{}, options, nullptr); },
      [&](double mu) {
        PwlFormulation f;
        f.objective = options.objective;
        f.mu_is_variable = false;
        f.mu = mu;
        return solve_once(problem, b, f, options, nullptr);
      },
      [](const PwlObserverDesign& d) { return d.certificate.mu; });
  if (!note.empty()) design.message += " (note: " + note + ")";
  return design;
}

PwlObserverDesign verify_pwl_gains(const PwlSystem& problem, const std::vector<Matrix>& gains, const PwlDesignOptions& options) {
  problem.validate();
  if (const std::string bad = options.validate(); !bad.empty()) throw ArgumentError(bad);
  if (gains.size() != problem.A.size())
    throw ArgumentError(fmt::format("verify_pwl_gains: {} gains for {} modes", gains.size(), problem.A.size()));
  for (std::size_t j = 0; j < gains.size(); ++j)
    if (gains[j].rows() != problem.state_dim() || gains[j].cols() != problem.output_dim() || !gains[j].allFinite())
      throw ArgumentError(fmt::format("verify_pwl_gains: L{} is {}x{}, expected finite {}x{}", j + 1, gains[j].rows(), gains[j].cols(),
                                      problem.state_dim(), problem.output_dim()));
  const BalancedPwl b = balance_problem(problem, options.balance);
  PwlFormulation f;
  f.objective = DesignObjective::max_mu;
  std::vector<Matrix> balanced;
  for (const Matrix& L : gains) balanced.push_back(b.balancing.gain_to_balanced(L));
  f.fixed_gains_balanced = balanced;
  return solve_once(problem, b, f, options, &gains);
}

PwlObserverDesign verify_pwl_gains_rate(const PwlSystem& problem, const std::vector<Matrix>& gains, const PwlDesignOptions& options) {
  problem.validate();
  if (const std::string bad = options.validate(); !bad.empty()) throw ArgumentError(bad);
  if (gains.size() != problem.A.size())
    throw ArgumentError(fmt::format("verify_pwl_gains_rate: {} gains for {} modes", gains.size(), problem.A.size()));
  for (std::size_t j = 0; j < gains.size(); ++j)
    if (gains[j].rows() != problem.state_dim() || gains[j].cols() != problem.output_dim() || !gains[j].allFinite())
      throw ArgumentError(fmt::format("verify_pwl_gains_rate: L{} is {}x{}, expected finite {}x{}", j + 1, gains[j].rows(),
                                      gains[j].cols(), problem.state_dim(), problem.output_dim()));
  const BalancedPwl b = balance_problem(problem, options.balance);
  PwlFormulation f;
  f.objective = DesignObjective::max_decay;
  f.mu_is_variable = false;
  f.rate_verification = true;
  std::vector<Matrix> balanced;
  for (const Matrix& L : gains) balanced.push_back(b.balancing.gain_to_balanced(L));
  f.fixed_gains_balanced = balanced;
  PwlObserverDesign design = detail::maximise_decay_by_bisection<PwlObserverDesign>(
      [&](double alpha_s) {
        f.alpha_balanced = alpha_s;
        return solve_once(problem, b, f, options, &gains);
      },
      b.balancing.omega);
  design.verification = true;
  return design;
}

PwlCertificate check_pwl_certificate(const PwlSystem& problem, const PwlObserverDesign& design, double tolerance) {
  if (design.L.empty())
    throw ArgumentError(fmt::format("check_pwl_certificate: the design has no gains to check (status {}: {})",
                                    to_string(design.status), design.message));
  std::vector<double> lambdas;
  for (const PwlLmiCheck& lmi : design.certificate.lmis) lambdas.push_back(lmi.lambda);
  return check_pwl_certificate(problem, design.L, design.certificate.P, lambdas, design.certificate.mu, tolerance);
}

}  // namespace hysim
