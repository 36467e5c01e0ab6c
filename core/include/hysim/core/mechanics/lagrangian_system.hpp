#pragma once
// A Lagrangian system with unilateral contacts, nonlinear: the general description of
//
//   M(q) q'' = f(t, q, q') + W(q) P,     g(q) >= 0,    W(q) = dg/dq^T (column i: the gradient of g_i),
//
// with Newton's impact law per contact (g_i = 0, g_i'- < 0 => g_i'+ = -e_i g_i'-). f holds every
// force that is not a contact's: gravity, springs, damping, Coriolis and centrifugal terms, inputs
// (read u(t) inside it). LinearMechanicalSystem (linear_mechanical_system.hpp) is the fast path
// for constant M, C, K and linear gaps; lagrangian_view() writes one as a LagrangianSystem, so the
// two can be checked against each other.
//
//   // a pendulum of length L against a wall at x = d: q = angle from the vertical
//   LagrangianSystem p;
//   p.dofs = 1;  p.contacts = 1;
//   p.mass = [=](ConstVectorRef, MatrixRef M) { M(0, 0) = m * L * L; };
//   p.force = [=](double, ConstVectorRef q, ConstVectorRef, VectorRef f) { f[0] = -m * g * L * std::sin(q[0]); };
//   p.gaps = [=](ConstVectorRef q, VectorRef gap) { gap[0] = d - L * std::sin(q[0]); };
//   p.gradients = [=](ConstVectorRef q, MatrixRef W) { W(0, 0) = -L * std::cos(q[0]); };
//   p.restitution = Vector::Constant(1, 0.8);
//   p.validate();                        // structure; check_at(t, q, v) evaluates every function
//
// Moreau–Jean (moreau_jean.hpp) takes it: each step evaluates g and W at the step's start and M
// and f at the theta-point (the explicit midpoint rule: q_k + theta h v_k, the velocity predicted
// from f(t_k, q_k, v_k)), then solves the contact problem as for the linear description. Between
// contacts that is second order (measured on a double pendulum's energy); f is explicit, so a
// step must resolve the fastest motion of the forces (h sqrt(|df/dq| / M) well below 1).
// Friction at contacts as in the linear description (friction, tangents).
#include <string>
#include <vector>

#include "hysim/core/input.hpp"
#include "hysim/core/mechanics/linear_mechanical_system.hpp"
#include "hysim/core/model_function.hpp"
#include "hysim/core/types.hpp"

namespace hysim {

/// The mass matrix: mass(q, M) writes M(q), n x n symmetric positive definite.
using MassFunction = ModelFunction<model_function_roles::MassMatrix, ConstVectorRef, MatrixRef>;
/// The non-contact forces: force(t, q, v, f) writes f(t, q, v), n entries.
using GeneralizedForceFunction = ModelFunction<model_function_roles::GeneralizedForce, double, ConstVectorRef, ConstVectorRef, VectorRef>;
/// The contact gaps: gaps(q, g) writes g(q), c entries (the constraint is g >= 0).
using GapFunction = ModelFunction<model_function_roles::ContactGaps, ConstVectorRef, VectorRef>;
/// An n x c matrix of q, written as gradients(q, W): the gap gradients W(q) = dg/dq^T, or the tangents Wt(q) of friction.
using GapGradientFunction = ModelFunction<model_function_roles::ContactGradients, ConstVectorRef, MatrixRef>;

/// A nonlinear Lagrangian system with unilateral contacts: M(q), f(t, q, v), the gaps g(q) and their gradients W(q).
struct LagrangianSystem {
  int dofs = 0;                      ///< n >= 1
  int contacts = 0;                  ///< c >= 1
  MassFunction mass;                 ///< M(q), n x n symmetric positive definite
  GeneralizedForceFunction force;    ///< f(t, q, v), n entries (empty: no force)
  GapFunction gaps;                  ///< g(q), c entries
  GapGradientFunction gradients;     ///< W(q) = dg/dq^T, n x c
  Vector restitution;                ///< c: Newton's coefficient of each contact, in [0, 1]
  std::vector<std::string> contact_names = {};  ///< c names, or empty for "c0", "c1", ...
  /// Coulomb friction, planar, as LinearMechanicalSystem::friction: c coefficients mu_i >= 0
  /// (empty: frictionless), with `tangents(q, Wt)` giving each contact's tangential direction
  /// (column i; U_T,i = Wt_i^T v) where some mu_i > 0.
  Vector friction = {};
  GapGradientFunction tangents = {};  ///< Wt(q), n x c: column i the tangential direction of contact i (needed where mu_i > 0)

  /// Throws ModelError, the message starting "LagrangianSystem:", for n or c < 1, a missing mass,
  /// gaps or gradients function, a restitution outside [0, 1] or of the wrong size, contact names
  /// that are not c distinct non-empty names, or friction of the wrong size, negative, or without
  /// a tangents function.
  void validate() const;
  /// Evaluates every function at (t, q, v) and throws ModelError naming the function for a
  /// non-finite value or an M(q) that is not symmetric positive definite (ArgumentError for q or v
  /// of the wrong size).
  void check_at(double t, const Vector& q, const Vector& v) const;

  /// The name of contact i: contact_names[i], or "c<i>".
  std::string contact_name(int i) const;
  /// 1/2 v^T M(q) v.
  double kinetic_energy(const Vector& q, const Vector& v) const;
};

/// The linear description as a Lagrangian one: M, f = f0 + F u(t) - C v - K q, g = W^T q + g0.
/// Runs of both through Moreau–Jean agree where the linear scheme's implicit C and K terms vanish
/// (no damping and no stiffness: the ball, the cradle), and converge to the same solution otherwise.
/// Friction and tangents come along.
LagrangianSystem lagrangian_view(const LinearMechanicalSystem& system, InputSignal input = {});

}  // namespace hysim
