#pragma once
// A harmonically forced oscillator with Coulomb friction (unit mass):
//
//   x'' + k x + c x' + Fc Sign(x') ∋ F0 sin(omega t),     Sign(0) = [-1, 1],
//
// as the Lur'e inclusion x = (x, x'), A = [0 1; -k -c], B = [0; 1], u(t) = F0 sin(omega t),
// G = [0; Fc], H = [0 1], rho = Sign. It sticks while |F0 sin(omega t) - k x| <= Fc; from rest at
// x = 0 the first stick->slip is at t = asin(Fc / F0) / omega. With the defaults (Fc = 0.8) it
// sticks and slips repeatedly; at Fc = 0.4 it sticks once and then only reverses.
//
//   InclusionModel m = forced_friction_model({.Fc = 0.4});
//   HybridAutomaton ha = stick_slip_automaton(m);
//   Context ctx = ha.make_context(m.x0, 0.0, m.input);   // starts in "stick"
#include "hysim/models/inclusion_model.hpp"

namespace hysim::models {

/// Parameters of forced_friction_model(): stiffness, damping, friction level, forcing and initial state.
struct ForcedFrictionParameters {
  double k = 1.0;      ///< spring stiffness, >= 0
  double c = 0.0;      ///< viscous damping, >= 0
  double Fc = 0.8;     ///< Coulomb friction level, > 0
  double F0 = 1.0;     ///< forcing amplitude
  double omega = 2.0;  ///< forcing frequency [rad / time unit], > 0
  double x0 = 0.0;     ///< initial position x(0)
  double xdot0 = 0.0;  ///< initial velocity x'(0)
};

/// The model with t_end = 20 and input_time_scale = 1/omega. Throws ModelError naming the
/// parameter for a non-finite value, k < 0, c < 0, Fc <= 0 or omega <= 0.
InclusionModel forced_friction_model(const ForcedFrictionParameters& parameters = {});

}  // namespace hysim::models
