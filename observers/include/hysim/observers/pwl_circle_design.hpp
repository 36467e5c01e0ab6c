#pragma once
// Certified observers for large bimodal PWL systems without an SDP: O(n^3) in the state
// dimension, where CSDP on (4a)-(4b) grows as n^3.9.
//
// Why it works. For a continuous bimodal PWL system the modes differ by a rank-one term,
// A_a - A_b = d H^T (H the boundary's normal). With one gain for both modes (L_1 = L_2 = L) the
// error dynamics (3) are, in all four of its modes, e' = Abar e + d phi with Abar = A_b - L C and
// phi = theta H^T e, theta(t) in [0, 1]: a Lur'e system with a sector [0, 1] nonlinearity, and
// (4a) and (4b) are then one and the same LMI (with lambda_1 = lambda_2). By the KYP lemma that
// LMI, with mu I replaced by alpha P, has a solution P > 0 exactly when
//   Abar + alpha/2 I is Hurwitz and 1 - Re G(j w - alpha/2) > 0 for all real w,
//   G(s) = H^T (s I - Abar)^-1 d                       (the circle criterion on a shifted axis),
// which holds exactly when a 2n x 2n Hamiltonian has no eigenvalue on the imaginary axis: an
// eigenvalue test, no frequency grid. The largest such alpha is found by bisection on that test;
// P is then the stabilizing solution of the Riccati equation, and the certificate (P, lambda, mu,
// L) is re-checked by check_pwl_certificate(), the same independent eigenvalue check of the full
// 2n x 2n (4a) and (4b) the SDP designs get.
//
// The gain. L comes from the dual (filter) Riccati equation of the same LMI with P L = (gamma/2)
// C^T: for the shift alpha, X = P^-1 solves
//   At X + X At^T + X (lambda/4 H H^T - gamma C^T C) X + d d^T / lambda + eps I = 0,
//   At = A_b + alpha/2 I + d H^T / 2,  L = (gamma/2) X C^T,
// a design heuristic (the gain's own alpha is then computed exactly, as for any given gain).
//
//   const models::FeBeam beam = models::fe_beam();
//   const PwlSystem plant = PwlSystem::from(beam.system());          // 224 states
//   CircleObserverDesign d = design_pwl_observer_circle(plant);      // seconds, not hours
//   if (d.design.ok()) use(d.design.L.front());                      // L_1 = L_2
//   CircleObserverDesign v = certify_common_gain(plant, L);          // exact alpha of a given gain
//   fmt::print("{}\n", d.brief_report());
//
// Only bimodal systems (two modes, one boundary) and one gain for both modes: a design with
// L_1 != L_2 is not a sector problem, and stays with design_pwl_observer() (CSDP).
#include <limits>
#include <string>

#include "hysim/core/piecewise_linear_system.hpp"
#include "hysim/core/types.hpp"
#include "hysim/observers/pwl_observer_design.hpp"

namespace hysim {

/// How design_pwl_observer_circle() and certify_common_gain() search and check.
struct CircleDesignOptions {
  /// gamma of P_s L_s = (gamma/2) C_s^T in balanced coordinates (the S-procedure multiplier
  /// normalised to 2 |d_s|): the size of the injection the filter Riccati design may use. Larger
  /// gives faster decay and larger gains. Where the filter Riccati equation has no solution with
  /// it, the synthesis raises it tenfold, up to four times (CircleObserverDesign::gain_weight_used).
  double gain_weight = 200.0;
  /// 0: the synthesis builds the gain for the fastest shift the filter Riccati equation allows.
  /// > 0: for this alpha [1/s] alone, a slower design with smaller gains (the certified alpha is
  /// then the gain's exact rate, at least this to the bisection's tolerance).
  double target_alpha = 0.0;
  /// The bisections on alpha stop when the bracket is this small relative to its upper end.
  double relative_tolerance = 1e-3;
  /// An eigenvalue of the Hamiltonian within this relative distance counts as on the imaginary
  /// axis (see lmi::has_imaginary_axis_eigenvalue): the test errs towards "no certificate".
  double axis_tolerance = 1e-8;
  /// The re-check's tolerance, as PwlDesignOptions::check_tolerance.
  double check_tolerance = 1e-9;
  bool balance = true;  ///< false: work in the original coordinates (for comparison only)
  /// When every P found in the plant's (balanced) coordinates is numerically singular (the
  /// 224-state beam: eigenvalues 3e-13 .. 2e6), certify in the eigen-basis of the error
  /// dynamics instead (see CircleObserverDesign::basis). false: report the failure.
  bool eigen_basis = true;
  /// Empty string when valid, otherwise every problem, one per line.
  std::string validate() const;
};

/// What the exact (Hamiltonian) test found for one common gain.
struct CircleCriterionSearch {
  double alpha_feasible = 0.0;  ///< the largest alpha [1/s] the test passed (the P of the certificate solves the Riccati equation there)
  /// The smallest alpha [1/s] at which it failed. When a frozen mode A_j - L C is too slow there,
  /// no P exists; when it is an eigenvalue within axis_tolerance of the axis, that is the
  /// test's verdict to its tolerance, which errs towards failing.
  double alpha_infeasible = std::numeric_limits<double>::infinity();
  /// Why alpha_infeasible is infeasible: a frozen mode A_j - L C too slow, or the Hamiltonian's
  /// eigenvalue on the axis (with the frequency where 1 - Re G vanishes).
  std::string upper_reason;
  int hamiltonian_tests = 0;     ///< eigenvalue tests of the bisection
  double riccati_residual = 0.0; ///< relative residual of the Riccati equation the certificate's P solves
  int sign_iterations = 0;       ///< Newton steps of its matrix sign function
};

/// The outcome of design_pwl_observer_circle() or certify_common_gain().
struct CircleObserverDesign {
  /// Status, message, the gains (L, twice: one per mode), the re-checked certificate and its bound,
  /// the balancing; `solver` is left default (no SDP is solved) and solve_time_s is the whole
  /// computation's wall-clock time.
  PwlObserverDesign design;
  CircleCriterionSearch search;  ///< the exact test's bracket on alpha for the returned gain
  /// The alpha [1/s] the gain was synthesised for (0 for a verification); the gain's certified
  /// alpha (design.certificate.alpha) is at least this, to the bisection's tolerance.
  double synthesis_alpha = 0.0;
  int synthesis_riccati_solves = 0;  ///< filter Riccati equations solved by the synthesis
  double gain_weight_used = 0.0;     ///< the gamma the synthesis's gain was built with (0 for a verification)
  double synthesis_time_s = 0.0;     ///< of which spent on the gain
  double certification_time_s = 0.0; ///< the exact test's bisection and the Riccati solution for P
  double check_time_s = 0.0;         ///< the independent re-check
  /// Empty: the certificate (design.certificate) is in the plant's own coordinates. Otherwise V,
  /// and design.certificate is the certificate of in_basis(plant, V) with the gain V^-1 L (both
  /// modes), i.e. of the same system in the coordinates z = V^-1 x; design.L stays the gain of
  /// the plant's coordinates, and design.bound is converted back to e'e (prefactor times cond(V)^2).
  ///   check_pwl_certificate(in_basis(plant, d.basis), {Vinv L, Vinv L}, d.design.certificate.P, ...)
  Matrix basis;
  double basis_condition = 1.0;      ///< cond_2(V) (1 without a basis)
  /// max_j |A_j V - V A_j'| / (|A_j| |V|) of the transformed modes: how exactly in_basis represents the plant
  double similarity_residual = 0.0;

  /// True when the certificate passed.
  bool ok() const { return design.ok(); }
  /// One line: status, alpha with its bracket, the re-checked eigenvalues, |L|, the times.
  std::string brief_report() const;
};

/// The plant in the coordinates z = V^-1 x: A_j' = V^-1 A_j V, B' = V^-1 B, C' = C V, H' = V^T H
/// (so H'^T z = H^T x, the regions are the same). Throws ArgumentError for a V of the wrong size,
/// non-finite or numerically singular, ModelError for an invalid plant.
PwlSystem in_basis(const PwlSystem& plant, const Matrix& V);

/// Synthesises one gain L for both modes of a bimodal PWL system and certifies it: the largest
/// alpha the filter Riccati design reaches (bisection), then the gain's exact alpha, P, and the
/// independent re-check. Throws ModelError if the plant is not a valid bimodal PwlSystem and
/// ArgumentError for invalid options; every other outcome is a status.
CircleObserverDesign design_pwl_observer_circle(const PwlSystem& plant, const CircleDesignOptions& options = {});

/// The exact decay rate of a given common gain L (n x p) for both modes: the largest alpha for
/// which (4a)-(4b) with L_1 = L_2 = L have a solution (to the bisection's tolerance), the
/// certificate there, and its re-check. Status infeasible, with the reason, when none exists.
CircleObserverDesign certify_common_gain(const PwlSystem& plant, const Matrix& L, const CircleDesignOptions& options = {});

}  // namespace hysim
