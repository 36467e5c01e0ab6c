#pragma once
// The passivity LMI (14) of a Lur'e observer checked without an SDP, for given gains L, K: the
// exact decay rate by bisection on Hamiltonian eigenvalue tests, P from one Riccati equation, and
// the certificate re-checked by check_lure_certificate(), as for the SDP designs. O(n^3).
//
// Why it works. (14) asks for P > 0 with G^T P = H - K C =: W and Abar^T P + P Abar + alpha P < 0,
// Abar = A_tilde - L C. In the coordinates x = T z, T = [G N] (N an orthonormal basis of
// range(G)'s complement), the equality fixes all of T^T P T but its last block S = N^T P N:
//   T^T P T = [W G  W N; (W N)^T  S]      (W G must be symmetric positive definite),
// and the LMI, by a Schur complement on its fixed first block F11 (which must be negative
// definite), becomes a Riccati inequality in S alone:
//   F_R^T S + S F_R + S R S + Q < 0,   R >= 0,
// which has a solution exactly when its Hamiltonian has no eigenvalue on the imaginary axis (given
// that F_R has none either). The largest alpha is bisected on that test; S is the stabilizing
// Riccati solution with a small regularisation.
//
//   const auto rotor = models::paper_rotor();
//   LureRiccatiOptions options;
//   options.loop_slope = LureDesignOptions::for_inclusion(rotor.inclusion()).loop_slope;
//   LureRiccatiCertificate c = certify_lure_gains(rotor.system(), rotor.paper_L, rotor.paper_K, options);
//   if (c.ok()) use(c.design.certificate.alpha);
//
// Verification only: the gains come from design_lure_observer() (CSDP) or elsewhere.
#include <limits>
#include <string>

#include "hysim/core/lure_system.hpp"
#include "hysim/core/types.hpp"
#include "hysim/observers/lure_observer_design.hpp"

namespace hysim {

/// How certify_lure_gains() searches and checks.
struct LureRiccatiOptions {
  double loop_slope = 0.0;          ///< m: the LMI is built from A_tilde = A - m G H, as in LureDesignOptions
  double relative_tolerance = 1e-3; ///< the bisection on alpha stops at this relative bracket width
  double axis_tolerance = 1e-8;     ///< as CircleDesignOptions::axis_tolerance
  double check_tolerance = 1e-9;    ///< the re-check's, as LureDesignOptions::check_tolerance
  /// Empty string when valid, otherwise every problem, one per line.
  std::string validate() const;
};

/// The outcome of certify_lure_gains(): the re-checked certificate and the exact test's bracket on alpha.
struct LureRiccatiCertificate {
  /// Status, message, L, K, A_tilde, the loop slope, the re-checked certificate and its bound;
  /// `solver` is left default (no SDP) and solve_time_s is the whole computation's wall-clock time.
  LureObserverDesign design;
  double alpha_feasible = 0.0;  ///< the largest alpha [1/s] the test passed
  /// The smallest alpha [1/s] at which it failed (Abar + alpha/2 I no longer Hurwitz: no P exists;
  /// otherwise the test's verdict to its tolerance).
  double alpha_infeasible = std::numeric_limits<double>::infinity();
  std::string upper_reason;     ///< why the test failed at alpha_infeasible
  int hamiltonian_tests = 0;    ///< eigenvalue tests of the bisection
  double riccati_residual = 0.0;  ///< relative residual of the Riccati equation S solves

  /// True when the certificate passed.
  bool ok() const { return design.ok(); }
  /// One line: status, message, alpha and its bracket, the re-check's figures, the time.
  std::string brief_report() const;
};

/// The largest alpha for which (14) holds with the given L (n x p) and K (l x p), and its
/// certificate. Throws ModelError for a malformed system and ArgumentError for gains of the wrong
/// size or not finite, or invalid options; every other outcome (W G not symmetric positive
/// definite, Abar not Hurwitz, the test failing at alpha = 0) is status infeasible with the reason.
LureRiccatiCertificate certify_lure_gains(const LureSystem& system, const Matrix& L, const Matrix& K,
                                          const LureRiccatiOptions& options = {});

}  // namespace hysim
