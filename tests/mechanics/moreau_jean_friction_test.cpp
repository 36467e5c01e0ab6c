// Coulomb friction at contacts in Moreau–Jean (moreau_jean.hpp) against closed forms derived by
// hand: the rolling disk's slip-to-roll transition (time, speed, energy), a block's stopping
// time and distance, a pushed block sticking below mu m g and accelerating above it, and an
// oblique impact whose tangential impulse is bounded by mu P_N; the refusals.
#include <catch2/catch.hpp>

#include <cmath>

#include "../support/allocation_counter.hpp"
#include "hysim/core/errors.hpp"
#include "hysim/models/mechanical_model.hpp"
#include "hysim/solvers/impact_event_driven.hpp"
#include "hysim/solvers/moreau_jean.hpp"

using namespace hysim;

namespace {

struct Run {
  HybridArc arc;
  MoreauJeanSummary summary;
  MoreauJeanState state;
};

Run run(const LinearMechanicalSystem& system, const Vector& q0, const Vector& v0, double h, double t_end) {
  MoreauJeanOptions options;
  options.h = h;
  options.t_end = t_end;
  Run r;
  r.state = make_moreau_jean_state(system, q0, v0);
  r.summary = simulate_moreau_jean(system, r.state, options, r.arc);
  return r;
}

// A block of mass m on a floor: q = (x, y), gap y, tangent x; a horizontal force F.
LinearMechanicalSystem block(double m, double mu, double F, double g = 9.81) {
  LinearMechanicalSystem s;
  s.M = m * Matrix::Identity(2, 2);
  s.f0 = (Vector(2) << F, -m * g).finished();
  s.W = (Vector(2) << 0.0, 1.0).finished();
  s.g0 = Vector::Zero(1);
  s.restitution = Vector::Zero(1);
  s.friction = Vector::Constant(1, mu);
  s.Wt = (Vector(2) << 1.0, 0.0).finished();
  s.contact_names = {"floor"};
  return s;
}

double event_time(const HybridArc& arc, const std::string& label) {
  for (std::size_t e = 0; e < arc.events().size(); ++e)
    if (arc.event_label(e) == label) return arc.event_time(e);
  return std::nan("");
}

}  // namespace

TEST_CASE("Friction: a disk launched sliding rolls from t = v0 / (3 mu g) at 2 v0 / 3, losing m v0^2 / 6", "[moreau_jean][friction]") {
  const models::RollingDiskParameters p;  // r = 0.1 m, m = 1 kg, mu = 0.3, v0 = 2 m/s
  const models::MechanicalModel disk = models::rolling_disk(p);
  const double t_roll = p.v0 / (3.0 * p.mu * p.gravity);
  for (const double h : {1e-3, 1e-4}) {
    INFO("h = " << h);
    const Run r = run(disk.system, disk.q0, disk.v0, h, 1.0);
    REQUIRE(r.summary.ok());
    // Slipping from the first step, rolling from the step that reaches t_roll.
    REQUIRE(r.arc.events().size() == 2);
    CHECK(r.arc.event_label(0) == "free->slip");
    CHECK(r.arc.event_label(1) == "slip->contact");
    CHECK(std::abs(r.arc.event_time(1) - t_roll) <= 1.01 * h);
    // Friction acts at the contact point: the angular momentum about it, m r x' + I phi', is kept
    // by every impulse, so the rolling speed is exact whatever h.
    CHECK(r.state.v[0] == Approx(2.0 * p.v0 / 3.0).epsilon(1e-12));
    CHECK(r.state.v[0] - p.radius * r.state.v[2] == Approx(0.0).margin(1e-12));
    CHECK(r.state.q[1] == 0.0);
    CHECK(r.state.v[1] == 0.0);
    const double lost = disk.system.energy(disk.q0, disk.v0) - disk.system.energy(r.state.q, r.state.v);
    CHECK(lost == Approx(p.mass * p.v0 * p.v0 / 6.0).epsilon(1e-10));
    // The energy never increases from sample to sample (friction only dissipates).
    for (std::size_t i = 1; i < r.arc.size(); ++i) {
      const auto x0 = r.arc.state(i - 1), x1 = r.arc.state(i);
      CHECK(disk.system.energy(x1.head(3), x1.tail(3)) <= disk.system.energy(x0.head(3), x0.tail(3)) + 1e-12);
    }
    // The distance: x(t_roll) = v0 t - mu g t^2 / 2, then 2 v0 / 3 per second (first order in h).
    const double x_end = p.v0 * t_roll - 0.5 * p.mu * p.gravity * t_roll * t_roll + 2.0 * p.v0 / 3.0 * (1.0 - t_roll);
    CHECK(std::abs(r.state.q[0] - x_end) <= 2.0 * p.v0 * h);
  }
}

TEST_CASE("Friction: a sliding block stops at t = v0 / (mu g) after v0^2 / (2 mu g), then stays", "[moreau_jean][friction]") {
  const double mu = 0.5, v0 = 3.0, g = 9.81, h = 1e-4;
  const LinearMechanicalSystem s = block(2.0, mu, 0.0, g);
  const Run r = run(s, Vector::Zero(2), (Vector(2) << v0, 0.0).finished(), h, 1.5);
  REQUIRE(r.summary.ok());
  CHECK(std::abs(event_time(r.arc, "slip->contact") - v0 / (mu * g)) <= 1.01 * h);
  CHECK(std::abs(r.state.q[0] - v0 * v0 / (2.0 * mu * g)) <= v0 * h);
  CHECK(r.state.v[0] == 0.0);  // at rest exactly once stuck
  CHECK(r.state.v[1] == 0.0);
  CHECK(r.arc.mode_name(r.arc.size() - 1) == "contact");
}

TEST_CASE("Friction: a block pushed below mu m g stays put, above it accelerates at F / m - mu g", "[moreau_jean][friction]") {
  const double m = 2.0, mu = 0.4, g = 9.81;
  const double limit = mu * m * g;
  const Run stuck = run(block(m, mu, 0.9 * limit, g), Vector::Zero(2), Vector::Zero(2), 1e-3, 2.0);
  REQUIRE(stuck.summary.ok());
  CHECK(stuck.state.q[0] == 0.0);
  CHECK(stuck.state.v[0] == 0.0);
  CHECK(stuck.arc.mode_name(stuck.arc.size() - 1) == "contact");
  const double F = 1.5 * limit;
  const Run sliding = run(block(m, mu, F, g), Vector::Zero(2), Vector::Zero(2), 1e-3, 2.0);
  REQUIRE(sliding.summary.ok());
  CHECK(sliding.state.v[0] == Approx((F / m - mu * g) * 2.0).epsilon(1e-12));
  CHECK(sliding.arc.mode_name(sliding.arc.size() - 1) == "slip");
}

TEST_CASE("Friction: an oblique impact's tangential impulse is at most mu P_N", "[moreau_jean][friction]") {
  // A point mass dropped from 1 m with vx = 5 m/s on a floor with e = 0.5: the normal impulse
  // is m (1 + e) V, V = sqrt(2 g h0), so vx drops by mu (1 + e) V while that is below vx, and
  // to 0 (the contact sticks through the impact) otherwise.
  const double g = 9.81, e = 0.5, V = std::sqrt(2.0 * g * 1.0), h = 1e-4;
  for (const double mu : {0.2, 2.0}) {
    INFO("mu = " << mu);
    LinearMechanicalSystem s = block(1.0, mu, 0.0, g);
    s.restitution = Vector::Constant(1, e);
    const double t_impact = std::sqrt(2.0 / g);
    const Run r = run(s, (Vector(2) << 0.0, 1.0).finished(), (Vector(2) << 5.0, 0.0).finished(), h, t_impact + 0.1);
    REQUIRE(r.summary.ok());
    REQUIRE(r.summary.impacts == 1);
    const double expected = std::max(0.0, 5.0 - mu * (1.0 + e) * V);
    // One step carries the impact and h of gravity: the normal impulse is off by up to 2 m g h.
    CHECK(std::abs(r.state.v[0] - expected) <= 2.0 * mu * g * h + 1e-12);
    CHECK(r.state.v[1] == Approx(e * V - g * (r.state.t - t_impact)).margin(2.0 * g * h));
  }
}

TEST_CASE("Friction: malformed friction data is refused, and the event-driven solver refuses friction", "[moreau_jean][friction]") {
  LinearMechanicalSystem s = block(1.0, 0.3, 0.0);
  s.friction[0] = -0.1;
  CHECK_THROWS_WITH(s.validate(), Catch::Contains("friction coefficient of contact floor must be finite and >= 0"));
  s = block(1.0, 0.3, 0.0);
  s.Wt = Matrix();
  CHECK_THROWS_WITH(s.validate(), Catch::Contains("Wt is 0x0 but must be 2x1"));
  s = block(1.0, 0.3, 0.0);
  s.Wt.setZero();
  CHECK_THROWS_WITH(s.validate(), Catch::Contains("its tangential direction) is zero"));
  s = block(1.0, 0.3, 0.0);
  s.friction = Vector::Constant(2, 0.3);
  CHECK_THROWS_WITH(s.validate(), Catch::Contains("friction has 2 entries"));
  EventDrivenOptions options;
  CHECK_THROWS_WITH(ImpactEventDriven(block(1.0, 0.3, 0.0), options), Catch::Contains("Coulomb friction") && Catch::Contains("Moreau-Jean"));
  // mu = 0 everywhere is frictionless: the event-driven solver takes it.
  CHECK_NOTHROW(ImpactEventDriven(block(1.0, 0.0, 0.0), options));
}

TEST_CASE("Friction: Moreau-Jean runs with friction allocate the same whatever their length", "[moreau_jean][friction][allocation]") {
  HYSIM_SKIP_UNLESS_COUNTING_ALLOCATIONS();
  const models::MechanicalModel disk = models::rolling_disk();
  const auto allocations = [&](double t_end) {
    MoreauJeanOptions options;
    options.h = 1.0 / 1024.0;
    options.record_every = 0;
    MoreauJeanStepper stepper(disk.system, options);
    MoreauJeanState state = make_moreau_jean_state(disk.system, disk.q0, disk.v0);
    HybridArc arc({}, disk.system.state_dim());
    arc.reserve(100, 100);
    stepper.advance_to(0.0, state, arc);
    const long before = test::heap_allocations();
    stepper.advance_to(t_end, state, arc);
    return test::heap_allocations() - before;
  };
  CHECK(allocations(1.0) == allocations(10.0));
}
