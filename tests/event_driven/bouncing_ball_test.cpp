// The bouncing ball: impact times against the closed form, the Zeno accumulation time, resets
// that land on the guard, and events at t0.
#include <catch2/catch.hpp>
#include <cmath>

#include "hysim/models/bouncing_ball.hpp"
#include "hysim/solvers/event_driven.hpp"

using namespace hysim;

namespace {

Vector state(double h, double v) { return (Vector(2) << h, v).finished(); }

}  // namespace

TEST_CASE("bouncing ball impact times match the closed form to 1e-9 s at rtol 1e-10") {
  const models::BouncingBallParameters params{.gravity = 9.81, .restitution = 0.8};
  const auto ball = models::bouncing_ball(params);
  auto ctx = ball.make_context("flight", state(1.0, 0.0));
  EventDrivenOptions opt;
  opt.t_end = 4.02;  // 20 impacts, the last with an apex of 0.8^40 m = 0.13 mm; t_inf ~ 4.064
  opt.rtol = 1e-10;
  opt.atol = 1e-14;
  HybridArc arc;
  const auto summary = simulate_event_driven(ball, ctx, opt, arc);
  REQUIRE(summary.termination == Termination::reached_end_time);
  REQUIRE(arc.events().size() == 20);
  double worst = 0.0;
  for (std::size_t k = 0; k < arc.events().size(); ++k) {
    const double exact = models::bouncing_ball_impact_time(params, 1.0, static_cast<int>(k) + 1);
    worst = std::max(worst, std::abs(arc.events()[k].time - exact));
    CHECK(arc.event_label(k) == "impact");
    CHECK(arc.state_after(k)[1] == Approx(-0.8 * arc.state_before(k)[1]));
  }
  INFO("worst impact-time error " << worst << " s over " << arc.events().size() << " impacts");
  WARN("bouncing ball: worst impact-time error " << worst << " s over 20 impacts (rtol 1e-10, atol 1e-14)");
  CHECK(worst < 1e-9);
}

TEST_CASE("bouncing ball: the run stops as Zeno close to the analytic accumulation time, without hanging") {
  // Bounces whose apex height e^(2k) h0 is below ~100 atol are not resolved by the integrator
  // (their flight is noise at the tolerance), so the run can only see t_inf up to the time those
  // bounces still need: 2 t1 e^k / (1 - e) with e^k = sqrt(100 atol / h0). That is the margin.
  const models::BouncingBallParameters params{};
  const auto ball = models::bouncing_ball(params);
  const double h0 = 1.0;
  const double t_inf = models::bouncing_ball_zeno_time(params, h0);
  const double t1 = models::bouncing_ball_impact_time(params, h0, 1);
  for (double atol : {1e-12, 1e-15}) {
    auto ctx = ball.make_context("flight", state(h0, 0.0));
    EventDrivenOptions opt;
    opt.t_end = 10.0;
    opt.rtol = 1e-10;
    opt.atol = atol;
    HybridArc arc;
    const auto summary = simulate_event_driven(ball, ctx, opt, arc);
    const double margin = 2.0 * t1 * std::sqrt(100.0 * atol / h0) / (1.0 - params.restitution);
    INFO("atol " << atol << ", margin " << margin << "\n" << summary.full_report());
    REQUIRE(summary.termination == Termination::zeno);
    CHECK(summary.zeno_stops == 1);
    CHECK(std::abs(summary.t_final - t_inf) < margin);
    CHECK(summary.t_final <= t_inf + 1e-9);
    CHECK_THAT(summary.message, Catch::Contains("Zeno") && Catch::Contains("flight -[impact]-> flight"));
    CHECK(ctx.time() == summary.t_final);
  }
}

TEST_CASE("a reset that lands on the guard neither re-fires at once nor hides the next impact") {
  for (bool exact_zero : {true, false}) {
    const models::BouncingBallParameters params{.reset_height_to_zero = exact_zero};
    const auto ball = models::bouncing_ball(params);
    auto ctx = ball.make_context("flight", state(1.0, 0.0));
    EventDrivenOptions opt;
    opt.t_end = 3.0;
    opt.rtol = 1e-10;
    opt.atol = 1e-12;
    HybridArc arc;
    const auto summary = simulate_event_driven(ball, ctx, opt, arc);
    REQUIRE(summary.ok());
    // Between t = 0 and 3 the closed form has exactly this many impacts.
    int expected = 0;
    while (models::bouncing_ball_impact_time(params, 1.0, expected + 1) < 3.0) ++expected;
    CHECK(static_cast<int>(arc.events().size()) == expected);
    for (std::size_t k = 1; k < arc.events().size(); ++k) CHECK(arc.events()[k].time - arc.events()[k - 1].time > 0.1);
  }
}

TEST_CASE("events at t0: on the guard moving into it fires at t0, moving away does not") {
  const auto ball = models::bouncing_ball({});
  EventDrivenOptions opt;
  opt.t_end = 0.3;  // before the second impact at 0.3 + 2 * 1.6 / g
  {
    auto ctx = ball.make_context("flight", state(0.0, -2.0));
    HybridArc arc;
    const auto s = simulate_event_driven(ball, ctx, opt, arc);
    REQUIRE(s.ok());
    REQUIRE(arc.events().size() == 1);
    CHECK(arc.events()[0].time == 0.0);
    CHECK(arc.state_after(0)[1] == Approx(1.6));
  }
  {
    auto ctx = ball.make_context("flight", state(0.0, 2.0));
    HybridArc arc;
    const auto s = simulate_event_driven(ball, ctx, opt, arc);
    REQUIRE(s.ok());
    opt.t_end = 0.5;
    REQUIRE(arc.events().empty());
  }
  {
    auto ctx = ball.make_context("flight", state(0.0, 2.0));
    HybridArc arc;
    opt.t_end = 0.5;
    const auto s = simulate_event_driven(ball, ctx, opt, arc);
    REQUIRE(s.ok());
    REQUIRE(arc.events().size() == 1);  // it comes down again at 2 v / g = 0.4077 s
    CHECK(arc.events()[0].time == Approx(2.0 * 2.0 / 9.81).epsilon(1e-6));
  }
}
