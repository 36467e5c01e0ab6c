// Every way a model or a run can go wrong ends with a message a user can act on.
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>

#include "hysim/core/errors.hpp"
#include "hysim/models/bouncing_ball.hpp"
#include "hysim/solvers/event_driven.hpp"

using namespace hysim;
using Catch::Contains;

namespace {

FlowFunction constant_flow(double rate) {
  return [rate](double, ConstVectorRef, ConstVectorRef, VectorRef dx) { dx.setConstant(rate); };
}

}  // namespace

TEST_CASE("malformed automata are refused with the culprit's name") {
  SECTION("unknown target mode") {
    HybridAutomaton::Builder b(1);
    b.add_mode({.name = "on", .flow = constant_flow(1.0)});
    b.add_transition({.name = "switch", .from = "on", .to = "of",
                      .guard = [](double, ConstVectorRef x, ConstVectorRef, VectorRef g) { g[0] = x[0]; }});
    CHECK_THROWS_WITH(b.build(), Contains("transition 'switch' has unknown target mode 'of'") && Contains("'on'"));
  }
  SECTION("mode without a flow") {
    HybridAutomaton::Builder b(1);
    b.add_mode({.name = "idle"});
    CHECK_THROWS_AS(b.build(), ModelError);
    CHECK_THROWS_WITH(b.build(), Contains("mode 'idle' has no flow"));
  }
  SECTION("duplicate mode, missing guard, bad dimensions") {
    HybridAutomaton::Builder b(1);
    b.add_mode({.name = "a", .flow = constant_flow(1.0)});
    b.add_mode({.name = "a", .flow = constant_flow(1.0)});
    CHECK_THROWS_WITH(b.build(), Contains("duplicate mode name 'a'"));
    HybridAutomaton::Builder c(1);
    c.add_mode({.name = "a", .flow = constant_flow(1.0)});
    c.add_transition({.name = "t", .from = "a", .to = "a"});
    CHECK_THROWS_WITH(c.build(), Contains("transition 't' has no guard"));
    CHECK_THROWS_WITH(HybridAutomaton::Builder(0), Contains("state_dim must be >= 1"));
    HybridAutomaton::Builder d(1);
    d.add_mode({.name = "a", .flow = constant_flow(1.0), .invariant_dim = 2});
    CHECK_THROWS_WITH(d.build(), Contains("invariant_dim 2 but no invariant function"));
  }
  SECTION("no modes at all") { CHECK_THROWS_WITH(HybridAutomaton::Builder(2).build(), Contains("no modes")); }
}

TEST_CASE("bad run arguments throw ArgumentError naming the problem") {
  const auto ball = models::bouncing_ball({});
  CHECK_THROWS_WITH(ball.make_context("flight", Vector::Zero(3)), Contains("state has 3 entries") && Contains("state_dim is 2"));
  CHECK_THROWS_WITH(ball.make_context("landed", Vector::Zero(2)), Contains("unknown mode 'landed'") && Contains("'flight'"));
  Vector nan_state(2);
  nan_state << std::numeric_limits<double>::quiet_NaN(), 0.0;
  CHECK_THROWS_WITH(ball.make_context("flight", nan_state), Contains("x[0] = nan is not finite"));

  auto ctx = ball.make_context("flight", (Vector(2) << 1.0, 0.0).finished());
  HybridArc arc;
  EventDrivenOptions opt;
  opt.rtol = -1.0;
  opt.zeno_events = 1;
  CHECK_THROWS_AS(simulate_event_driven(ball, ctx, opt, arc), ArgumentError);
  CHECK_THROWS_WITH(simulate_event_driven(ball, ctx, opt, arc), Contains("rtol = -1") && Contains("zeno_events = 1"));

  const auto other = models::bouncing_ball({.restitution = 0.5});
  CHECK_THROWS_WITH(simulate_event_driven(other, ctx, EventDrivenOptions{}, arc), Contains("made by another automaton"));
  EventDrivenOptions backwards;
  backwards.t_end = -1.0;
  CHECK_THROWS_WITH(simulate_event_driven(ball, ctx, backwards, arc), Contains("before the context's time"));
}

TEST_CASE("default options are valid") { CHECK(EventDrivenOptions{}.validate().empty()); }

TEST_CASE("NaN from a flow, a guard or a reset stops the run as non_finite_state") {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EventDrivenOptions opt;
  opt.t_end = 2.0;
  SECTION("flow") {
    HybridAutomaton::Builder b(1);
    b.add_mode({.name = "m", .flow = [nan](double t, ConstVectorRef, ConstVectorRef, VectorRef dx) {
                  dx[0] = t < 0.5 ? 1.0 : nan;
                }});
    const auto ha = b.build();
    auto ctx = ha.make_context("m", Vector::Zero(1));
    HybridArc arc;
    const auto s = simulate_event_driven(ha, ctx, opt, arc);
    CHECK(s.termination == Termination::non_finite_state);
    CHECK_THAT(s.message, Contains("flow of mode 'm' returned nan in component 0"));
  }
  SECTION("guard") {
    HybridAutomaton::Builder b(1);
    b.add_mode({.name = "m", .flow = constant_flow(1.0)});
    b.add_transition({.name = "bad_guard", .from = "m", .to = "m",
                      .guard = [nan](double, ConstVectorRef x, ConstVectorRef, VectorRef g) { g[0] = x[0] < 1.0 ? 1.0 : nan; }});
    const auto ha = b.build();
    auto ctx = ha.make_context("m", Vector::Zero(1));
    HybridArc arc;
    const auto s = simulate_event_driven(ha, ctx, opt, arc);
    CHECK(s.termination == Termination::non_finite_state);
    CHECK_THAT(s.message, Contains("guard 'bad_guard' returned nan"));
  }
  SECTION("reset") {
    HybridAutomaton::Builder b(1);
    b.add_mode({.name = "m", .flow = constant_flow(1.0)});
    b.add_transition({.name = "wrap", .from = "m", .to = "m",
                      .guard = [](double, ConstVectorRef x, ConstVectorRef, VectorRef g) { g[0] = x[0] - 1.0; },
                      .direction = CrossingDirection::rising,
                      .reset = [nan](double, ConstVectorRef, ConstVectorRef, VectorRef xp) { xp[0] = nan; }});
    const auto ha = b.build();
    auto ctx = ha.make_context("m", Vector::Zero(1));
    HybridArc arc;
    const auto s = simulate_event_driven(ha, ctx, opt, arc);
    CHECK(s.termination == Termination::non_finite_state);
    CHECK_THAT(s.message, Contains("reset of transition 'wrap' (m -> m) returned nan"));
  }
}

TEST_CASE("a solution that blows up stops as non_finite_state just before the blow-up, naming mode and time") {
  // xdot = x^2 from x = 1: x = 1 / (1 - t) blows up at t = 1. CVODE's steps shrink towards it
  // until a stage value overflows; the flow is then handed a non-finite state, and the run stops
  // there and says so.
  HybridAutomaton::Builder b(1);
  b.add_mode({.name = "blowup", .flow = [](double, ConstVectorRef x, ConstVectorRef, VectorRef dx) { dx[0] = x[0] * x[0]; }});
  const auto ha = b.build();
  auto ctx = ha.make_context("blowup", Vector::Ones(1));
  EventDrivenOptions opt;
  opt.t_end = 2.0;
  HybridArc arc;
  const auto s = simulate_event_driven(ha, ctx, opt, arc);
  INFO(s.message);
  CHECK(s.termination == Termination::non_finite_state);
  CHECK_THAT(s.message, Contains("flow of mode 'blowup'") && Contains("t = "));
  // Close to the blow-up (x = 1e3 at t = 0.999) and not past it.
  CHECK(s.t_final > 0.999);
  CHECK(s.t_final <= 1.0);
}

TEST_CASE("a failing integration reports the SUNDIALS flag name and the time") {
  // rtol = 1e-17 is below the double precision CVODE works in: it refuses with CV_TOO_MUCH_ACC at
  // its first step.
  HybridAutomaton::Builder b(1);
  b.add_mode({.name = "decay", .flow = [](double, ConstVectorRef x, ConstVectorRef, VectorRef dx) { dx[0] = -x[0]; }});
  const auto ha = b.build();
  auto ctx = ha.make_context("decay", Vector::Ones(1));
  EventDrivenOptions opt;
  opt.t_end = 1.0;
  opt.rtol = 1e-17;
  opt.atol = 1e-300;
  HybridArc arc;
  const auto s = simulate_event_driven(ha, ctx, opt, arc);
  INFO(s.message);
  CHECK(s.termination == Termination::solver_failure);
  CHECK_THAT(s.message, Contains("CV_TOO_MUCH_ACC") && Contains("at t = 0"));
  CHECK(s.t_final == 0.0);
}

TEST_CASE("the jump limit stops a run that is not Zeno") {
  const auto ball = models::bouncing_ball({});
  auto ctx = ball.make_context("flight", (Vector(2) << 1.0, 0.0).finished());
  EventDrivenOptions opt;
  opt.t_end = 10.0;
  opt.max_jumps = 5;
  HybridArc arc;
  const auto s = simulate_event_driven(ball, ctx, opt, arc);
  CHECK(s.termination == Termination::jump_limit);
  CHECK(s.jumps == 5);
  CHECK_THAT(s.message, Contains("max_jumps = 5") && Contains("'impact'"));
}

TEST_CASE("a transition enabled again by its own reset is caught as Zeno at one instant") {
  // The reset leaves the state on the firing side of its own guard: a zero-time loop.
  HybridAutomaton::Builder b(1);
  b.add_mode({.name = "stuck", .flow = constant_flow(-1.0)});
  b.add_transition({.name = "floor", .from = "stuck", .to = "stuck",
                    .guard = [](double, ConstVectorRef x, ConstVectorRef, VectorRef g) { g[0] = x[0]; },
                    .direction = CrossingDirection::falling,
                    .reset = [](double, ConstVectorRef, ConstVectorRef, VectorRef xp) { xp[0] = 0.0; }});
  const auto ha = b.build();
  auto ctx = ha.make_context("stuck", Vector::Ones(1));
  EventDrivenOptions opt;
  opt.t_end = 5.0;
  HybridArc arc;
  const auto s = simulate_event_driven(ha, ctx, opt, arc);
  CHECK(s.termination == Termination::zeno);
  CHECK(s.t_final == Approx(1.0).epsilon(1e-8));
  CHECK_THAT(s.message, Contains("stuck -[floor]-> stuck"));
}

TEST_CASE("an exception thrown by a model function reaches the caller") {
  HybridAutomaton::Builder b(1);
  b.add_mode({.name = "m", .flow = [](double t, ConstVectorRef, ConstVectorRef, VectorRef dx) {
                if (t > 0.1) throw std::runtime_error("sensor table exhausted");
                dx[0] = 1.0;
              }});
  const auto ha = b.build();
  auto ctx = ha.make_context("m", Vector::Zero(1));
  HybridArc arc;
  EventDrivenOptions opt;
  CHECK_THROWS_WITH(simulate_event_driven(ha, ctx, opt, arc), "sensor table exhausted");
}

TEST_CASE("after a failure the context holds the last finite state, consistent with its mode") {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  HybridAutomaton::Builder b(1);
  b.add_mode({.name = "before", .flow = constant_flow(1.0)});
  b.add_mode({.name = "after", .flow = constant_flow(1.0)});
  b.add_transition({.name = "broken", .from = "before", .to = "after",
                    .guard = [](double, ConstVectorRef x, ConstVectorRef, VectorRef g) { g[0] = x[0] - 1.0; },
                    .direction = CrossingDirection::rising,
                    .reset = [nan](double, ConstVectorRef, ConstVectorRef, VectorRef xp) { xp[0] = nan; }});
  const auto ha = b.build();
  auto ctx = ha.make_context("before", Vector::Zero(1));
  HybridArc arc;
  EventDrivenOptions opt;
  opt.t_end = 3.0;
  const auto s = simulate_event_driven(ha, ctx, opt, arc);
  REQUIRE(s.termination == Termination::non_finite_state);
  CHECK(ctx.mode() == ha.mode_id("before"));
  CHECK(ctx.time() == Approx(1.0).epsilon(1e-9));
  CHECK(ctx.state()[0] == Approx(1.0).epsilon(1e-9));
  CHECK(arc.events().empty());
}

TEST_CASE("a model exception leaves the context at the time it was thrown") {
  HybridAutomaton::Builder b(1);
  b.add_mode({.name = "m", .flow = [](double t, ConstVectorRef, ConstVectorRef, VectorRef dx) {
                if (t > 0.5) throw std::runtime_error("table ended");
                dx[0] = 1.0;
              }});
  const auto ha = b.build();
  auto ctx = ha.make_context("m", Vector::Zero(1));
  HybridArc arc;
  EventDrivenOptions opt;
  CHECK_THROWS_WITH(simulate_event_driven(ha, ctx, opt, arc), "table ended");
  CHECK(ctx.time() > 0.0);
  CHECK(ctx.time() <= 0.5 + 1e-9);
  CHECK(ctx.state()[0] == Approx(ctx.time()).epsilon(1e-6));
}

TEST_CASE("max_jumps = 0 stops before the first jump, a jump at t_end ends the run normally") {
  const auto ball = models::bouncing_ball({});
  EventDrivenOptions opt;
  opt.t_end = 2.0;
  opt.max_jumps = 0;
  {
    auto ctx = ball.make_context("flight", (Vector(2) << 1.0, 0.0).finished());
    HybridArc arc;
    const auto s = simulate_event_driven(ball, ctx, opt, arc);
    CHECK(s.termination == Termination::jump_limit);
    CHECK(s.jumps == 0);
    CHECK(s.t_final == Approx(std::sqrt(2.0 / 9.81)).epsilon(1e-6));
  }
  opt.max_jumps = 100;
  opt.t_end = models::bouncing_ball_impact_time({}, 1.0, 1);  // the impact lands on t_end up to rounding
  for (double shift : {-2e-16, 0.0, 2e-16}) {
    EventDrivenOptions o = opt;
    o.t_end += shift;
    auto ctx = ball.make_context("flight", (Vector(2) << 1.0, 0.0).finished());
    HybridArc arc;
    const auto s = simulate_event_driven(ball, ctx, o, arc);
    INFO("shift " << shift << ": " << s.message);
    CHECK(s.termination == Termination::reached_end_time);
  }
}
