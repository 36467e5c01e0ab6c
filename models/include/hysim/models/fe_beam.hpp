#pragma once
// The full-order beam the paper reduced: an Euler-Bernoulli finite-element beam (Hermite cubic
// elements, DOF per node: deflection w and rotation theta) with a one-sided spring and the
// harmonic force at mid-span,
//
//   M q'' + D q' + K q + k_nl h min(0, h^T q) = h u(t),   D = alpha M + beta K (Rayleigh),
//
// as the bimodal PWL system (1) with x = [q; q'], H = [h; 0] (h picks w at mid-span):
//   mode 1 (w_mid <= 0, spring in contact): A1 = [0 I; -M^-1 (K + k_nl h h^T)  -M^-1 D]
//   mode 2 (w_mid > 0, free):               A2 = [0 I; -M^-1 K                  -M^-1 D]
//   B = [0; M^-1 h], y = w(sensor node) (C = [c 0]).
//
// Section III of Doris et al. 2008 gives no dimensions; the defaults are a steel strip 1.6 m x
// 50 mm x 10 mm (E = 2.1e11 Pa, rho = 7850 kg/m^3) on pinned supports (the setup's leaf springs
// are soft in rotation), with the paper's k_nl = 198000 N/m, 1 % damping in the first two modes,
// and the sensor at 0.3 L (off every symmetry node of the low modes).
//
//   FeBeamParameters p;  p.elements = 56;              // 112 DOF, 224 states
//   const FeBeam beam = fe_beam(p);
//   BimodalPwlSystem plant = beam.system();
//   BimodalPwlSystem reduced = beam.modal_reduction(3); // first 3 free modes: 6 states
//   double f1 = euler_bernoulli_frequency_hz(p, 1);     // the closed form the FE model converges to
#include "hysim/core/piecewise_linear_system.hpp"
#include "hysim/core/types.hpp"

namespace hysim::models {

/// The boundary conditions at both ends of the beam.
enum class BeamSupports { pinned_pinned, clamped_clamped };

/// Parameters of fe_beam(): mesh, supports, geometry and material of the strip, the one-sided spring, damping and sensor.
struct FeBeamParameters {
  int elements = 56;                 ///< even (a node at mid-span), >= 2
  BeamSupports supports = BeamSupports::pinned_pinned;  ///< pinned: w removed at both ends; clamped: w and theta
  double length_m = 1.6;             ///< span L [m], > 0
  double width_m = 0.05;             ///< cross-section width [m], > 0
  double thickness_m = 0.01;         ///< cross-section thickness [m], in the direction of deflection, > 0
  double youngs_modulus_Pa = 2.1e11; ///< Young's modulus E [Pa], > 0 (default: steel)
  double density_kg_m3 = 7850.0;     ///< density rho [kg/m^3], > 0 (default: steel)
  double spring_stiffness_N_m = 198000.0;  ///< k_nl, the paper's value
  double damping_ratio = 0.01;             ///< Rayleigh damping: this ratio in free modes 1 and 2
  double sensor_position = 0.3;            ///< fraction of the length; snapped to the nearest node
  /// Throws ArgumentError naming the culprit.
  void validate() const;
};

/// The assembled finite-element beam: its mass, stiffness and damping matrices, spring and sensor vectors.
struct FeBeam {
  FeBeamParameters parameters;  ///< the parameters it was assembled from
  /// The consistent mass matrix of the Hermite cubic elements, ndof x ndof, supports removed; on the same line K, the
  /// stiffness matrix, and D = rayleigh_alpha M + rayleigh_beta K, the Rayleigh damping matrix.
  Matrix M, K, D;   ///< ndof x ndof, supports removed
  /// \var K
  /// The stiffness matrix of the Hermite cubic elements (declared with M and D above), ndof x ndof, supports removed.
  Vector h;         ///< ndof, picks w at mid-span
  Vector c;         ///< ndof, picks w at the sensor node
  /// alpha of D = alpha M + beta K [1/s], set so that free modes 1 and 2 have damping_ratio.
  double rayleigh_alpha = 0.0, rayleigh_beta = 0.0;  ///< beta of D = alpha M + beta K [s]

  int dof() const { return static_cast<int>(M.rows()); }  ///< ndof, the free DOFs (w and theta per node, minus the supports')
  /// The PWL system (1), validate()d.
  BimodalPwlSystem system() const;
  /// The first `count` eigenfrequencies of the free (spring-less, undamped) beam, in Hz.
  Vector free_frequencies_hz(int count) const;
  /// Modal truncation to the first `modes` free, mass-normalised modes (q = Phi eta): same
  /// spring, input and sensor, 2 modes states; D stays diagonal (Rayleigh). Throws ArgumentError
  /// for modes outside 1..dof().
  BimodalPwlSystem modal_reduction(int modes) const;
  /// The first `modes` free, mass-normalised mode shapes Phi (dof() x modes, Phi^T M Phi = I): the
  /// basis of modal_reduction(), so a reduced state [eta; eta'] is [Phi eta; Phi eta'] in full
  /// order (and a gain designed on the reduction lifts as blkdiag(Phi, Phi) L). Throws
  /// ArgumentError for modes outside 1..dof().
  Matrix mode_shapes(int modes) const;
};

/// Assembles the beam. Throws ArgumentError for invalid parameters.
FeBeam fe_beam(const FeBeamParameters& parameters = {});

/// Closed-form Euler-Bernoulli eigenfrequency of the free beam's mode (1, 2, ...), in Hz:
/// pinned (n pi / L)^2 sqrt(EI / rho A) / 2 pi; clamped (beta_n L)^2 from cos(bL) cosh(bL) = 1.
double euler_bernoulli_frequency_hz(const FeBeamParameters& parameters, int mode);

}  // namespace hysim::models
