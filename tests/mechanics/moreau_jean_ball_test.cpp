// Moreau–Jean on the ball on the floor, against the closed form of its impacts
// (bouncing_ball_impact_time, bouncing_ball_zeno_time): the scheme passes the accumulation of
// impacts at t_inf and the ball rests; energy never increases; penetration is O(h).
#include <catch2/catch.hpp>

#include "hysim/core/errors.hpp"
#include "hysim/models/bouncing_ball.hpp"
#include "hysim/models/mechanical_model.hpp"
#include "hysim/solvers/moreau_jean.hpp"

using namespace hysim;

namespace {

struct BallRun {
  HybridArc arc;
  MoreauJeanSummary summary;
  MoreauJeanState state;
};

BallRun run_ball(double h, double t_end, double e = 0.9, int record_every = 1, MoreauJeanLaw law = MoreauJeanLaw::dissipative) {
  const models::MechanicalModel ball = models::ball_on_floor({.gravity = 9.81, .restitution = e, .h0 = 1.0});
  BallRun run;
  run.state = make_moreau_jean_state(ball.system, ball.q0, ball.v0);
  MoreauJeanOptions options;
  options.h = h;
  options.t_end = t_end;
  options.record_every = record_every;
  options.law = law;
  run.summary = simulate_moreau_jean(ball.system, run.state, options, run.arc);
  return run;
}

std::vector<double> impact_times(const HybridArc& arc) {
  std::vector<double> impacts;
  for (std::size_t i = 0; i < arc.events().size(); ++i)
    if (arc.event_label(i) == "impact") impacts.push_back(arc.event_time(i));
  return impacts;
}

// The step-end states of a run: every sample except the x- of an event (q_{k+1}, v_k), which
// pairs the position after the step with the velocity before it.
std::vector<std::size_t> step_end_samples(const HybridArc& arc) {
  std::vector<std::size_t> kept;
  for (std::size_t i = 0; i < arc.size(); ++i) {
    const bool event_before = i + 1 < arc.size() && arc.time(i + 1) == arc.time(i) && arc.jump_index(i + 1) == arc.jump_index(i) + 1;
    if (!event_before) kept.push_back(i);
  }
  return kept;
}

}  // namespace

TEST_CASE("Moreau-Jean ball: impact times converge at first order to the closed form, then the ball rests past t_inf",
          "[moreau_jean][ball]") {
  const models::BouncingBallParameters closed{.gravity = 9.81, .restitution = 0.9};
  const double t_inf = models::bouncing_ball_zeno_time(closed, 1.0);
  double previous_error = 0.0, first_settle = 0.0, last_settle = 0.0;
  for (double h : {1e-3, 1e-4, 1e-5}) {
    INFO("h = " << h);
    BallRun run = run_ball(h, 11.0, 0.9, 0);  // t_inf = 8.58; 11 s is a whole number of steps
    REQUIRE(run.summary.ok());
    const std::vector<double> impacts = impact_times(run.arc);
    REQUIRE(impacts.size() >= 10);
    // The step holding an impact starts at most h / 2 before it (the activation rule g + h U / 2
    // <= 0) and the event is reported at its end, so an impact is recorded up to 3 h / 2 late,
    // and the shift carries over to the flights after it: impact k is at most 3 k h / 2 off.
    double error = 0.0;
    for (int k = 1; k <= 10; ++k) {
      const double e_k = std::abs(impacts[static_cast<std::size_t>(k - 1)] - models::bouncing_ball_impact_time(closed, 1.0, k));
      INFO("impact " << k << " off by " << e_k);
      CHECK(e_k <= 1.5 * k * h);
      error = std::max(error, e_k);
    }
    if (previous_error > 0.0) CHECK(previous_error / error > 5.0);  // first order: 10 for h / 10
    previous_error = error;
    // Zeno is passed: the last event is the move to persistent contact, after t_inf by O(h) (the
    // last bounces inside the O(h) penetration; measured 53 h, 116 h and 91 h at h = 1e-3, 1e-4,
    // 1e-5: first order, not monotonically), and the run reached its end with the ball resting,
    // its impulse the weight over one step.
    REQUIRE(!run.arc.events().empty());
    CHECK(run.arc.event_label(run.arc.events().size() - 1) == "free->contact");
    const double settled = run.arc.event_time(run.arc.events().size() - 1);
    INFO("persistent contact from t = " << settled << ", t_inf = " << t_inf);
    CHECK(settled > t_inf);
    CHECK(settled - t_inf < 200 * h);
    if (first_settle == 0.0) first_settle = settled - t_inf;
    last_settle = settled - t_inf;
    CHECK(run.state.phases[0] == ContactPhase::contact);
    CHECK(run.state.v[0] == 0.0);  // exactly: the floor's gap is along one coordinate
    CHECK(run.state.q[0] <= 0.0);
    // (the last step lands on t_end: h to within the rounding of t_start + k h)
    CHECK(run.state.impulse[0] == Approx(9.81 * h).epsilon(1e-9));
    CHECK(run.summary.impacts == static_cast<long>(impacts.size()));
  }
  CHECK(first_settle / last_settle > 20.0);  // two decades of h: at least 20 of the ideal 100
}

// The largest energy rise from one step to the next.
double largest_energy_rise(const BallRun& run, const LinearMechanicalSystem& system) {
  double previous = INFINITY, worst_rise = -INFINITY;
  for (std::size_t i : step_end_samples(run.arc)) {
    const auto x = run.arc.state(i);
    const double E = system.energy(x.head(1), x.tail(1));
    worst_rise = std::max(worst_rise, E - previous);
    previous = E;
  }
  return worst_rise;
}

TEST_CASE("Moreau-Jean ball: the energy never increases from step to step, and Newton's law on separating contacts does gain",
          "[moreau_jean][ball]") {
  for (double e : {0.0, 0.5, 0.9, 1.0}) {
    const BallRun run = run_ball(1e-3, 12.0, e);
    REQUIRE(run.summary.ok());
    const double rise = largest_energy_rise(run, models::ball_on_floor({.restitution = e}).system);
    INFO("e = " << e << ", largest rise between steps " << rise);
    CHECK(rise <= 1e-12 * 9.81);
  }
  // The same runs under the plain Newton law (Siconos' scheme): a contact active while it
  // separates gets positive work P (1 - e) U_k / 2 in the micro-bounces near rest.
  const BallRun newton = run_ball(1e-3, 12.0, 0.5, 1, MoreauJeanLaw::newton);
  REQUIRE(newton.summary.ok());
  const double rise = largest_energy_rise(newton, models::ball_on_floor({.restitution = 0.5}).system);
  INFO("Newton's law, e = 0.5: largest rise " << rise);
  CHECK(rise > 1e-7);
}

TEST_CASE("Moreau-Jean ball: penetration is O(h), within the bound the activation rule gives", "[moreau_jean][ball]") {
  // A contact activates once g + h U / 2 <= 0, so a ball at speed V enters a step at most h V / 2
  // deep, and the impact step's position update, q + h (v_k + v_{k+1}) / 2 with v_{k+1} = -e v_k,
  // goes (1 - e) h V / 2 deeper: depth <= (2 - e) h V / 2, V = sqrt(2 g h0) the fastest impact.
  const double e = 0.9, V = std::sqrt(2.0 * 9.81 * 1.0);
  for (double h : {1e-3, 1e-4, 1e-5}) {
    const BallRun run = run_ball(h, 10.0, e, 0);
    REQUIRE(run.summary.ok());
    const double depth = -run.summary.min_gap;
    INFO("h = " << h << ": deepest penetration " << depth << " = " << depth / (h * V) << " h V");
    CHECK(depth > 0.0);
    CHECK(depth <= (2.0 - e) * h * V / 2.0 * (1.0 + 1e-9));
  }
}

TEST_CASE("Moreau-Jean refuses bad options, states and systems with messages", "[moreau_jean][errors]") {
  const models::MechanicalModel ball = models::ball_on_floor();
  MoreauJeanOptions bad;
  bad.h = -1.0;
  bad.theta = 0.2;
  bad.gamma = 2.0;
  try {
    MoreauJeanStepper stepper(ball.system, bad);
    FAIL("accepted");
  } catch (const ArgumentError& e) {
    const std::string m = e.what();
    CHECK_THAT(m, Catch::Contains("h must be finite and > 0") && Catch::Contains("theta must be in [0.5, 1]") &&
                      Catch::Contains("gamma must be in [0, 1]"));
  }
  CHECK_THROWS_WITH(make_moreau_jean_state(ball.system, Vector::Constant(1, -0.1), Vector::Zero(1)),
                    Catch::Contains("penetrates contact floor"));
  CHECK_THROWS_WITH(make_moreau_jean_state(ball.system, Vector::Constant(2, 1.0), Vector::Zero(1)), Catch::Contains("1 dofs"));
  CHECK_THROWS_WITH(make_moreau_jean_state(ball.system, Vector::Constant(1, std::nan("")), Vector::Zero(1)),
                    Catch::Contains("must be finite"));
  LinearMechanicalSystem s = ball.system;
  s.M(0, 0) = -1.0;
  CHECK_THROWS_WITH(s.validate(), Catch::Contains("M must be symmetric positive definite"));
  s = ball.system;
  s.restitution[0] = 1.5;
  CHECK_THROWS_WITH(s.validate(), Catch::Contains("restitution of contact floor must be in [0, 1]"));
  s = ball.system;
  s.W(0, 0) = 0.0;
  CHECK_THROWS_WITH(s.validate(), Catch::Contains("column 0 of W is zero"));
  s = ball.system;
  s.g0 = Vector::Zero(2);
  CHECK_THROWS_WITH(s.validate(), Catch::Contains("g0 has 2 entries but W has 1 columns"));
  s = ball.system;
  s.K = Matrix::Constant(1, 1, -2.0);
  CHECK_THROWS_WITH(s.validate(), Catch::Contains("K must be symmetric positive semidefinite"));
  s = ball.system;
  s.f0[0] = INFINITY;
  CHECK_THROWS_WITH(s.validate(), Catch::Contains("f0(0,0) = inf is not finite"));
  // Two copies of the floor make the contact problem semidefinite; the ball still moves as on one
  // floor (the impulse splits, the velocity does not).
  LinearMechanicalSystem twice = ball.system;
  twice.W = Matrix::Ones(1, 2);
  twice.g0 = Vector::Zero(2);
  twice.restitution = Vector::Constant(2, 0.9);
  twice.contact_names = {"left", "right"};
  MoreauJeanOptions options;
  options.t_end = 3.0;
  MoreauJeanState one = make_moreau_jean_state(ball.system, ball.q0, ball.v0);
  MoreauJeanState two = make_moreau_jean_state(twice, ball.q0, ball.v0);
  two.impulse = Vector::Constant(2, 1.0);  // a warm start with both in the basis: the singular block
  HybridArc arc_one, arc_two;
  REQUIRE(simulate_moreau_jean(ball.system, one, options, arc_one).ok());
  const MoreauJeanSummary summary = simulate_moreau_jean(twice, two, options, arc_two);
  REQUIRE(summary.ok());
  CHECK(std::abs(two.q[0] - one.q[0]) < 1e-12);
  CHECK(std::abs(two.v[0] - one.v[0]) < 1e-12);
  // A run that cannot go on ends with a summary that names the step, not a wrong trajectory.
  models::MechanicalModel osc = models::impact_oscillator();
  osc.input = [](double t, VectorRef u) { u[0] = t < 0.5 ? 1.0 : std::nan(""); };
  MoreauJeanState s_osc = make_moreau_jean_state(osc.system, osc.q0, osc.v0, 0.0, osc.input, osc.input_time_scale);
  HybridArc arc;
  const MoreauJeanSummary failed = simulate_moreau_jean(osc.system, s_osc, options, arc);
  CHECK(failed.termination == Termination::non_finite_state);
  CHECK_THAT(failed.message, Catch::Contains("not finite") && Catch::Contains("step 500"));
  CHECK(failed.t_final == Approx(0.499));
}
