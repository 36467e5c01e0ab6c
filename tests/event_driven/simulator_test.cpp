// EventDrivenSimulator: a run cut into many advance_to pieces is the run taken in one call (same
// CVODE steps, events and final state), its arc grows without per-piece allocations, and misuse
// is refused.
#include <catch2/catch.hpp>
#include <cmath>

#include "../support/allocation_counter.hpp"
#include "hysim/models/bouncing_ball.hpp"
#include "hysim/solvers/event_driven.hpp"

using namespace hysim;

namespace {

EventDrivenOptions ball_options() {
  EventDrivenOptions opt;
  opt.t_end = 8.0;
  opt.rtol = 1e-10;
  opt.atol = 1e-12;
  return opt;
}

const Vector ball_x0 = (Vector(2) << 1.0, 0.0).finished();

}  // namespace

TEST_CASE("10^4 advance_to pieces give the events and final state of one call") {
  const models::BouncingBallParameters params{.restitution = 0.9};
  const auto ball = models::bouncing_ball(params);
  const EventDrivenOptions opt = ball_options();

  auto ctx = ball.make_context("flight", ball_x0);
  HybridArc one_call;
  const auto whole = simulate_event_driven(ball, ctx, opt, one_call);
  REQUIRE(whole.ok());
  REQUIRE(whole.jumps > 10);

  EventDrivenSimulator sim(ball, ball.make_context("flight", ball_x0), opt);
  const int pieces = 10000;
  long jumps_of_calls = 0, steps_of_calls = 0;
  for (int k = 1; k <= pieces; ++k) {
    const double t = opt.t_end * k / pieces;
    const auto& s = sim.advance_to(t);
    REQUIRE(s.termination == Termination::reached_end_time);
    REQUIRE(sim.context().time() == Approx(t).margin(1e-12));
    REQUIRE(s.t_final == sim.context().time());
    // advance_to says what this call did; summary() sums the calls.
    jumps_of_calls += s.jumps;
    steps_of_calls += s.steps;
    REQUIRE(sim.summary().jumps == jumps_of_calls);
  }
  const auto& summary = sim.summary();
  CHECK(summary.jumps == whole.jumps);
  CHECK(summary.steps == whole.steps);  // CVODE's history is kept: the very same steps
  CHECK(steps_of_calls == whole.steps);
  // At the horizon the run is over: one more call does nothing and says how the run ended.
  const auto& after = sim.advance_to(opt.t_end);
  CHECK(after.termination == Termination::reached_end_time);
  CHECK(after.steps == 0);
  CHECK(after.jumps == 0);
  CHECK(sim.summary().steps == whole.steps);
  const auto& events = sim.arc().events();
  REQUIRE(events.size() == one_call.events().size());
  for (std::size_t e = 0; e < events.size(); ++e) {
    CHECK(events[e].time == Approx(one_call.events()[e].time).epsilon(1e-13));
    CHECK(sim.arc().event_label(e) == one_call.event_label(e));
    CHECK(sim.arc().state_after(e)[1] == Approx(one_call.state_after(e)[1]).epsilon(1e-12));
  }
  CHECK(sim.context().state()[0] == Approx(ctx.state()[0]).epsilon(1e-12));
  CHECK(sim.context().state()[1] == Approx(ctx.state()[1]).epsilon(1e-12));
  CHECK(sim.context().jump_index() == ctx.jump_index());
  CHECK(sim.arc().size() >= static_cast<std::size_t>(pieces));  // one sample per piece
}

TEST_CASE("advancing in pieces allocates nothing per piece once the arc has grown") {
  HYSIM_SKIP_UNLESS_COUNTING_ALLOCATIONS();
  const auto ball = models::bouncing_ball({.restitution = 0.9});
  auto allocations_for = [&](int pieces) {
    EventDrivenSimulator sim(ball, ball.make_context("flight", ball_x0), ball_options());
    const long before = test::heap_allocations();
    for (int k = 1; k <= pieces; ++k) sim.advance_to(ball_options().t_end * k / pieces);
    REQUIRE(sim.summary().ok());
    return test::heap_allocations() - before;
  };
  const long few = allocations_for(1000);
  const long many = allocations_for(10000);
  INFO("1000 pieces: " << few << " allocations; 10000 pieces: " << many);
  CHECK(few > 0);  // the arc does grow
  CHECK(many - few < 40);  // geometric growth: a few more doublings, not one per piece
}

TEST_CASE("a changed context restarts the run from it, as a fresh run would") {
  const auto ball = models::bouncing_ball({.restitution = 0.9});
  const auto opt = ball_options();
  EventDrivenSimulator sim(ball, ball.make_context("flight", ball_x0), opt);
  sim.advance_to(0.3);
  const Vector kicked = (Vector(2) << 2.0, 1.0).finished();
  sim.mutable_context().set_state(kicked);
  sim.advance_to(opt.t_end);
  REQUIRE(sim.summary().ok());

  auto fresh = ball.make_context("flight", kicked, 0.3);
  HybridArc arc;
  const auto s = simulate_event_driven(ball, fresh, opt, arc);
  REQUIRE(s.ok());
  const auto& events = sim.arc().events();
  REQUIRE(events.size() == arc.events().size());
  for (std::size_t e = 0; e < events.size(); ++e) CHECK(events[e].time == Approx(arc.events()[e].time).epsilon(1e-12));
  CHECK(sim.context().state()[0] == Approx(fresh.state()[0]).epsilon(1e-10));
}

TEST_CASE("advance_to refuses times before the context, past the horizon, or not finite") {
  const auto ball = models::bouncing_ball({});
  EventDrivenSimulator sim(ball, ball.make_context("flight", ball_x0), ball_options());
  sim.advance_to(1.0);
  CHECK_THROWS_WITH(sim.advance_to(0.5), Catch::Contains("before the context's time"));
  CHECK_THROWS_WITH(sim.advance_to(9.0), Catch::Contains("options.t_end"));
  CHECK_THROWS_WITH(sim.advance_to(std::nan("")), Catch::Contains("not finite"));
  CHECK(sim.advance_to(1.0).termination == Termination::reached_end_time);  // no time to cover: fine
  EventDrivenOptions bad = ball_options();
  bad.rtol = -1.0;
  CHECK_THROWS_WITH(EventDrivenSimulator(ball, ball.make_context("flight", ball_x0), bad), Catch::Contains("rtol"));
}

// A grid time that is also the target of a call lies inside CVODE's last step: its sample is the
// dense output there, the state the call ends in, not the state at the step's end.
TEST_CASE("an output time that is a call's target is sampled on the dense output") {
  const auto ball = models::bouncing_ball({.restitution = 0.9});
  EventDrivenOptions opt = ball_options();
  opt.output_interval = 0.01;
  EventDrivenSimulator sim(ball, ball.make_context("flight", ball_x0), opt);
  int compared = 0;
  for (int k = 8; k < 800; k += 8) {
    const double target = static_cast<double>(k) * opt.output_interval;  // a grid time exactly (t0 = 0)
    REQUIRE(sim.advance_to(target).ok());
    const HybridArc& arc = sim.arc();
    const std::size_t last = arc.size() - 1;
    REQUIRE(arc.time(last) == target);  // the grid sample, which also closes the call
    if (!arc.events().empty() && arc.events().back().time == target) continue;
    ++compared;
    CHECK((arc.state(last) - sim.context().state()).cwiseAbs().maxCoeff() == 0.0);
  }
  CHECK(compared > 90);
}
