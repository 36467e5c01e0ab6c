// Event-driven impacts (ImpactEventDriven) against independent computations: the ball's impact
// times and accumulation time in closed form (bouncing_ball_impact_time, bouncing_ball_zeno_time),
// the impact oscillator's period-one orbit (impact_oscillator_period_one_orbits), Newton's cradle
// with gaps (the sequential result) and without (the simultaneous law, as Moreau–Jean gives it).
#include <catch2/catch.hpp>

#include <cmath>

#include "hysim/core/errors.hpp"
#include "hysim/models/bouncing_ball.hpp"
#include "hysim/models/mechanical_model.hpp"
#include "hysim/solvers/impact_event_driven.hpp"
#include "hysim/solvers/moreau_jean.hpp"

using namespace hysim;

namespace {

EventDrivenOptions precise(double t_end) {
  EventDrivenOptions options;
  options.t_end = t_end;
  options.rtol = 1e-10;
  options.atol = 1e-14;
  return options;
}

}  // namespace

TEST_CASE("impact event-driven ball: impacts at the closed form, t_inf within 1e-9 in under 60 events, then h = 0 and v = 0 exactly",
          "[impact_event_driven][ball]") {
  const models::MechanicalModel ball = models::ball_on_floor({.gravity = 9.81, .restitution = 0.9, .h0 = 1.0});
  const models::BouncingBallParameters closed{.gravity = 9.81, .restitution = 0.9};
  ImpactEventDriven solver(ball.system, precise(12.0));
  ImpactState state = solver.make_state(ball.q0, ball.v0);
  HybridArc arc;
  const EventDrivenSummary summary = solver.run(state, arc);
  REQUIRE(summary.ok());
  int k = 0;
  double worst = 0.0;
  for (std::size_t i = 0; i < arc.events().size(); ++i) {
    if (arc.event_label(i) != "impact") continue;
    ++k;
    worst = std::max(worst, std::abs(arc.event_time(i) - models::bouncing_ball_impact_time(closed, 1.0, k)));
    // Newton's law at each impact: v+ = -e v-, at h = 0.
    CHECK(arc.state_after(i)[1] == Approx(-0.9 * arc.state_before(i)[1]).epsilon(1e-12));
    CHECK(arc.state_after(i)[0] == 0.0);
  }
  INFO(k << " impacts, largest impact time error " << worst);
  CHECK(worst < 1e-9);
  REQUIRE(solver.accumulations().size() == 1);
  const ZenoAccumulation& z = solver.accumulations().front();
  const double t_inf = models::bouncing_ball_zeno_time(closed, 1.0);
  INFO("t_inf " << z.t_inf << " against " << t_inf << ", " << arc.events().size() << " events");
  CHECK(std::abs(z.t_inf - t_inf) < 1e-9);
  CHECK(arc.events().size() < 60);
  CHECK(z.impacts == k);
  CHECK(z.ratio == Approx(0.9).epsilon(1e-8));
  CHECK(z.skipped_height <= 1e-5);
  // The last event is the move to persistent contact at t_inf; after it the ball is at rest, exactly.
  CHECK(arc.event_label(arc.events().size() - 1) == "free->contact");
  CHECK(arc.event_time(arc.events().size() - 1) == z.t_inf);
  CHECK(state.phases[0] == ContactPhase::contact);
  CHECK(state.q[0] == 0.0);
  CHECK(state.v[0] == 0.0);
  // No sample was written inside the skipped bounces.
  for (std::size_t i = 0; i < arc.size(); ++i) CHECK_FALSE((arc.time(i) > z.t_last_impact && arc.time(i) < z.t_inf));
}

TEST_CASE("impact event-driven ball: with completion off the run stops at Zeno, saying so", "[impact_event_driven][ball]") {
  const models::MechanicalModel ball = models::ball_on_floor();
  ImpactEventDriven solver(ball.system, precise(12.0), ImpactOptions{.complete_zeno = false});
  ImpactState state = solver.make_state(ball.q0, ball.v0);
  HybridArc arc;
  const EventDrivenSummary summary = solver.run(state, arc);
  CHECK(summary.termination == Termination::zeno);
  CHECK_THAT(summary.message, Catch::Contains("Zeno behaviour") && Catch::Contains("tighten rtol and atol"));
  CHECK(summary.t_final < models::bouncing_ball_zeno_time({.restitution = 0.9}, 1.0));
  CHECK(solver.accumulations().empty());
}

TEST_CASE("impact event-driven oscillator: from rest on the stop to the period-one orbit, to 1e-9", "[impact_event_driven][impact_oscillator]") {
  for (double omega : {2.5, 1.5}) {
    const models::ImpactOscillatorParameters p{.omega = omega, .r = 0.8, .sigma = 0.0};
    models::ImpactOscillatorOrbit orbit;
    for (const auto& o : models::impact_oscillator_period_one_orbits(p))
      if (o.stable) orbit = o;
    REQUIRE(orbit.stable);
    const double T = 2.0 * M_PI / omega;
    const models::MechanicalModel m = models::impact_oscillator(p);
    EventDrivenOptions options = precise(150 * T);  // the transient decays as 0.8 per period: 3e-15 after 150
    options.rtol = 1e-12;
    ImpactEventDriven solver(m.system, options);
    ImpactState state = solver.make_state(m.q0, m.v0, 0.0, m.input, m.input_time_scale);
    REQUIRE(state.phases[0] == ContactPhase::contact);  // held on the stop by cos(omega t) > 0
    HybridArc arc;
    REQUIRE(solver.run(state, arc).ok());
    INFO("omega = " << omega);
    REQUIRE(arc.events().size() > 100);
    CHECK(arc.event_label(0) == "contact->free");
    CHECK(arc.event_time(0) == Approx(M_PI / (2.0 * omega)).epsilon(1e-12));
    const std::size_t last = arc.events().size() - 1;
    REQUIRE(arc.event_label(last) == "impact");
    INFO("impact phase " << std::fmod(arc.event_time(last), T) << " against " << orbit.phase << ", velocity " << arc.state_before(last)[1]
                         << " against " << orbit.V);
    CHECK(std::abs(std::fmod(arc.event_time(last), T) - orbit.phase) < 1e-9);
    CHECK(std::abs(arc.state_before(last)[1] - orbit.V) < 1e-9);
    CHECK(arc.event_time(last) - arc.event_time(last - 1) == Approx(T).epsilon(1e-11));
  }
}

TEST_CASE("impact event-driven cradle: the sequential result with gaps, the simultaneous law without, as Moreau-Jean", "[impact_event_driven][cradle]") {
  for (int balls : {3, 5}) {
    for (double gap : {1e-3, 0.0}) {
      INFO(balls << " balls, gap " << gap);
      const models::MechanicalModel m = models::newton_cradle({.balls = balls, .gap = gap, .restitution = 1.0, .v0 = 1.0});
      ImpactEventDriven solver(m.system, precise(0.1));
      ImpactState state = solver.make_state(m.q0, m.v0);
      HybridArc arc;
      REQUIRE(solver.run(state, arc).ok());
      CHECK(state.v.sum() == Approx(1.0).epsilon(1e-14));
      CHECK(0.5 * state.v.squaredNorm() == Approx(0.5).epsilon(1e-13));
      MoreauJeanState mj = make_moreau_jean_state(m.system, m.q0, m.v0);
      MoreauJeanOptions mj_options;
      mj_options.h = 1e-5;
      mj_options.t_end = 0.1;
      HybridArc mj_arc;
      REQUIRE(simulate_moreau_jean(m.system, mj, mj_options, mj_arc).ok());
      if (gap > 0.0) {
        CHECK(state.v[balls - 1] == Approx(1.0).margin(1e-12));
        CHECK(state.v.head(balls - 1).cwiseAbs().maxCoeff() < 1e-12);
        CHECK(solver.impacts() == balls - 1);
      }
      // Both paradigms solve the same impact problems: the same final velocities.
      CHECK((state.v - mj.v).cwiseAbs().maxCoeff() < 1e-10);
    }
  }
}

TEST_CASE("impact event-driven: refusals and the safety net", "[impact_event_driven][errors]") {
  const models::MechanicalModel ball = models::ball_on_floor();
  EventDrivenOptions refused;
  refused.event_time_tolerance = 1e-6;
  CHECK_THROWS_WITH(ImpactEventDriven(ball.system, refused), Catch::Contains("event_time_tolerance"));
  CHECK_THROWS_WITH(ImpactEventDriven(ball.system, EventDrivenOptions{}, ImpactOptions{.zeno_impacts = 2}), Catch::Contains("zeno_impacts must be >= 4"));
  ImpactEventDriven solver(ball.system, EventDrivenOptions{});
  CHECK_THROWS_WITH(solver.make_state(Vector::Constant(1, -0.5), Vector::Zero(1)), Catch::Contains("penetrates contact floor"));
  CHECK_THROWS_WITH(solver.make_state(Vector::Zero(2), Vector::Zero(1)), Catch::Contains("1 dofs"));
  // A ball started on the floor at rest is held from the start, and stays.
  ImpactState resting = solver.make_state(Vector::Zero(1), Vector::Zero(1));
  CHECK(resting.phases[0] == ContactPhase::contact);
  HybridArc arc;
  REQUIRE(solver.run(resting, arc).ok());
  CHECK(resting.q[0] == 0.0);
  CHECK(resting.v[0] == 0.0);
  CHECK(arc.events().empty());
}

TEST_CASE("impact event-driven: a held contact's force that dips below zero inside one step is found by the in-step scan",
          "[impact_event_driven][scan]") {
  // A ball resting on the floor pushed up by 12 sin(t)^4 > g for 0.63 s from t = 1.256: with
  // steps up to the declared time scale of 1 s, CVODE's step ends can both show a positive force.
  LinearMechanicalSystem ball = models::ball_on_floor().system;
  ball.F = Matrix::Identity(1, 1);
  const auto push = [](double t, VectorRef u) {
    const double s = std::max(0.0, std::sin(t));
    u[0] = 12.0 * s * s * s * s;
  };
  const double lift_off = std::asin(std::pow(9.81 / 12.0, 0.25));
  for (int checks : {4, 0}) {
    EventDrivenOptions options = precise(3.0);
    options.interior_guard_checks = checks;
    ImpactEventDriven solver(ball, options);
    ImpactState state = solver.make_state(Vector::Zero(1), Vector::Zero(1), 0.0, push, 1.0);
    HybridArc arc;
    const EventDrivenSummary summary = solver.run(state, arc);
    REQUIRE(summary.ok());
    INFO(checks << " interior checks: " << arc.events().size() << " events");
    if (checks > 0) {
      REQUIRE(!arc.events().empty());
      CHECK(arc.event_label(0) == "contact->free");
      CHECK(arc.event_time(0) == Approx(lift_off).epsilon(1e-9));
    } else {
      // Without the scan the push is stepped over (what the scan is for): the ball never leaves.
      CHECK(arc.events().empty());
    }
  }
}
