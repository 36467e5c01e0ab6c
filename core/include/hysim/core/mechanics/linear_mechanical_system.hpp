#pragma once
// A linear Lagrangian system with unilateral contacts: the one description of
//
//   M q'' + C q' + K q = f0 + F u(t) + W P,     g = W^T q + g0 >= 0,
//
// q in R^n (the positions, "dofs"), c contacts with gaps g_i(q) = w_i^T q + g0_i (w_i the column
// i of W) and contact impulses (or forces) P_i >= 0 along w_i, each with Newton's impact law
//
//   g_i = 0 and g_i'- < 0   =>   g_i'+ = -e_i g_i'-     (e_i the restitution, in [0, 1]).
//
// Coulomb friction, planar, where given: contact i with friction coefficient mu_i > 0 has a
// tangential direction t_i (column i of Wt) along which its sliding velocity is U_T,i = t_i^T v
// and its tangential impulse P_T,i acts, with |P_T,i| <= mu_i P_N,i, and P_T,i = -mu_i P_N,i
// sign(U_T,i) while it slides (the rolling disk: t = (1, 0, -r) for (x, y, phi)). Moreau–Jean
// takes friction; the event-driven impact solver refuses it (stick-slip transitions at held
// contacts are not events it knows). M symmetric positive definite, C and K symmetric positive semidefinite
// (the energy below is then a Lyapunov function of the free motion with f0 constant and u = 0).
// The Moreau–Jean stepper (solvers/time_stepping, moreau_jean.hpp) takes it as it is.
//
//   // a ball on the floor: q = h, M = m, f0 = -m g, one contact g = h
//   LinearMechanicalSystem ball{.M = Matrix::Constant(1, 1, 1.0), .f0 = Vector::Constant(1, -9.81),
//                               .W = Matrix::Constant(1, 1, 1.0), .g0 = Vector::Zero(1),
//                               .restitution = Vector::Constant(1, 0.9)};
//   ball.validate();                      // throws ModelError naming the first problem
//   double e = ball.energy(q, v);         // 1/2 v'Mv + 1/2 q'Kq - f0'q
//
// Empty C, K, f0 and F mean zero (no damping, no stiffness, no constant force, no input).
// The state of a run is (q, v) stacked as x = [q; v], the order the hybrid arc records.
#include <string>
#include <vector>

#include "hysim/core/types.hpp"

namespace hysim {

/// A linear Lagrangian system M q'' + C q' + K q = f0 + F u + W P with unilateral contacts g = W^T q + g0 >= 0.
struct LinearMechanicalSystem {
  Matrix M;              ///< n x n mass matrix, symmetric positive definite
  Matrix C = {};         ///< n x n damping (empty: none)
  Matrix K = {};         ///< n x n stiffness (empty: none)
  Vector f0 = {};        ///< n constant force, gravity say (empty: none)
  Matrix F = {};         ///< n x m input matrix: the force F u(t) (empty: no input)
  Matrix W;              ///< n x c: column i is the gradient of gap i
  Vector g0;             ///< c: the gaps at q = 0
  Vector restitution;    ///< c: Newton's coefficient of each contact, in [0, 1]
  std::vector<std::string> contact_names = {};  ///< c names, or empty for "c0", "c1", ...
  Vector friction = {};  ///< c Coulomb coefficients mu_i >= 0 (empty: every contact frictionless)
  Matrix Wt = {};        ///< n x c: column i the tangential direction of contact i (needed where mu_i > 0)

  /// n, the number of positions q: the rows of M.
  int dofs() const { return static_cast<int>(M.rows()); }
  /// c, the number of contacts: the columns of W.
  int contacts() const { return static_cast<int>(W.cols()); }
  /// m, the columns of F (0: no input).
  int input_dim() const { return static_cast<int>(F.cols()); }
  /// 2 n: a run's state is x = [q; v].
  int state_dim() const { return 2 * dofs(); }
  /// mu_i of contact i (0 when friction is empty).
  double friction_of(int i) const { return friction.size() ? friction[i] : 0.0; }
  /// Whether some contact has mu_i > 0.
  bool has_friction() const;

  /// Throws ModelError, the message starting "LinearMechanicalSystem:", for a wrong dimension, a
  /// non-finite entry, M not symmetric positive definite, C or K not symmetric positive
  /// semidefinite, a zero column of W (a contact whose gap does not depend on q), a restitution
  /// outside [0, 1], contact names that are not c distinct non-empty names, a friction coefficient
  /// that is negative or not finite, or a frictional contact without a tangential direction.
  void validate() const;

  /// The name of contact i: contact_names[i], or "c<i>".
  std::string contact_name(int i) const;
  /// g = W^T q + g0.
  Vector gaps(const Vector& q) const;
  /// 1/2 v^T M v + 1/2 q^T K q - f0^T q: conserved by the free motion without damping and input,
  /// never increased by a Newton impact with e <= 1.
  double energy(const Vector& q, const Vector& v) const;
};

}  // namespace hysim
