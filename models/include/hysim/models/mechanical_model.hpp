#pragma once
// A mechanical system with impacts ready to simulate: the LinearMechanicalSystem, its input
// u(t) (with the input contract's time scale), an initial state and a default horizon; and the
// catalogue's mechanical models, written against core as a user writes their own.
//
//   MechanicalModel osc = impact_oscillator({.omega = 2.5, .r = 0.8, .sigma = 0.0});
//   MoreauJeanState s = make_moreau_jean_state(osc.system, osc.q0, osc.v0, 0.0, osc.input, osc.input_time_scale);
//   simulate_moreau_jean(osc.system, s, options, arc);
#include <optional>
#include <string>
#include <vector>

#include "hysim/core/input.hpp"
#include "hysim/core/mechanics/lagrangian_system.hpp"
#include "hysim/core/mechanics/linear_mechanical_system.hpp"
#include "hysim/models/catalogue_parameters.hpp"

namespace hysim::models {

/// A mechanical system with contacts (linear, or Lagrangian when nonlinear) with its input, initial state, horizon and state
/// names, ready to simulate.
struct MechanicalModel {
  std::string name;  ///< short identifier such as "impact-oscillator" (used in messages, moreau_jean_only()'s among them)
  LinearMechanicalSystem system;  ///< the linear description (empty when `lagrangian` is set)
  /// A nonlinear model's description (M(q), f, g(q)): then `system` is empty and only Moreau–Jean
  /// runs it.
  std::optional<LagrangianSystem> lagrangian = {};
  InputSignal input = {};         ///< u(t), writes system.input_dim() entries; empty: u = 0
  double input_time_scale = 0.0;  ///< input.hpp; 0: not declared
  /// q0: the initial positions, dofs() entries.
  Vector q0, v0;  ///< v0: the initial velocities, dofs() entries
  double t_end = 10.0;  ///< a horizon that shows the model's behaviour
  /// The state [q; v] entry by entry, with units (2 n entries): the names --x0 and the CSV use.
  std::vector<StateVariable> states = {};

  Vector x0() const;  ///< [q0; v0]
  int dofs() const;      ///< n, the degrees of freedom (of `lagrangian` if set, else of `system`)
  int contacts() const;  ///< c, the number of unilateral contacts (of `lagrangian` if set, else of `system`)
  /// The name of contact i in 0..contacts()-1: its contact_names entry, or "c0", "c1", ... when there are none.
  std::string contact_name(int i) const;
  /// The Coulomb friction coefficient mu_i of contact i; 0 for a frictionless contact.
  double friction_of(int i) const;
  /// Why only Moreau–Jean can run this model ("" if every strategy can): friction at a contact,
  /// or a nonlinear description.
  std::string moreau_jean_only() const;
};

/// Parameters of ball_on_floor().
struct BallOnFloorParameters {
  double gravity = 9.81;     ///< m/s^2, > 0
  double restitution = 0.9;  ///< in [0, 1]
  double h0 = 1.0;           ///< m, drop height (from rest), >= 0
};
/// A unit mass at height q = h above a floor, M = 1, f0 = -g, gap g = h: the bouncing ball
/// (models/bouncing_ball.hpp: its automaton) as a mechanical description.
MechanicalModel ball_on_floor(const BallOnFloorParameters& parameters = {});

/// Parameters of impact_oscillator() and impact_oscillator_period_one_orbits().
struct ImpactOscillatorParameters {
  double omega = 2.5;  ///< forcing frequency (the natural frequency is 1), > 0, != 1
  double r = 0.8;      ///< restitution at the stop, in [0, 1]
  double sigma = 0.0;  ///< position of the stop
};
/// x'' + x = cos(omega t) while x < sigma; impact at x = sigma with v+ = -r v-. Unit mass and
/// stiffness, input u = cos(omega t) (time scale 1/omega), gap g = sigma - x. Starts from rest at
/// x = min(0, sigma): for sigma = 0 on the stop, held there while cos(omega t) > 0.
MechanicalModel impact_oscillator(const ImpactOscillatorParameters& parameters = {});

/// A period-one orbit of the impact oscillator: one impact per forcing period T = 2 pi / omega.
struct ImpactOscillatorOrbit {
  double phase = 0.0;  ///< t*: the impact time modulo T, in [0, T)
  double V = 0.0;      ///< the velocity just before impact (a root of the quadratic; > 0 if physical)
  bool admissible = false;  ///< V > 0, no contact with the stop inside the period, no sticking (r = 0)
  bool stable = false;      ///< admissible and both Floquet multipliers inside the unit circle
  double mult_re[2] = {0.0, 0.0};  ///< the multipliers of the impact map's Jacobian
  double mult_im[2] = {0.0, 0.0};  ///< the multipliers' imaginary parts (mult_re holds the real parts)
  /// trace: the trace of the impact map's Jacobian, whose determinant det is on the same line.
  double trace = 0.0, det = 0.0;   ///< of that Jacobian (det = r^2)
  double accel = 0.0;              ///< x'' at the impact: cos(omega t*) - sigma
  std::optional<double> first_return;  ///< time from t* to the next contact (T if admissible)
  std::optional<double> interior_max;  ///< largest local maximum of x - sigma inside the period
};

/// Every branch of the closed form (docs/impact_oscillator_orbit.md): (p^2 + q^2) V^2 + 2 sigma p V
/// + sigma^2 - a^2 = 0 with a = 1 / (1 - omega^2), p = (1 + r) cot(pi / omega) / 2,
/// q = (1 - r) / (2 omega); then sin(omega t*) = -q V / a, cos(omega t*) = (sigma + p V) / a.
/// Empty for omega = 1 or 1/n or when the quadratic has no real root.
std::vector<ImpactOscillatorOrbit> impact_oscillator_period_one_orbits(const ImpactOscillatorParameters& parameters);

/// Parameters of newton_cradle().
struct NewtonCradleParameters {
  int balls = 5;             ///< N >= 2
  double mass = 1.0;         ///< kg, each ball, > 0
  double gap = 1e-3;         ///< m, the initial clearance between neighbours, >= 0
  double restitution = 1.0;  ///< in [0, 1], every contact
  double v0 = 1.0;           ///< m/s, the velocity of the first ball (the others rest)
};
/// N equal balls on a line, q_i their positions (centre minus radius offsets, so contact i closes
/// at q_{i+1} - q_i = 0), gaps g_i = q_{i+1} - q_i, contacts "b<i>|b<i+1>"; no gravity along the
/// line. Initially q_i = i * gap, ball 0 moving at v0 towards the others.
MechanicalModel newton_cradle(const NewtonCradleParameters& parameters = {});

/// Parameters of beam_with_stop().
struct BeamStopParameters {
  double restitution = 0.5;   ///< at the stop, in [0, 1]
  double amplitude = 50.0;    ///< N, the excitation u0 sin(2 pi f t) at mid-span
  double frequency = 35.0;    ///< Hz, > 0
};
/// The paper's beam (paper_beam.hpp: the reduced M_r, B_r, K_r of Doris et al. 2008, Section III)
/// with its one-sided spring replaced by a rigid stop at the same point: gap g = h^T q = q_mid
/// >= 0, Newton's law there. Excited by u0 sin(2 pi f t) at mid-span (time scale 1 / (2 pi f)),
/// from rest; states q_mid, q_2, q_3 [m] and their velocities.
MechanicalModel beam_with_stop(const BeamStopParameters& parameters = {});

/// Parameters of rolling_disk().
struct RollingDiskParameters {
  double radius = 0.1;     ///< m, > 0
  double mass = 1.0;       ///< kg, > 0
  double mu = 0.3;         ///< Coulomb friction coefficient at the floor, > 0
  double gravity = 9.81;   ///< m/s^2, > 0
  double v0 = 2.0;         ///< m/s, the initial forward speed (the disk starts without spin)
  double omega0 = 0.0;     ///< rad/s, the initial spin, clockwise positive (rolling forward: v = r omega)
};
/// A solid disk (I = m r^2 / 2) on a floor with Coulomb friction: q = (x, y, phi), y the height of
/// its centre above r (gap g = y), phi its clockwise angle; the contact's sliding velocity is
/// U_T = x' - r phi' (tangent (1, 0, -r)). Launched sliding on the floor: friction slows it and
/// spins it up until it rolls, at t* = (v0 - r omega0) / (3 mu g), with x' = (2 v0 + r omega0) / 3
/// from then on (angular momentum about the contact point is kept); contact "floor".
MechanicalModel rolling_disk(const RollingDiskParameters& parameters = {});

/// Parameters of pendulum_wall().
struct PendulumWallParameters {
  double length = 1.0;       ///< m, > 0
  double gravity = 9.81;     ///< m/s^2, > 0
  double wall_angle = 0.3;   ///< rad, in (-pi/2, pi/2): the wall is at x = length sin(wall_angle)
  double restitution = 0.7;  ///< in [0, 1]
  double theta0 = -0.8;      ///< rad, the release angle (from rest), below wall_angle
};
/// A pendulum (unit mass, angle q from the downward vertical, force -m g L sin q) whose bob strikes
/// a vertical wall: gap L sin(wall_angle) - L sin(q), a nonlinear gap with gradient -L cos(q):
/// a LagrangianSystem. Released from theta0 at rest it reaches the wall at the speed
/// sqrt(2 g / L (cos(wall_angle) - cos(theta0))) and leaves it at -restitution times that.
MechanicalModel pendulum_wall(const PendulumWallParameters& parameters = {});

}  // namespace hysim::models
