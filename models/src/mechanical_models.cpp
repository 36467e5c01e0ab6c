// The catalogue's mechanical models (mechanical_model.hpp), each a LinearMechanicalSystem built
// the way a user builds their own.
#include <fmt/format.h>

#include <cmath>

#include "hysim/core/errors.hpp"
#include "hysim/models/mechanical_model.hpp"
#include "hysim/models/paper_beam.hpp"

namespace hysim::models {

Vector MechanicalModel::x0() const {
  Vector x(q0.size() + v0.size());
  x << q0, v0;
  return x;
}

int MechanicalModel::dofs() const { return lagrangian ? lagrangian->dofs : system.dofs(); }
int MechanicalModel::contacts() const { return lagrangian ? lagrangian->contacts : system.contacts(); }
std::string MechanicalModel::contact_name(int i) const { return lagrangian ? lagrangian->contact_name(i) : system.contact_name(i); }
double MechanicalModel::friction_of(int i) const {
  return lagrangian ? (lagrangian->friction.size() ? lagrangian->friction[i] : 0.0) : system.friction_of(i);
}

std::string MechanicalModel::moreau_jean_only() const {
  if (lagrangian) return fmt::format("'{}' is a nonlinear Lagrangian system (nonlinear forces or gaps, or a mass matrix M(q)), which only Moreau-Jean simulates", name);
  for (int i = 0; i < system.contacts(); ++i)
    if (system.friction_of(i) > 0.0)
      return fmt::format("'{}' has Coulomb friction at contact {}, which only Moreau-Jean simulates (the event-driven impact solver does "
                         "not handle stick-slip at held contacts)",
                         name, system.contact_name(i));
  return {};
}

MechanicalModel ball_on_floor(const BallOnFloorParameters& p) {
  if (!(p.gravity > 0.0) || !std::isfinite(p.gravity)) throw ModelError(fmt::format("ball_on_floor: gravity must be > 0, got {}", p.gravity));
  if (!(p.restitution >= 0.0 && p.restitution <= 1.0))
    throw ModelError(fmt::format("ball_on_floor: restitution must be in [0, 1], got {}", p.restitution));
  if (!(p.h0 >= 0.0) || !std::isfinite(p.h0)) throw ModelError(fmt::format("ball_on_floor: h0 must be >= 0, got {}", p.h0));
  MechanicalModel m;
  m.name = "ball-on-floor";
  m.system.M = Matrix::Identity(1, 1);
  m.system.f0 = Vector::Constant(1, -p.gravity);
  m.system.W = Matrix::Identity(1, 1);
  m.system.g0 = Vector::Zero(1);
  m.system.restitution = Vector::Constant(1, p.restitution);
  m.system.contact_names = {"floor"};
  m.system.validate();
  m.q0 = Vector::Constant(1, p.h0);
  m.v0 = Vector::Zero(1);
  m.t_end = 10.0;
  m.states = {{"h", "m"}, {"v", "m/s"}};
  return m;
}

MechanicalModel impact_oscillator(const ImpactOscillatorParameters& p) {
  if (!(p.omega > 0.0) || !std::isfinite(p.omega) || p.omega == 1.0)
    throw ModelError(fmt::format("impact_oscillator: omega must be > 0 and not 1 (resonance), got {}", p.omega));
  if (!std::isfinite(p.sigma)) throw ModelError(fmt::format("impact_oscillator: sigma must be finite, got {}", p.sigma));
  MechanicalModel m;
  m.name = "impact-oscillator";
  m.system.M = Matrix::Identity(1, 1);
  m.system.K = Matrix::Identity(1, 1);
  m.system.F = Matrix::Identity(1, 1);
  m.system.W = Matrix::Constant(1, 1, -1.0);  // g = sigma - x
  m.system.g0 = Vector::Constant(1, p.sigma);
  m.system.restitution = Vector::Constant(1, p.r);
  m.system.contact_names = {"stop"};
  m.system.validate();
  const double omega = p.omega;
  m.input = [omega](double t, VectorRef u) { u[0] = std::cos(omega * t); };
  m.input_time_scale = 1.0 / omega;
  m.q0 = Vector::Constant(1, std::min(0.0, p.sigma));
  m.v0 = Vector::Zero(1);
  m.t_end = 100.0 * 2.0 * M_PI / omega;
  m.states = {{"x", ""}, {"v", ""}};
  return m;
}

MechanicalModel newton_cradle(const NewtonCradleParameters& p) {
  if (p.balls < 2) throw ModelError(fmt::format("newton_cradle: needs at least 2 balls, got {}", p.balls));
  if (!(p.mass > 0.0) || !std::isfinite(p.mass)) throw ModelError(fmt::format("newton_cradle: mass must be > 0, got {}", p.mass));
  if (!(p.gap >= 0.0) || !std::isfinite(p.gap)) throw ModelError(fmt::format("newton_cradle: gap must be >= 0, got {}", p.gap));
  if (!std::isfinite(p.v0)) throw ModelError(fmt::format("newton_cradle: v0 must be finite, got {}", p.v0));
  const int n = p.balls;
  MechanicalModel m;
  m.name = "newton-cradle";
  m.system.M = p.mass * Matrix::Identity(n, n);
  m.system.W = Matrix::Zero(n, n - 1);
  for (int i = 0; i + 1 < n; ++i) {
    m.system.W(i, i) = -1.0;  // g_i = q_{i+1} - q_i
    m.system.W(i + 1, i) = 1.0;
    m.system.contact_names.push_back(fmt::format("b{}|b{}", i, i + 1));
  }
  m.system.g0 = Vector::Zero(n - 1);
  m.system.restitution = Vector::Constant(n - 1, p.restitution);
  m.system.validate();
  m.q0.resize(n);
  for (int i = 0; i < n; ++i) m.q0[i] = i * p.gap;
  m.v0 = Vector::Zero(n);
  m.v0[0] = p.v0;
  m.t_end = 1.0;
  for (int i = 0; i < n; ++i) m.states.push_back({fmt::format("q{}", i), "m"});
  for (int i = 0; i < n; ++i) m.states.push_back({fmt::format("v{}", i), "m/s"});
  return m;
}

MechanicalModel beam_with_stop(const BeamStopParameters& p) {
  if (!(p.frequency > 0.0) || !std::isfinite(p.frequency)) throw ModelError(fmt::format("beam_with_stop: frequency must be > 0, got {}", p.frequency));
  if (!std::isfinite(p.amplitude)) throw ModelError(fmt::format("beam_with_stop: amplitude must be finite, got {}", p.amplitude));
  const PaperBeam beam = paper_beam();
  MechanicalModel m;
  m.name = "beam-stop";
  m.system.M = beam.M_r;
  m.system.C = beam.B_r;
  m.system.K = beam.K_r;
  m.system.F = beam.h;  // the excitation acts where the spring did (3 x 1)
  m.system.W = beam.h;  // the stop: g = h^T q = q_mid >= 0
  m.system.g0 = Vector::Zero(1);
  m.system.restitution = Vector::Constant(1, p.restitution);
  m.system.contact_names = {"stop"};
  m.system.validate();
  const double amplitude = p.amplitude, omega = 2.0 * M_PI * p.frequency;
  m.input = [amplitude, omega](double t, VectorRef u) { u[0] = amplitude * std::sin(omega * t); };
  m.input_time_scale = 1.0 / omega;
  m.q0 = Vector::Zero(3);
  m.v0 = Vector::Zero(3);
  m.t_end = 0.5;
  m.states = {{"q_mid", "m"}, {"q_2", "m"}, {"q_3", "m"}, {"v_mid", "m/s"}, {"v_2", "m/s"}, {"v_3", "m/s"}};
  return m;
}

MechanicalModel rolling_disk(const RollingDiskParameters& p) {
  for (const auto& [name, value] : {std::pair{"radius", p.radius}, {"mass", p.mass}, {"mu", p.mu}, {"gravity", p.gravity}})
    if (!(value > 0.0) || !std::isfinite(value)) throw ModelError(fmt::format("rolling_disk: {} must be finite and > 0, got {}", name, value));
  if (!std::isfinite(p.v0) || !std::isfinite(p.omega0)) throw ModelError("rolling_disk: v0 and omega0 must be finite");
  MechanicalModel m;
  m.name = "rolling-disk";
  const double inertia = 0.5 * p.mass * p.radius * p.radius;
  m.system.M = Matrix((Vector(3) << p.mass, p.mass, inertia).finished().asDiagonal());
  m.system.f0 = (Vector(3) << 0.0, -p.mass * p.gravity, 0.0).finished();
  m.system.W = (Vector(3) << 0.0, 1.0, 0.0).finished();
  m.system.g0 = Vector::Zero(1);
  m.system.restitution = Vector::Zero(1);
  m.system.friction = Vector::Constant(1, p.mu);
  m.system.Wt = (Vector(3) << 1.0, 0.0, -p.radius).finished();
  m.system.contact_names = {"floor"};
  m.system.validate();
  m.q0 = Vector::Zero(3);
  m.v0 = (Vector(3) << p.v0, 0.0, p.omega0).finished();
  const double slip = p.v0 - p.radius * p.omega0;
  m.t_end = std::max(1.0, 2.0 * std::abs(slip) / (3.0 * p.mu * p.gravity));
  m.states = {{"x", "m"}, {"y", "m"}, {"phi", "rad"}, {"vx", "m/s"}, {"vy", "m/s"}, {"omega", "rad/s"}};
  return m;
}

MechanicalModel pendulum_wall(const PendulumWallParameters& p) {
  for (const auto& [name, value] : {std::pair{"length", p.length}, {"gravity", p.gravity}})
    if (!(value > 0.0) || !std::isfinite(value)) throw ModelError(fmt::format("pendulum_wall: {} must be finite and > 0, got {}", name, value));
  if (!(std::abs(p.wall_angle) < 0.5 * M_PI))
    throw ModelError(fmt::format("pendulum_wall: wall_angle must be in (-pi/2, pi/2), got {}", p.wall_angle));
  if (!(p.restitution >= 0.0 && p.restitution <= 1.0))
    throw ModelError(fmt::format("pendulum_wall: restitution must be in [0, 1], got {}", p.restitution));
  if (!(p.theta0 <= p.wall_angle) || !std::isfinite(p.theta0))
    throw ModelError(fmt::format("pendulum_wall: theta0 = {} must be finite and at most wall_angle = {} (the bob starts on its side of the wall)",
                                 p.theta0, p.wall_angle));
  MechanicalModel m;
  m.name = "pendulum-wall";
  LagrangianSystem l;
  l.dofs = 1;
  l.contacts = 1;
  const double L = p.length, g = p.gravity, d = L * std::sin(p.wall_angle);
  l.mass = [L](ConstVectorRef, MatrixRef M) { M(0, 0) = L * L; };
  l.force = [L, g](double, ConstVectorRef q, ConstVectorRef, VectorRef f) { f[0] = -g * L * std::sin(q[0]); };
  l.gaps = [L, d](ConstVectorRef q, VectorRef gap) { gap[0] = d - L * std::sin(q[0]); };
  l.gradients = [L](ConstVectorRef q, MatrixRef W) { W(0, 0) = -L * std::cos(q[0]); };
  l.restitution = Vector::Constant(1, p.restitution);
  l.contact_names = {"wall"};
  l.validate();
  m.lagrangian = std::move(l);
  m.q0 = Vector::Constant(1, p.theta0);
  m.v0 = Vector::Zero(1);
  m.t_end = 5.0;
  m.states = {{"theta", "rad"}, {"omega", "rad/s"}};
  return m;
}

}  // namespace hysim::models
