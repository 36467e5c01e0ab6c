#pragma once
// LMI design and verification of observers for Lur'e systems with monotone set-valued maps
// (Theorem II.2 and LMI (14) of Doris et al. 2008, after Heemels, Juloski and Brogliato 2005):
//
//   xhat' in (A - L C) xhat - G rho((H - K C) xhat + K y) + L y + B u,
//
// certified by (14): P = P^T > 0, (A - L C)^T P + P (A - L C) + nu I <= 0 with nu > 0, and the
// equality G^T P = H - K C, linear in P, K and W = P L.
// A map rho whose graph has slopes down to s < 0 is not monotone; with a loop-transformation
// slope m <= s the design uses A_tilde = A - m G H and the monotone map rho(v) - m v.
//
//   const auto rotor = models::paper_rotor();
//   // m from the friction law (18) itself: its steepest descent is -0.0208614, so the paper's
//   // m = -0.02 leaves rho(v) - m v non-monotone and the design would end not_monotone.
//   const LureDesignOptions options = LureDesignOptions::for_inclusion(rotor.inclusion());
//   options.loop_slope;     // m = -0.020862 (a hair steeper than the law's steepest descent)
//   options.map_min_slope;  // -0.0208614, the law's steepest descent
//   LureObserverDesign d = design_lure_observer(rotor.system(), options);
//   LureObserverDesign v = verify_lure_gains(rotor.system(), rotor.paper_L, rotor.paper_K, options);
//
// Numerics as for the PWL design (balanced coordinates, exact congruence, re-check in the original
// coordinates). Here the equality fixes the scale of P, so the normalisation is a conditioning
// bound rho I <= P_s <= kappa rho I with rho free. The equality is eliminated exactly (null-space
// parameterisation inside hysim::sdp), and its residual is re-checked.
#include <optional>
#include <string>

#include "hysim/core/lure_inclusion.hpp"
#include "hysim/core/types.hpp"
#include "hysim/observers/observer_design.hpp"
#include "hysim/solvers/sdp.hpp"

namespace hysim {

/// What design_lure_observer and verify_lure_gains solve for, and how: objective, loop transformation, normalisation, solver.
struct LureDesignOptions {
  /// What the synthesis optimises (max_mu maximises nu of (14)); ignored by verify_lure_gains, which always maximises nu.
  DesignObjective objective = DesignObjective::max_decay;
  /// nu of (14) for min_gain and feasibility (original coordinates). 0 for min_gain: half of the
  /// largest nu a max_mu solve finds.
  double nu = 0.0;
  /// m: the design uses A_tilde = A - m G H (0: no loop transformation).
  double loop_slope = 0.0;
  /// The smallest slope of the map's graph, if known; must be >= loop_slope (monotonicity of the
  /// transformed map), else the design ends with DesignStatus::not_monotone.
  std::optional<double> map_min_slope = std::nullopt;
  /// kappa in rho I <= P_s <= kappa rho I (balanced coordinates). Maximising nu pushes P towards
  /// this bound (nu grows with P's scale), so it also keeps alpha, the decay rate, from collapsing.
  double conditioning_bound = 100.0;
  /// Bound on ||P_s L_s|| (balanced, P_s normalised so that the equality is O(1)) for max_decay, max_mu
  /// and feasibility.
  double gain_bound = 100.0;
  bool balance = true;  ///< false: solve in the original coordinates (for comparison only)
  double check_tolerance = 1e-9;  ///< relative, for the LMI block and the equality residual
  SdpOptions sdp = {};  ///< CSDP's options for every SDP solve of the design (tolerances, iteration limit, ...)

  /// Options for an observer of `plant`: the loop transformation that makes its map monotone
  /// (loop_transform; for several components the most negative of their m, which makes each
  /// rho_i(v) - m v monotone) and the map's steepest slope. The one place where a design's loop
  /// slope comes from the map, so a design and its verification never disagree about m.
  static LureDesignOptions for_inclusion(const LureInclusion& plant);

  /// Empty string when valid, otherwise every problem, one per line.
  std::string validate() const;
};

/// The re-checked certificate (P, Q, nu) of the passivity LMI (14), evaluated from the original matrices.
struct LureCertificate {
  Matrix P;                       ///< original coordinates
  double nu = 0.0;                ///< min(solver's nu, lambda_min(Q))
  Matrix Q;                       ///< -((A_tilde - L C)^T P + P (A_tilde - L C))
  double lambda_min_P = 0.0;      ///< smallest eigenvalue of P; > 0 is required (P = P^T > 0 of (14))
  double lambda_max_P = 0.0;      ///< largest eigenvalue of P, the numerator of the bound's prefactor
  double lambda_min_Q = 0.0;      ///< smallest eigenvalue of Q: the largest nu (14) allows with this P, L
  double max_eig_lmi = 0.0;       ///< of (A_tilde - L C)^T P + P (A_tilde - L C) + nu I
  double lmi_scale = 0.0;         ///< its largest |entry|
  double equality_residual = 0.0; ///< ||G^T P - (H - K C)||_max / max(1, ||H - K C||_max)
  double closed_loop_abscissa = 0.0;  ///< max Re eig(A_tilde - L C)
  /// Largest alpha with Q >= alpha P, so V = e'Pe/2 has Vdot <= -alpha V; >= lambda_min(Q)/lambda_max(P).
  double alpha = 0.0;
  /// The rate printed in (12), lambda_min(Q)/lambda_min(P): only valid when P is a multiple of I.
  double paper_eq12_rate = 0.0;
  bool passed = false;            ///< P > 0, nu > 0, the LMI block <= 0 and the equality residual within the tolerance
  std::string failure;            ///< why the re-check failed (empty if passed)
};

/// The outcome of design_lure_observer or verify_lure_gains: status, gains L and K, certificate and the bound it gives.
struct LureObserverDesign {
  DesignStatus status = DesignStatus::not_run;  ///< how the design ended; the gains are usable only if certified
  /// The outcome in words: the certified nu and alpha, or why the design failed.
  std::string message = "design_lure_observer was never called";
  DesignObjective objective = DesignObjective::max_decay;  ///< the objective that was pursued (max_mu for a verification)
  bool verification = false;    ///< true: L and K were given, only P and nu were sought
  Matrix L;                     ///< n x p (empty unless certified or given)
  Matrix K;                     ///< l x p
  Matrix A_tilde;               ///< A - m G H, the matrix the LMIs were built from
  double loop_slope = 0.0;      ///< m
  LureCertificate certificate;  ///< the re-check of the returned point (left default when the SDP itself failed)
  ExponentialBound bound;       ///< from (12), with the rate corrected to alpha
  double gain_norm_L = 0.0;     ///< ||L||_2, spectral norm (0 when the SDP failed or no gains are returned)
  double gain_norm_K = 0.0;     ///< ||K||_2, spectral norm (0 when the SDP failed or no gains are returned)
  SdpSummary solver;            ///< the SDP solve the returned design came from (the last certified one of a bisection)
  Vector state_scaling;         ///< diag(T) of the balanced coordinates
  double time_scaling = 1.0;    ///< omega
  double solve_time_s = 0.0;    ///< all SDP solves of this design

  /// True when status is certified.
  bool ok() const { return status == DesignStatus::certified; }
  /// One line: status, synthesis or verification, message, nu, alpha, lambda_min(P), |L|, |K|, equality residual, SDP status and time.
  std::string brief_report() const;
};

/// Synthesises L, K (and P, nu). Throws ModelError for a malformed system, ArgumentError for
/// invalid options; every other outcome is a status.
LureObserverDesign design_lure_observer(const LureSystem& system, const LureDesignOptions& options = {});

/// With L and K fixed: the P that gives the largest nu (objective ignored).
LureObserverDesign verify_lure_gains(const LureSystem& system, const Matrix& L, const Matrix& K,
                                     const LureDesignOptions& options = {});

/// With L and K fixed: the largest alpha (nu I replaced by alpha P) for which a P exists, by
/// bisection over SDP feasibility problems; the SDP counterpart of certify_lure_gains()
/// (lure_riccati_certificate.hpp). Throws as verify_lure_gains.
LureObserverDesign verify_lure_gains_rate(const LureSystem& system, const Matrix& L, const Matrix& K,
                                          const LureDesignOptions& options = {});
/// The independent re-check of (14) from the system's matrices (A_tilde = A - m G H).
LureCertificate check_lure_certificate(const LureSystem& system, double loop_slope, const Matrix& L, const Matrix& K,
                                       const Matrix& P, double nu, double tolerance = 1e-9);

/// The error bound (12) gives with this certificate (rate alpha instead of the printed one).
ExponentialBound lure_error_bound(const LureCertificate& certificate);

}  // namespace hysim
