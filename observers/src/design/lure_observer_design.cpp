// Synthesis and verification of Lur'e observer gains: LMI (14) with its equality constraint,
// built in balanced coordinates, solved with hysim::sdp, mapped back and re-checked.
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
#include "hysim/core/set_valued/loop_transformation.hpp"
#include "hysim/observers/lure_observer_design.hpp"

namespace hysim {
namespace {

using lmi::AffineMatrix;

using design_detail::constant;
using design_detail::eye;

// The LMI data in balanced coordinates. With P_s = T^T P T and the equality rescaled by
// c_eq = |G_s| / |H_s| (so that the solver's Pbar = c_eq P_s is O(1)):
//   (14) / omega:  (At_s - L_s C_s)^T Pbar + Pbar (At_s - L_s C_s) + c_eq nu W <= 0,  W = T^T T / omega
//   equality:      G_s^T Pbar = c_eq H_s - Kbar C_s,  G_s = T^-1 G, H_s = H T, Kbar = c_eq s_C K.
struct BalancedLure {
  design_detail::Balancing balancing;
  Matrix A_tilde;  // original coordinates
  Matrix A, C, G, H, W;
  double c_eq = 1.0;
};

BalancedLure balance_system(const LureSystem& system, double loop_slope, bool enabled) {
  BalancedLure b;
  b.A_tilde = system.A - loop_slope * system.G * system.H;
  b.balancing = design_detail::balance({b.A_tilde}, system.C, enabled);
  b.A = b.balancing.system(b.A_tilde);
  b.C = b.balancing.output(system.C);
  b.G = b.balancing.T_inverse() * system.G;
  b.H = system.H * b.balancing.T();
  b.W = b.balancing.identity_weight();
  const double h = b.H.cwiseAbs().maxCoeff();
  b.c_eq = h > 0.0 ? b.G.cwiseAbs().maxCoeff() / h : 1.0;
  return b;
}

struct LureFormulation {
  DesignObjective objective = DesignObjective::max_mu;
  bool nu_is_variable = true;
  double nu = 0.0;
  std::optional<Matrix> fixed_L_balanced;  // verification
  std::optional<Matrix> fixed_Kbar;
  std::optional<double> alpha_balanced;    // max_decay: the alpha tried, in balanced time
  bool rate_verification = false;          // gains given, alpha bisected (verify_lure_gains_rate)
  bool uses_margin() const {
    return rate_verification ||
           ((objective == DesignObjective::feasibility || objective == DesignObjective::max_decay) && !fixed_L_balanced);
  }
};

struct LureSdp {
  lmi::LmiProblem lmi;
  AffineMatrix P, Y, K, nu_bar, margin, gamma;
};

LureSdp build_sdp(const BalancedLure& b, const LureFormulation& f, const LureDesignOptions& options) {
  LureSdp s;
  const int n = static_cast<int>(b.A.rows()), p = static_cast<int>(b.C.rows()), l = static_cast<int>(b.G.cols());
  s.P = s.lmi.symmetric("P", n);
  const AffineMatrix rho = s.lmi.scalar("rho");
  // Conditioning, not scale: the equality already fixes the scale of P.
  s.lmi.require_psd("P >= rho I", s.P - rho * eye(n));
  s.lmi.require_psd("P <= kappa rho I", options.conditioning_bound * (rho * eye(n)) - s.P);
  s.Y = f.fixed_L_balanced ? s.P * *f.fixed_L_balanced : s.lmi.matrix("Y", n, p);
  s.K = f.fixed_Kbar ? AffineMatrix(*f.fixed_Kbar) : s.lmi.matrix("K", l, p);
  s.nu_bar = f.nu_is_variable ? s.lmi.scalar("nu") : constant(b.c_eq * f.nu);
  const bool with_margin = f.uses_margin();
  s.margin = with_margin ? s.lmi.scalar("t") : constant(0.0);
  if (with_margin) s.lmi.require_psd("t <= 1", constant(1.0) - s.margin);
  const AffineMatrix lyapunov = b.A.transpose() * s.P + s.P * b.A - b.C.transpose() * s.Y.transpose() - s.Y * b.C;
  // alpha P of the original coordinates is (alpha / omega) Pbar here (homogeneous in Pbar).
  AffineMatrix negated = f.alpha_balanced ? -(lyapunov + *f.alpha_balanced * s.P) : -(lyapunov + s.nu_bar * b.W);
  if (with_margin) negated -= s.margin * eye(n);
  s.lmi.require_psd("(14)", negated);
  s.lmi.require_zero("G'P = H - KC", b.G.transpose() * s.P - AffineMatrix(Matrix(b.c_eq * b.H)) + s.K * b.C);
  if (!f.fixed_L_balanced) {
    s.gamma = f.objective == DesignObjective::min_gain ? s.lmi.scalar("gamma") : constant(options.gain_bound);
    s.lmi.require_psd("|Y| <= gamma", AffineMatrix::blocks({{s.gamma * eye(p), s.Y.transpose()}, {s.Y, s.gamma * eye(n)}}));
  }
  if (f.rate_verification)
    s.lmi.maximize(s.margin);
  else if (f.fixed_L_balanced || f.objective == DesignObjective::max_mu)
    s.lmi.maximize(s.nu_bar);
  else if (f.objective == DesignObjective::min_gain)
    s.lmi.minimize(s.gamma);
  else
    s.lmi.maximize(s.margin);
  return s;
}

LureObserverDesign solve_once(const LureSystem& system, const BalancedLure& b, const LureFormulation& f, const LureDesignOptions& options,
                              const Matrix* given_L, const Matrix* given_K) {
  LureObserverDesign design;
  design.objective = f.objective;
  design.verification = given_L != nullptr;
  design.A_tilde = b.A_tilde;
  design.loop_slope = options.loop_slope;
  design.state_scaling = b.balancing.t;
  design.time_scaling = b.balancing.omega;
  LureSdp sdp = build_sdp(b, f, options);
  const SdpSolution solution = solve_sdp(sdp.lmi, options.sdp);
  design.solver = solution.summary;
  design.solve_time_s = solution.summary.solve_time_s;
  if (given_L) {
    design.L = *given_L;
    design.K = *given_K;
  }
  if (!solution.summary.usable()) {
    design.status = solution.summary.status == SdpStatus::infeasible ? DesignStatus::infeasible : DesignStatus::solver_failed;
    design.message = fmt::format("SDP {}: {}", to_string(solution.summary.status), solution.summary.message);
    return design;
  }
  const Vector& y = solution.y;
  const Matrix P_bar = sdp.P.evaluate(y);
  const Matrix P = b.balancing.lyapunov_from_balanced(P_bar / b.c_eq);
  Matrix L = given_L ? *given_L : Matrix();
  Matrix K = given_K ? *given_K : Matrix();
  if (!given_L) {
    const Eigen::LLT<Matrix> llt(0.5 * (P_bar + P_bar.transpose()));
    L = b.balancing.gain_from_balanced(llt.solve(sdp.Y.evaluate(y)));
    K = sdp.K.evaluate(y) / (b.c_eq * b.balancing.output_scale);
  }
  const double nu = sdp.nu_bar.evaluate(y)(0, 0) / b.c_eq;
  const double nu_claimed = f.uses_margin() ? std::numeric_limits<double>::infinity() : nu;
  design.L = L;
  design.K = K;
  design.gain_norm_L = lmi::spectral_norm(L);
  design.gain_norm_K = lmi::spectral_norm(K);
  design.certificate = check_lure_certificate(system, options.loop_slope, L, K, P, nu_claimed, options.check_tolerance);
  design.bound = lure_error_bound(design.certificate);
  const double margin = sdp.margin.evaluate(y)(0, 0);
  const bool positive = f.uses_margin() ? margin > 0.0 : design.certificate.nu > 0.0;
  auto drop_gains = [&] {
    if (!given_L) {
      design.L = Matrix();
      design.K = Matrix();
      design.gain_norm_L = design.gain_norm_K = 0.0;
    }
  };
  if (!positive) {
    design.status = DesignStatus::infeasible;
    design.message = f.uses_margin()
                         ? fmt::format("no strictly feasible point: the best margin is {:.6g} <= 0", margin)
                         : fmt::format("(14) holds only with nu = {:.6g} <= 0 (best margin, cond(T'PT) <= {:g})", design.certificate.nu,
                                       options.conditioning_bound);
    drop_gains();
    return design;
  }
  if (!design.certificate.passed) {
    design.status = DesignStatus::certificate_rejected;
    design.message = "the solver's point fails the re-check in original coordinates: " + design.certificate.failure;
    drop_gains();
    return design;
  }
  design.status = DesignStatus::certified;
  design.message = fmt::format("certified: nu = {:.6g}, alpha = {:.6g} 1/s, |L| = {:.4g}, |K| = {:.4g}", design.certificate.nu,
                               design.certificate.alpha, design.gain_norm_L, design.gain_norm_K);
  return design;
}

// Largest alpha by bisection, as in the PWL design.
LureObserverDesign maximize_rate(const LureSystem& system, const BalancedLure& b, const LureDesignOptions& options) {
  LureFormulation f;
  f.objective = DesignObjective::max_decay;
  f.nu_is_variable = false;
  return detail::maximise_decay_by_bisection<LureObserverDesign>(
      [&](double alpha_s) {
        f.alpha_balanced = alpha_s;
        return solve_once(system, b, f, options, nullptr, nullptr);
      },
      b.balancing.omega);
}

// The checks every design and verification starts with; a status other than not_run ends it.
LureObserverDesign precheck(const LureSystem& system, const BalancedLure& b, const LureDesignOptions& options, std::string* note) {
  LureObserverDesign design;
  design.objective = options.objective;
  design.A_tilde = b.A_tilde;
  design.loop_slope = options.loop_slope;
  if (options.map_min_slope && *options.map_min_slope < options.loop_slope) {
    design.status = DesignStatus::not_monotone;
    design.message = fmt::format(
        "the map's graph has slope {:g} < loop-transformation slope m = {:g}, so rho(v) - m v is not monotone and Theorem II.2 does "
        "not apply; use a loop transformation with m <= {:g} (A_tilde = A - m G H)",
        *options.map_min_slope, options.loop_slope, *options.map_min_slope);
    return design;
  }
  if (system.output_dim() < 1) {
    design.status = DesignStatus::not_detectable;
    design.message = "the system has no output (C is empty)";
    return design;
  }
  const std::string bad = design_detail::undetectable_mode({b.A}, b.C, b.balancing.omega, note);
  if (!bad.empty()) {
    design.status = DesignStatus::not_detectable;
    design.message = bad;
  }
  return design;
}

}  // namespace

LureDesignOptions LureDesignOptions::for_inclusion(const LureInclusion& plant) {
  const LoopTransformation loop = loop_transform(plant);
  LureDesignOptions options;
  options.loop_slope = loop.m.minCoeff();
  double steepest = std::numeric_limits<double>::infinity();
  for (const MonotonicityReport& component : loop.original) steepest = std::min(steepest, component.most_negative_slope);
  options.map_min_slope = steepest;
  return options;
}

std::string LureDesignOptions::validate() const {
  std::string problems;
  auto note = [&](const std::string& line) { problems += (problems.empty() ? "" : "\n") + line; };
  if (!(nu >= 0.0) || !std::isfinite(nu)) note(fmt::format("LureDesignOptions: nu = {} must be finite and >= 0", nu));
  if (!std::isfinite(loop_slope)) note("LureDesignOptions: loop_slope must be finite");
  if (map_min_slope && !std::isfinite(*map_min_slope)) note("LureDesignOptions: map_min_slope must be finite");
  if (!(conditioning_bound > 1.0) || !std::isfinite(conditioning_bound))
    note(fmt::format("LureDesignOptions: conditioning_bound = {} must be finite and > 1", conditioning_bound));
  if (!(gain_bound > 0.0) || !std::isfinite(gain_bound)) note(fmt::format("LureDesignOptions: gain_bound = {} must be finite and > 0", gain_bound));
  if (!(check_tolerance > 0.0) || check_tolerance > 1e-3)
    note(fmt::format("LureDesignOptions: check_tolerance = {} must be in (0, 1e-3]", check_tolerance));
  if (const std::string sdp_problems = sdp.validate(); !sdp_problems.empty()) note(sdp_problems);
  return problems;
}

std::string LureObserverDesign::brief_report() const {
  return fmt::format("Lur'e observer {} ({}{}): {}; nu = {:.6g}, alpha = {:.6g} 1/s, lambda_min(P) = {:.4g}, |L| = {:.4g}, |K| = {:.4g}, "
                     "equality residual {:.2g}; SDP {} in {:.3f} s",
                     to_string(status), verification ? "verification of given gains" : "synthesis, ", verification ? "" : to_string(objective),
                     message, certificate.nu, certificate.alpha, certificate.lambda_min_P, gain_norm_L, gain_norm_K,
                     certificate.equality_residual, to_string(solver.status), solve_time_s);
}

LureObserverDesign design_lure_observer(const LureSystem& system, const LureDesignOptions& options) {
  system.validate();
  if (const std::string bad = options.validate(); !bad.empty()) throw ArgumentError(bad);
  const BalancedLure b = balance_system(system, options.loop_slope, options.balance);
  std::string note;
  if (LureObserverDesign failed = precheck(system, b, options, &note); failed.status != DesignStatus::not_run) return failed;
  if (options.objective == DesignObjective::max_decay) {
    LureObserverDesign design = maximize_rate(system, b, options);
    if (!note.empty()) design.message += " (note: " + note + ")";
    return design;
  }
  LureObserverDesign design = detail::solve_for_rate_objective<LureObserverDesign>(
      options.objective, options.nu, "nu", [&] { return solve_once(system, b, LureFormulation{}, options, nullptr, nullptr); },
      [&](double nu) {
        LureFormulation f;
        f.objective = options.objective;
        f.nu_is_variable = false;
        f.nu = nu;
        return solve_once(system, b, f, options, nullptr, nullptr);
      },
      [](const LureObserverDesign& d) { return d.certificate.nu; });
  if (!note.empty()) design.message += " (note: " + note + ")";
  return design;
}

namespace {

// verify_lure_gains (largest nu) and verify_lure_gains_rate (largest alpha, by bisection).
LureObserverDesign verify_lure_gains_impl(const LureSystem& system, const Matrix& L, const Matrix& K, const LureDesignOptions& options,
                                          bool rate) {
  system.validate();
  if (const std::string bad = options.validate(); !bad.empty()) throw ArgumentError(bad);
  if (L.rows() != system.state_dim() || L.cols() != system.output_dim() || !L.allFinite())
    throw ArgumentError(fmt::format("verify_lure_gains: L is {}x{}, expected finite {}x{}", L.rows(), L.cols(), system.state_dim(),
                                    system.output_dim()));
  if (K.rows() != system.multiplier_dim() || K.cols() != system.output_dim() || !K.allFinite())
    throw ArgumentError(fmt::format("verify_lure_gains: K is {}x{}, expected finite {}x{}", K.rows(), K.cols(), system.multiplier_dim(),
                                    system.output_dim()));
  const BalancedLure b = balance_system(system, options.loop_slope, options.balance);
  std::string note;
  if (LureObserverDesign failed = precheck(system, b, options, &note); failed.status == DesignStatus::not_monotone) {
    failed.verification = true;
    failed.L = L;
    failed.K = K;
    return failed;
  }
  LureFormulation f;
  f.fixed_L_balanced = b.balancing.gain_to_balanced(L);
  f.fixed_Kbar = Matrix(b.c_eq * b.balancing.output_scale * K);
  if (!rate) return solve_once(system, b, f, options, &L, &K);
  f.objective = DesignObjective::max_decay;
  f.nu_is_variable = false;
  f.rate_verification = true;
  LureObserverDesign design = detail::maximise_decay_by_bisection<LureObserverDesign>(
      [&](double alpha_s) {
        f.alpha_balanced = alpha_s;
        return solve_once(system, b, f, options, &L, &K);
      },
      b.balancing.omega);
  design.verification = true;
  return design;
}

}  // namespace

LureObserverDesign verify_lure_gains(const LureSystem& system, const Matrix& L, const Matrix& K, const LureDesignOptions& options) {
  return verify_lure_gains_impl(system, L, K, options, false);
}

LureObserverDesign verify_lure_gains_rate(const LureSystem& system, const Matrix& L, const Matrix& K, const LureDesignOptions& options) {
  return verify_lure_gains_impl(system, L, K, options, true);
}



}  // namespace hysim
