#pragma once
// A ball bouncing on the floor: state x = (height h, velocity v), one mode "flight" with
// hdot = v, vdot = -g, and one transition "impact" (guard h, falling) whose reset reverses and
// damps the velocity, v+ = -e v-. With e < 1 the impacts accumulate at a finite time (Zeno).
// The invariant of "flight" is h >= 0, so make_context(x0) refuses a ball below the floor (or on
// it and not rising).
//
//   auto ball = hysim::models::bouncing_ball({.gravity = 9.81, .restitution = 0.8});
//   auto ctx = ball.make_context((hysim::Vector(2) << 1.0, 0.0).finished());   // mode "flight"
#include "hysim/core/hybrid_automaton.hpp"

namespace hysim::models {

/// Parameters of bouncing_ball() and of its closed-form impact times.
struct BouncingBallParameters {
  double gravity = 9.81;     ///< m/s^2
  double restitution = 0.8;  ///< coefficient e in [0, 1]
  /// true: the reset writes h+ = 0 exactly; false: it keeps h+ = h- as located by the solver (a
  /// reset that lands on the guard up to rounding, the case that trips naive event handling).
  bool reset_height_to_zero = true;
};

/// The automaton (mode "flight", transition "impact"). Throws ModelError if gravity <= 0 or restitution is outside [0, 1].
HybridAutomaton bouncing_ball(const BouncingBallParameters& parameters = {});

/// Closed form for a drop from rest at height h0: time of impact k = 1, 2, ...
double bouncing_ball_impact_time(const BouncingBallParameters& parameters, double h0, int k);
/// The accumulation time of the impacts, t_inf = t1 (1 + 2 e / (1 - e)), for e < 1.
double bouncing_ball_zeno_time(const BouncingBallParameters& parameters, double h0);

}  // namespace hysim::models
