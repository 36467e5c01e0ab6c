// Moreau–Jean on nonlinear Lagrangian systems (lagrangian_system.hpp): the linear description
// written as a Lagrangian one gives the linear stepper's steps; a pendulum striking a wall (a
// nonlinear gap and force) against an independent reference (RK4 on the pendulum and the
// energy's closed form); a double pendulum (a configuration-dependent M(q)) keeping its energy to
// second order; the refusals and the allocation statement.
#include <catch2/catch.hpp>

#include <cmath>

#include "../support/allocation_counter.hpp"
#include "hysim/core/errors.hpp"
#include "hysim/models/mechanical_model.hpp"
#include "hysim/solvers/moreau_jean.hpp"

using namespace hysim;

namespace {

constexpr double g = 9.81;

// A unit-mass pendulum of length 1 (angle q from the downward vertical) and a wall at
// x = sin(theta_wall): gap sin(theta_wall) - sin(q).
LagrangianSystem pendulum_with_wall(double theta_wall, double e) {
  LagrangianSystem p;
  p.dofs = 1;
  p.contacts = 1;
  p.mass = [](ConstVectorRef, MatrixRef M) { M(0, 0) = 1.0; };
  p.force = [](double, ConstVectorRef q, ConstVectorRef, VectorRef f) { f[0] = -g * std::sin(q[0]); };
  p.gaps = [d = std::sin(theta_wall)](ConstVectorRef q, VectorRef gap) { gap[0] = d - std::sin(q[0]); };
  p.gradients = [](ConstVectorRef q, MatrixRef W) { W(0, 0) = -std::cos(q[0]); };
  p.restitution = Vector::Constant(1, e);
  p.contact_names = {"wall"};
  return p;
}

// The reference: the first time the free pendulum from (theta0, 0) reaches theta_wall, by RK4 with
// a tiny step and a bisection of the last step (no library code).
double reference_impact_time(double theta0, double theta_wall) {
  const auto rhs = [](double th, double w, double& dth, double& dw) { dth = w, dw = -g * std::sin(th); };
  const auto rk4 = [&](double& th, double& w, double dt) {
    double k1t, k1w, k2t, k2w, k3t, k3w, k4t, k4w;
    rhs(th, w, k1t, k1w);
    rhs(th + 0.5 * dt * k1t, w + 0.5 * dt * k1w, k2t, k2w);
    rhs(th + 0.5 * dt * k2t, w + 0.5 * dt * k2w, k3t, k3w);
    rhs(th + dt * k3t, w + dt * k3w, k4t, k4w);
    th += dt / 6.0 * (k1t + 2 * k2t + 2 * k3t + k4t);
    w += dt / 6.0 * (k1w + 2 * k2w + 2 * k3w + k4w);
  };
  double th = theta0, w = 0.0, t = 0.0;
  const double dt = 1e-5;
  for (;;) {
    double th1 = th, w1 = w;
    rk4(th1, w1, dt);
    if (th1 >= theta_wall) {
      double lo = 0.0, hi = dt;
      for (int i = 0; i < 60; ++i) {
        const double mid = 0.5 * (lo + hi);
        double thm = th, wm = w;
        rk4(thm, wm, mid);
        (thm >= theta_wall ? hi : lo) = mid;
      }
      return t + hi;
    }
    th = th1, w = w1, t += dt;
  }
}

struct Run {
  HybridArc arc;
  MoreauJeanSummary summary;
  MoreauJeanState state;
};

template <class System>
Run run(const System& system, MoreauJeanState state, double h, double t_end) {
  MoreauJeanOptions options;
  options.h = h;
  options.t_end = t_end;
  Run r;
  r.state = std::move(state);
  r.summary = simulate_moreau_jean(system, r.state, options, r.arc);
  return r;
}

}  // namespace

TEST_CASE("Lagrangian Moreau-Jean: the linear description as a Lagrangian system takes the linear stepper's steps", "[moreau_jean][lagrangian]") {
  // No damping and no stiffness, where the two schemes are the same formulas: the ball, and the
  // touching cradle of 5 (coupled contacts).
  for (const models::MechanicalModel& m : {models::ball_on_floor({.restitution = 0.8}), models::newton_cradle({.gap = 0.0})}) {
    INFO(m.name);
    const LagrangianSystem view = lagrangian_view(m.system, m.input);
    const Run linear = run(m.system, make_moreau_jean_state(m.system, m.q0, m.v0), 1e-3, 2.0);
    const Run nonlinear = run(view, make_moreau_jean_state(view, m.q0, m.v0), 1e-3, 2.0);
    REQUIRE(linear.summary.ok());
    REQUIRE(nonlinear.summary.ok());
    REQUIRE(nonlinear.arc.events().size() == linear.arc.events().size());
    for (std::size_t e = 0; e < linear.arc.events().size(); ++e) {
      CHECK(nonlinear.arc.event_time(e) == linear.arc.event_time(e));
      CHECK(nonlinear.arc.event_label(e) == linear.arc.event_label(e));
    }
    CHECK((nonlinear.state.q - linear.state.q).cwiseAbs().maxCoeff() <= 1e-12);
    CHECK((nonlinear.state.v - linear.state.v).cwiseAbs().maxCoeff() <= 1e-12);
  }
  // With friction too: the rolling disk, its tangent carried by lagrangian_view.
  {
    const models::MechanicalModel disk = models::rolling_disk();
    const LagrangianSystem view = lagrangian_view(disk.system);
    REQUIRE(view.tangents);
    const Run linear = run(disk.system, make_moreau_jean_state(disk.system, disk.q0, disk.v0), 1e-3, 0.5);
    const Run nonlinear = run(view, make_moreau_jean_state(view, disk.q0, disk.v0), 1e-3, 0.5);
    REQUIRE(nonlinear.summary.ok());
    REQUIRE(nonlinear.arc.events().size() == linear.arc.events().size());
    for (std::size_t e = 0; e < linear.arc.events().size(); ++e) {
      CHECK(nonlinear.arc.event_time(e) == linear.arc.event_time(e));
      CHECK(nonlinear.arc.event_label(e) == linear.arc.event_label(e));
    }
    CHECK((nonlinear.state.v - linear.state.v).cwiseAbs().maxCoeff() <= 1e-12);
  }
  // With stiffness the linear scheme is implicit in K and the Lagrangian one explicit in f: both
  // first order, they agree to O(h) on the impact oscillator's first impacts.
  const models::MechanicalModel osc = models::impact_oscillator({.omega = 2.5});
  const LagrangianSystem view = lagrangian_view(osc.system, osc.input);
  const Run linear = run(osc.system, make_moreau_jean_state(osc.system, osc.q0, osc.v0, 0.0, osc.input, osc.input_time_scale), 1e-4, 20.0);
  const Run nonlinear = run(view, make_moreau_jean_state(view, osc.q0, osc.v0), 1e-4, 20.0);
  REQUIRE(linear.summary.ok());
  REQUIRE(nonlinear.summary.ok());
  CHECK(std::abs(nonlinear.state.q[0] - linear.state.q[0]) < 1e-2);
  CHECK(std::abs(nonlinear.summary.impacts - linear.summary.impacts) <= 1);
}

TEST_CASE("Lagrangian Moreau-Jean: a pendulum strikes a wall at the reference time and speed, first order", "[moreau_jean][lagrangian]") {
  const double theta0 = -0.8, theta_wall = 0.3, e = 0.7;
  const LagrangianSystem p = pendulum_with_wall(theta_wall, e);
  const double t_impact = reference_impact_time(theta0, theta_wall);
  // Energy: the speed at the wall is sqrt(2 g (cos(theta_wall) - cos(theta0))).
  const double w_impact = std::sqrt(2.0 * g * (std::cos(theta_wall) - std::cos(theta0)));
  double previous_error = 0.0;
  for (const double h : {1e-3, 2.5e-4}) {
    INFO("h = " << h);
    const Run r = run(p, make_moreau_jean_state(p, Vector::Constant(1, theta0), Vector::Zero(1)), h, t_impact + 0.05);
    REQUIRE(r.summary.ok());
    REQUIRE(r.summary.impacts == 1);
    std::size_t impact = 0;
    while (r.arc.event_label(impact) != "impact") ++impact;
    const double time_error = std::abs(r.arc.event_time(impact) - t_impact);
    const double speed_error = std::abs(r.arc.state_before(impact)[1] - w_impact);
    INFO("impact at " << r.arc.event_time(impact) << " (reference " << t_impact << "), speed " << r.arc.state_before(impact)[1] << " ("
                      << w_impact << ")");
    CHECK(time_error <= 2.0 * h);
    CHECK(speed_error <= 5.0 * h);
    // Newton's law on the wall's gap: omega+ = -e omega- (the gradient is -cos(q), one dof).
    CHECK(r.arc.state_after(impact)[1] == Approx(-e * r.arc.state_before(impact)[1]).epsilon(1e-12));
    // The gap itself, not its linearisation, is what min_gap reports: penetration O(h).
    CHECK(r.summary.min_gap > -2.0 * h * w_impact);
    if (previous_error > 0.0) CHECK(time_error + speed_error < previous_error / 2.0);
    previous_error = time_error + speed_error;
  }
}

TEST_CASE("Lagrangian Moreau-Jean: a double pendulum with its M(q) keeps its energy to second order", "[moreau_jean][lagrangian]") {
  // Absolute angles from the downward vertical, unit masses and lengths; the floor 3 below the
  // pivot is never reached (the contact stays free): the smooth scheme alone, on M(q).
  LagrangianSystem dp;
  dp.dofs = 2;
  dp.contacts = 1;
  dp.mass = [](ConstVectorRef q, MatrixRef M) {
    const double c = std::cos(q[0] - q[1]);
    M << 2.0, c, c, 1.0;
  };
  dp.force = [](double, ConstVectorRef q, ConstVectorRef v, VectorRef f) {
    const double s = std::sin(q[0] - q[1]);
    f[0] = -s * v[1] * v[1] - 2.0 * g * std::sin(q[0]);
    f[1] = s * v[0] * v[0] - g * std::sin(q[1]);
  };
  dp.gaps = [](ConstVectorRef q, VectorRef gap) { gap[0] = 3.0 - std::cos(q[0]) - std::cos(q[1]); };
  dp.gradients = [](ConstVectorRef q, MatrixRef W) { W << std::sin(q[0]), std::sin(q[1]); };
  dp.restitution = Vector::Constant(1, 1.0);
  const auto energy = [&](const Vector& q, const Vector& v) { return dp.kinetic_energy(q, v) - 2.0 * g * std::cos(q[0]) - g * std::cos(q[1]); };
  const Vector q0 = (Vector(2) << 1.0, -0.5).finished(), v0 = Vector::Zero(2);
  double drift[2];
  int k = 0;
  for (const double h : {1e-3, 5e-4}) {
    const Run r = run(dp, make_moreau_jean_state(dp, q0, v0), h, 2.0);
    REQUIRE(r.summary.ok());
    CHECK(r.summary.impacts == 0);
    double worst = 0.0;
    for (std::size_t i = 0; i < r.arc.size(); ++i) {
      const auto x = r.arc.state(i);
      worst = std::max(worst, std::abs(energy(x.head(2), x.tail(2)) - energy(q0, v0)));
    }
    drift[k++] = worst;
  }
  INFO("energy drift " << drift[0] << ", " << drift[1] << " J");
  CHECK(drift[1] < drift[0] / 3.0);
  CHECK(drift[0] < 1e-2);
}

TEST_CASE("Lagrangian Moreau-Jean: malformed systems and states are refused with the function named", "[moreau_jean][lagrangian]") {
  LagrangianSystem p = pendulum_with_wall(0.3, 0.5);
  p.mass = nullptr;
  CHECK_THROWS_WITH(p.validate(), Catch::Contains("no mass function"));
  p = pendulum_with_wall(0.3, 0.5);
  p.mass = [](ConstVectorRef q, MatrixRef M) { M(0, 0) = q[0]; };  // not positive at q <= 0
  CHECK_THROWS_WITH(make_moreau_jean_state(p, Vector::Constant(1, -0.2), Vector::Zero(1)), Catch::Contains("not positive definite"));
  p = pendulum_with_wall(0.3, 0.5);
  p.force = [](double, ConstVectorRef, ConstVectorRef, VectorRef f) { f[0] = std::nan(""); };
  CHECK_THROWS_WITH(make_moreau_jean_state(p, Vector::Zero(1), Vector::Zero(1)), Catch::Contains("force(t, q, v) is not finite"));
  p = pendulum_with_wall(0.3, 0.5);
  CHECK_THROWS_WITH(make_moreau_jean_state(p, Vector::Constant(1, 0.5), Vector::Zero(1)), Catch::Contains("penetrates contact wall"));
  CHECK_THROWS_AS(make_moreau_jean_state(p, Vector::Zero(2), Vector::Zero(2)), ArgumentError);
  p.restitution = Vector::Constant(1, 1.5);
  CHECK_THROWS_WITH(p.validate(), Catch::Contains("restitution of contact wall"));
  p = pendulum_with_wall(0.3, 0.5);
  p.friction = Vector::Constant(1, 0.2);
  CHECK_THROWS_WITH(p.validate(), Catch::Contains("no tangents function"));
}

TEST_CASE("Lagrangian Moreau-Jean: runs allocate the same whatever their length", "[moreau_jean][lagrangian][allocation]") {
  HYSIM_SKIP_UNLESS_COUNTING_ALLOCATIONS();
  const LagrangianSystem p = pendulum_with_wall(0.3, 0.0);
  const auto allocations = [&](double t_end) {
    MoreauJeanOptions options;
    options.h = 1.0 / 1024.0;
    options.record_every = 0;
    MoreauJeanStepper stepper(p, options);
    MoreauJeanState state = make_moreau_jean_state(p, Vector::Constant(1, -0.5), Vector::Zero(1));
    HybridArc arc({}, 2);
    arc.reserve(100, 100);
    stepper.advance_to(0.0, state, arc);
    const long before = test::heap_allocations();
    stepper.advance_to(t_end, state, arc);  // swings onto the wall and stays (e = 0)
    return test::heap_allocations() - before;
  };
  CHECK(allocations(2.0) == allocations(20.0));
}

TEST_CASE("Lagrangian Moreau-Jean: a mass matrix or force that fails mid-run ends the run with the function named", "[moreau_jean][lagrangian]") {
  // M(q) = 1 - q: positive while q < 1; the pendulum pushed from 0 at 3 rad/s passes q = 1.
  LagrangianSystem p = pendulum_with_wall(1.4, 0.5);
  p.mass = [](ConstVectorRef q, MatrixRef M) { M(0, 0) = 1.0 - q[0]; };
  p.force = nullptr;
  Run r = run(p, make_moreau_jean_state(p, Vector::Zero(1), Vector::Constant(1, 3.0)), 1e-3, 1.0);
  CHECK(r.summary.termination == Termination::solver_failure);
  CHECK_THAT(r.summary.message, Catch::Contains("M(q) is not positive definite"));
  CHECK(r.state.q[0] < 1.0);  // the state is the last good one
  // A force that turns NaN.
  p = pendulum_with_wall(1.4, 0.5);
  p.force = [](double t, ConstVectorRef, ConstVectorRef, VectorRef f) { f[0] = t > 0.5 ? std::nan("") : 0.0; };
  r = run(p, make_moreau_jean_state(p, Vector::Zero(1), Vector::Zero(1)), 1e-3, 1.0);
  CHECK(r.summary.termination == Termination::non_finite_state);
  CHECK_THAT(r.summary.message, Catch::Contains("the force f(t, q, v) is not finite"));
  CHECK(r.summary.t_final == Approx(0.5).margin(2e-3));
}
