#pragma once
// The dynamic rotor with friction of Doris et al. 2008, Section IV (eqs. 16-19, Table I):
//
//   x = [theta_u - theta_l, theta_u', theta_l'],
//   x1' = x2 - x3
//   x2' = (k_m u - k_theta x1 - b_up x2) / J_u
//   x3' = (k_theta x1 - T_fl(x3)) / J_l,
//
// i.e. the Lur'e system (9) xdot in A x + B u - G T_fl(H x), y = C x, with
//   A = [0 1 -1; -k_theta/J_u -b_up/J_u 0; k_theta/J_l 0 0],  B = [0; k_m/J_u; 0],
//   G = [0; 0; 1/J_l],  H = [0 0 1],  C = [1 0 0].
// A33 = 0 because the viscous part b_l x3 belongs to the friction law T_fl (eq. 18, Stribeck with
// set-valued stiction), which is not monotone: the paper gives its steepest descent as m = -0.02,
// but law (18) with Table I reaches -0.0208614 (at |v| = 1.337 rad/s), so -0.02 leaves it non-monotone
// and the solvers and designs use the law's own slope (loop_transform(), check_monotonicity()); the
// observer is designed for the loop-transformed system with A_tilde = A - m G H and the monotone
// map T_fl(v) - m v (eq. 19).
//
//   const PaperRotor rotor = paper_rotor();
//   LureSystem plant = rotor.system();                 // physical A (A33 = 0)
//   LureInclusion rotor_inclusion = rotor.inclusion();  // with the friction law (18) as its map
//   Matrix At = rotor.A_tilde();                       // A - m G H
//   double T_sl = rotor.parameters.T_sl;               // friction law (18) parameters
#include "hysim/core/lure_inclusion.hpp"
#include "hysim/core/set_valued/stribeck_friction.hpp"
#include "hysim/core/types.hpp"

namespace hysim::models {

/// Table I: the parameters of (17) and of the friction law (18) at the lower disc.
struct RotorParameters {
  double J_u = 0.4765;      ///< upper disc inertia [kg m^2/rad]
  double k_m = 3.9950;      ///< motor constant [Nm/V]
  double b_up = 2.2247;     ///< upper disc viscous friction [Nms/rad]
  double k_theta = 0.0727;  ///< string torsional stiffness [Nm/rad]
  double J_l = 0.0326;      ///< lower disc inertia [kg m^2/rad]
  // Friction law (18) at the lower disc:
  double T_sl = 0.1642;     ///< static friction level [Nm]
  double T_1 = 0.0603;      ///< [Nm]
  double T_2 = -0.2267;     ///< [Nm]
  double w_1 = 5.7468;      ///< [s/rad]
  double w_2 = 0.2941;      ///< [s/rad]
  double b_l = 0.0109;      ///< viscous friction [Nms/rad]
};

/// The rotor of Doris et al. 2008 (Section IV): Table I's parameters, the input, initial states and the paper's gains.
struct PaperRotor {
  RotorParameters parameters;  ///< Table I: the parameters of (17) and of the friction law (18)
  double loop_slope = -0.02;     ///< m as printed in the paper; NOT monotone for (18): see above
  double input_voltage = 2.0;    ///< constant u [V] (Fig. 6)
  Vector x0;                     ///< plant initial state [0 0 0]
  Vector xhat0;                  ///< observer initial state [3 3 3]
  Matrix paper_L;                ///< 3x1, the paper's L
  Matrix paper_K;                ///< 1x1, the paper's K

  /// The Lur'e system (9) with the physical A (no loop transformation); validate()d.
  LureSystem system() const;
  /// system() with the friction law (18) as its map (StribeckFriction(friction())), validate()d.
  LureInclusion inclusion() const;
  /// A - m G H with m = loop_slope: the system matrix of (19).
  Matrix A_tilde() const;
  /// The friction law (18) at the lower disc with Table I's values, for StribeckFriction.
  StribeckParameters friction() const;
};

/// The rotor with Table I's parameters and the paper's gains.
PaperRotor paper_rotor();

}  // namespace hysim::models
