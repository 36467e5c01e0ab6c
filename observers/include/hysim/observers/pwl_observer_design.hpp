#pragma once
// LMI design and verification of switched observers for continuous PWL systems (Theorem II.1 of
// Doris et al. 2008, after Juloski, Heemels and Weiland 2007):
//
//   xhat' = A_j xhat + B u + L_j (y - C xhat)   in the mode j of the *estimate*,
//
// certified by P = P^T > 0, lambda >= 0, mu > 0 with, for every ordered pair of modes (a, b) that
// share a boundary {H^T x = 0} (plant in a, estimate in b; A_a - A_b = d H^T by continuity):
//
//   [ (A_b - L_b C)^T P + P (A_b - L_b C) + mu I    P (A_a - A_b) + lambda/2 H H^T ]
//   [ (A_a - A_b)^T P + lambda/2 H H^T              -lambda H H^T                  ]  <= 0.
//
// For two modes these are (4a) (a = 1, b = 2) and (4b) (a = 2, b = 1). Together with V = e'Pe
// they give (5): Vdot <= -mu e'e.
//
//   const auto beam = models::paper_beam();
//   PwlDesignOptions options;                       // maximise alpha, I <= P_s <= 1e4 I, ...
//   const PwlSystem plant = PwlSystem::from(beam.system());   // the bimodal system (1)
//   PwlObserverDesign d = design_pwl_observer(plant, options);
//   PwlObserverDesign v = verify_pwl_gains(plant, {beam.paper_L1, beam.paper_L2});
//   fmt::print("{}\n{}\n", d.brief_report(), v.brief_report());
//
// Numerics. The LMIs are solved in balanced coordinates x = T x_s, t = tau / omega (T diagonal,
// from an Osborne-type balancing of the A_j; omega their size after balancing; C scaled to unit
// size), where the beam's data, which span 1e-3..1e6, become O(1). The transformation is a
// congruence, so nothing is approximated: mu I becomes mu T^T T / omega, and the certificate is
// mapped back (P = T^-T P_s T^-1, L = (omega/s_C) T L_s, lambda = lambda_s omega / |T^T H|^2) and
// re-checked in the original coordinates, from the original matrices only.
// Normalisation: I <= P_s <= kappa I in the balanced coordinates (the LMIs are homogeneous in
// (P, lambda, mu), so some normalisation is needed; an upper bound alone would let P go singular),
// and ||P_s L_s,j|| <= gain_bound, without which the best decay is approached only by gains that
// grow without bound. The default objective maximises the coordinate-free rate alpha (mu I
// replaced by alpha P) by bisection; maximising mu itself (max_mu) is also offered, but mu weighs
// position and velocity errors by the units they happen to have.
// Because the lower-right block -lambda H H^T has rank one, each 2n x 2n LMI holds exactly when its
// (n+1) x (n+1) compression onto [e; H^T x] does: the compression is what the solver sees (it can
// be strictly feasible; the full form never is), the full form is what the re-check evaluates.
//
// N modes: the PwlSystem lists the modes and the boundaries between them. Only pairs of
// modes that share a boundary get an LMI (as in the issue); if plant and estimate can sit in modes
// that do not touch, those pairs are not covered by this theorem.
#include <string>
#include <vector>

#include "hysim/core/piecewise_linear_system.hpp"
#include "hysim/core/types.hpp"
#include "hysim/observers/observer_design.hpp"
#include "hysim/solvers/sdp.hpp"

namespace hysim {

/// What design_pwl_observer and verify_pwl_gains solve for, and how: objective, normalisation, re-check tolerance, SDP solver.
struct PwlDesignOptions {
  /// What the synthesis optimises (see DesignObjective); ignored by verify_pwl_gains, which always maximises mu.
  DesignObjective objective = DesignObjective::max_decay;
  /// mu of (4) for min_gain and feasibility (original coordinates, with P normalised as below).
  /// 0 for min_gain: half of the largest mu found by a max_mu solve first.
  double mu = 0.0;
  /// kappa in I <= P_s <= kappa I (balanced coordinates): bounds the conditioning of P.
  double conditioning_bound = 1e4;
  /// Bound on ||P_s L_s,j|| in balanced coordinates for max_decay, max_mu and feasibility
  /// (without one the decay rate's supremum is approached only as the gains grow without bound).
  double gain_bound = 100.0;
  bool balance = true;  ///< false: solve in the original coordinates (for comparison only)
  /// Relative tolerance of the re-check: an LMI block counts as <= 0 if its largest eigenvalue is
  /// at most this times its largest entry (the full (4a)/(4b) are singular by construction).
  double check_tolerance = 1e-9;
  SdpOptions sdp = {};  ///< CSDP's options for every SDP solve of the design (tolerances, iteration limit, ...)

  /// Empty string when valid, otherwise every problem, one per line.
  std::string validate() const;
};

/// One LMI of the certificate, evaluated from the original matrices.
struct PwlLmiCheck {
  std::string name;            ///< "(4a)", "(4b)" or "plant in mode a, estimate in mode b"
  int plant_mode = 0;          ///< a: the plant's mode, 0-based index into PwlSystem::A
  int estimate_mode = 0;       ///< b: the estimate's mode, 0-based; its A_b - L_b C forms the upper-left block
  double lambda = 0.0;         ///< its S-procedure multiplier
  double max_eigenvalue = 0.0; ///< of the full 2n x 2n matrix at the certificate's mu
  double scale = 0.0;          ///< its largest |entry|, the yardstick of the tolerance
  double mu_limit = 0.0;       ///< the largest mu this block allows for the given P, L, lambda
};

/// The re-checked certificate (P, the multipliers, mu) of the LMIs (4), evaluated from the original matrices.
struct PwlCertificate {
  Matrix P;                     ///< original coordinates
  double mu = 0.0;              ///< (4)'s mu: min(solver's mu, every block's mu_limit)
  std::vector<PwlLmiCheck> lmis;  ///< one per ordered pair of neighbouring modes, in the order of the boundaries: (a,b), (b,a)
  double lambda_min_P = 0.0;    ///< smallest eigenvalue of P; > 0 is required, and it enters the bound's prefactor
  double lambda_max_P = 0.0;    ///< largest eigenvalue of P, the numerator of the bound's prefactor
  std::vector<double> closed_loop_abscissa;  ///< max Re eig(A_j - L_j C), per mode
  /// The coordinate-free decay rate: the largest alpha with mu I replaced by alpha P (Vdot <=
  /// -alpha V); at least mu / lambda_max(P).
  double alpha = 0.0;
  bool passed = false;          ///< P > 0, every lambda >= 0, mu > 0 and every block <= 0 within the tolerance
  std::string failure;          ///< why the re-check failed (empty if passed)
};

/// The outcome of design_pwl_observer or verify_pwl_gains: status, gains L_j, certificate and the bound it gives.
struct PwlObserverDesign {
  DesignStatus status = DesignStatus::not_run;  ///< how the design ended; the gains are usable only if certified
  std::string message = "design_pwl_observer was never called";  ///< the outcome in words: the certified mu and alpha, or why it failed
  DesignObjective objective = DesignObjective::max_decay;  ///< the objective that was pursued (max_mu for a verification)
  bool verification = false;    ///< true: the gains were given, only P, lambda, mu were sought
  std::vector<Matrix> L;        ///< one n x p gain per mode (empty unless certified or given)
  PwlCertificate certificate;   ///< the re-check of the returned point (left default when the SDP itself failed)
  ExponentialBound bound;       ///< from (5), via alpha
  std::vector<double> gain_norms;  ///< ||L_j||_2
  SdpSummary solver;            ///< the SDP solve the returned design came from (the last certified one of a bisection)
  Vector state_scaling;         ///< diag(T) of the balanced coordinates
  double time_scaling = 1.0;    ///< omega
  double solve_time_s = 0.0;    ///< all SDP solves of this design

  /// True when status is certified.
  bool ok() const { return status == DesignStatus::certified; }
  /// One line: status, synthesis or verification, message, mu, alpha, lambda_min(P), |L_j|, SDP status and time.
  std::string brief_report() const;
};

/// Synthesises L_j (and P, lambda, mu) for the plant the observer automaton and
/// couple_pwl_plant_and_observer take (its B does not enter the LMIs). Throws ModelError for a
/// plant PwlSystem::validate() refuses and ArgumentError for invalid options; every other outcome
/// is a status.
PwlObserverDesign design_pwl_observer(const PwlSystem& plant, const PwlDesignOptions& options = {});

/// With the gains fixed, finds the P, lambda that give the largest mu (options.objective is
/// ignored); status certified if mu > 0 passes the re-check, infeasible with the best (<= 0) mu
/// in the message otherwise.
PwlObserverDesign verify_pwl_gains(const PwlSystem& plant, const std::vector<Matrix>& gains,
                                   const PwlDesignOptions& options = {});

/// With the gains fixed, the largest decay rate alpha (mu I replaced by alpha P) for which P,
/// lambda exist, by bisection over SDP feasibility problems (P normalised as in the designs, by
/// I <= T'PT <= conditioning_bound I). The SDP counterpart of certify_common_gain()
/// (pwl_circle_design.hpp), against which it is compared. Throws as verify_pwl_gains.
PwlObserverDesign verify_pwl_gains_rate(const PwlSystem& plant, const std::vector<Matrix>& gains,
                                        const PwlDesignOptions& options = {});

/// The independent re-check: builds every LMI from the plant's own matrices and the given
/// P, L_j, lambda (one per ordered pair, in the order of the boundaries: (a,b) then (b,a)), mu.
/// `congruence` (empty: none) is the diagonal of a positive D with which every definiteness test
/// is made on D M D instead of M: the verdicts are the same (a congruence), but they become
/// computable where the units make the entries span more decades than double precision holds
/// (the 224-state beam). With it, mu is reported as alpha lambda_min(P), a lower bound of the
/// largest mu (mu I is not congruence-invariant), and max_eigenvalue/scale are those of D M D.
PwlCertificate check_pwl_certificate(const PwlSystem& plant, const std::vector<Matrix>& gains, const Matrix& P,
                                     const std::vector<double>& lambdas, double mu, double tolerance = 1e-9,
                                     const Vector& congruence = {});
/// The re-check of a design's own gains and certificate (P, its multipliers, mu), as
/// design_pwl_observer runs it: what a user does to see a design's claim hold outside the solver.
PwlCertificate check_pwl_certificate(const PwlSystem& plant, const PwlObserverDesign& design,
                                     double tolerance = 1e-9);

/// The error bound (5) gives with this certificate.
ExponentialBound pwl_error_bound(const PwlCertificate& certificate);

}  // namespace hysim
