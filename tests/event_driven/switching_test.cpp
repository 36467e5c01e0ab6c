// Switching without resets (thermostat), simultaneous guards (box corner), crossings hidden
// inside one CVODE step, invariants, outputs at requested times.
#include <catch2/catch.hpp>
#include <cmath>

#include "hysim/models/box_billiard.hpp"
#include "hysim/models/thermostat.hpp"
#include "hysim/solvers/event_driven.hpp"

using namespace hysim;

TEST_CASE("thermostat: the hysteresis orbit has the analytic period") {
  const models::ThermostatParameters params{};
  const auto thermostat = models::thermostat(params);
  auto ctx = thermostat.make_context("heating", Vector::Constant(1, params.switch_on));
  EventDrivenOptions opt;
  opt.t_end = 20.0;
  opt.rtol = 1e-10;
  opt.atol = 1e-12;
  HybridArc arc;
  const auto summary = simulate_event_driven(thermostat, ctx, opt, arc);
  REQUIRE(summary.ok());
  const auto& events = arc.events();
  REQUIRE(events.size() >= 6);
  const double period = models::thermostat_period(params);
  // The closed form written out here, not taken from the model code: heating from 18 to 22 towards
  // 30 takes ln((30 - 18) / (30 - 22)) / 0.5, cooling from 22 to 18 towards 10 takes
  // ln((22 - 10) / (18 - 10)) / 0.5: 4 ln 1.5 = 1.6219 s in all (`hysim list` states "period 4 ln 1.5 s").
  CHECK(period == Approx(std::log((30.0 - 18.0) / (30.0 - 22.0)) / 0.5 + std::log((22.0 - 10.0) / (18.0 - 10.0)) / 0.5).epsilon(1e-15));
  CHECK(period == Approx(4.0 * std::log(1.5)).epsilon(1e-15));
  // Each crossing is located to about rtol times the temperature scale over its rate (1e-10 x 20 /
  // 4 ~ 5e-10 s); 1e-8 of the period (1.6e-8 s) leaves room for the global error over 20 s.
  for (std::size_t k = 2; k < events.size(); ++k) CHECK(events[k].time - events[k - 2].time == Approx(period).epsilon(1e-8));
  for (std::size_t k = 0; k < events.size(); ++k) {
    const bool off = arc.event_label(k) == "too_warm";
    CHECK(arc.state_before(k)[0] == Approx(off ? params.switch_off : params.switch_on).epsilon(1e-9));
    CHECK(arc.mode_names()[events[k].to] == (off ? "cooling" : "heating"));
  }
}

TEST_CASE("box billiard: two guards crossing at the same instant give two jumps, by priority") {
  const auto box = models::box_billiard({});
  auto ctx = box.make_context("free", (Vector(4) << 0.5, 0.5, 1.0, 1.0).finished());
  EventDrivenOptions opt;
  opt.t_end = 2.0;
  opt.rtol = 1e-10;
  opt.atol = 1e-12;
  HybridArc arc;
  const auto summary = simulate_event_driven(box, ctx, opt, arc);
  REQUIRE(summary.ok());
  // Corner (1,1) at t = 0.5 and corner (0,0) at t = 1.5: each gives the higher-priority wall first.
  REQUIRE(arc.events().size() == 4);
  CHECK(arc.event_label(0) == "right");
  CHECK(arc.event_label(1) == "top");
  CHECK(arc.event_label(2) == "left");
  CHECK(arc.event_label(3) == "bottom");
  CHECK(arc.events()[0].time == Approx(0.5).epsilon(1e-12));
  CHECK(arc.events()[1].time == arc.events()[0].time);
  CHECK(arc.events()[2].time == Approx(1.5).epsilon(1e-12));
  CHECK(arc.events()[3].time == arc.events()[2].time);
  CHECK(arc.events()[1].jump_index == arc.events()[0].jump_index + 1);
  // Back at the start with the initial velocity after one period.
  CHECK(ctx.state()[0] == Approx(0.5).epsilon(1e-9));
  CHECK(ctx.state()[1] == Approx(0.5).epsilon(1e-9));
  CHECK(ctx.state()[2] == 1.0);
  CHECK(ctx.state()[3] == 1.0);
}

namespace {

// xdot = 1 with guard g = (x - 1)(x - 1.05): it dips below zero for 50 ms only, far less
// than the steps CVODE takes on such a smooth flow, so both crossings fall inside one step.
HybridAutomaton narrow_dip() {
  HybridAutomaton::Builder b(1);
  b.add_mode({.name = "a", .flow = [](double, ConstVectorRef, ConstVectorRef, VectorRef dx) { dx[0] = 1.0; }});
  b.add_mode({.name = "b", .flow = [](double, ConstVectorRef, ConstVectorRef, VectorRef dx) { dx[0] = 1.0; }});
  b.add_transition({.name = "dip", .from = "a", .to = "b",
                    .guard = [](double, ConstVectorRef x, ConstVectorRef, VectorRef g) { g[0] = (x[0] - 1.0) * (x[0] - 1.05); },
                    .direction = CrossingDirection::falling});
  return b.build();
}

}  // namespace

TEST_CASE("two crossings inside one CVODE step are found by the dense-output check") {
  const auto ha = narrow_dip();
  EventDrivenOptions opt;
  opt.t_end = 3.0;
  opt.interior_guard_checks = 200;
  {
    auto ctx = ha.make_context("a", Vector::Zero(1));
    HybridArc arc;
    const auto summary = simulate_event_driven(ha, ctx, opt, arc);
    REQUIRE(summary.ok());
    REQUIRE(arc.events().size() == 1);
    CHECK(arc.events()[0].time == Approx(1.0).epsilon(1e-8));
    CHECK(summary.interior_crossings == 1);
  }
  {
    // Without the check the pair cancels and the transition is missed: the reason it exists.
    opt.interior_guard_checks = 0;
    auto ctx = ha.make_context("a", Vector::Zero(1));
    HybridArc arc;
    const auto summary = simulate_event_driven(ha, ctx, opt, arc);
    REQUIRE(summary.ok());
    CHECK(arc.events().empty());
  }
}

TEST_CASE("leaving the invariant without a transition stops the run and says where") {
  HybridAutomaton::Builder b(1);
  b.add_mode({.name = "bounded",
              .flow = [](double, ConstVectorRef, ConstVectorRef, VectorRef dx) { dx[0] = 1.0; },
              .invariant = [](double, ConstVectorRef x, ConstVectorRef, VectorRef c) { c[0] = 1.0 - x[0]; },
              .invariant_dim = 1});
  const auto ha = b.build();
  auto ctx = ha.make_context("bounded", Vector::Zero(1));
  EventDrivenOptions opt;
  opt.t_end = 5.0;
  opt.record_every_step = true;
  HybridArc arc;
  const auto summary = simulate_event_driven(ha, ctx, opt, arc);
  // x = t leaves {x <= 1} at t = 1. The invariant is checked at step ends (the run's pseudocode),
  // so the run stops at the first step end beyond 1 + invariant_tolerance, there and no later.
  REQUIRE(summary.termination == Termination::left_invariant);
  CHECK_THAT(summary.message, Catch::Contains("invariant of mode 'bounded'") && Catch::Contains("component 0"));
  REQUIRE(arc.size() >= 2);
  const double t_before = arc.time(arc.size() - 2);
  CHECK(summary.t_final == arc.time(arc.size() - 1));
  CHECK(summary.t_final > 1.0 + opt.invariant_tolerance);
  CHECK(t_before <= 1.0 + opt.invariant_tolerance);  // the step end before it was still inside
  CHECK(ctx.state()[0] == Approx(summary.t_final).epsilon(1e-12));  // the flow is exact: x = t
  CHECK(arc.state(arc.size() - 2)[0] == Approx(t_before).epsilon(1e-12));
  CHECK(summary.jumps == 0);
}

TEST_CASE("outputs at requested times come from the dense output") {
  const auto thermostat = models::thermostat({});
  auto ctx = thermostat.make_context("heating", Vector::Constant(1, 18.0));
  EventDrivenOptions opt;
  opt.t_end = 0.5;
  opt.rtol = 1e-10;
  opt.atol = 1e-12;
  opt.output_interval = 0.1;
  HybridArc arc;
  REQUIRE(simulate_event_driven(thermostat, ctx, opt, arc).ok());
  REQUIRE(arc.size() == 6);  // t = 0, 0.1, ..., 0.5
  for (std::size_t i = 0; i < arc.size(); ++i) {
    const double t = arc.time(i);
    CHECK(t == Approx(0.1 * static_cast<double>(i)).margin(1e-12));
    CHECK(arc.state(i)[0] == Approx(30.0 - 12.0 * std::exp(-0.5 * t)).epsilon(1e-9));
  }
}

TEST_CASE("Adams and BDF agree on the thermostat switching times") {
  const auto thermostat = models::thermostat({});
  std::vector<double> times[2];
  for (int m = 0; m < 2; ++m) {
    auto ctx = thermostat.make_context("heating", Vector::Constant(1, 18.0));
    EventDrivenOptions opt;
    opt.t_end = 10.0;
    opt.rtol = 1e-10;
    opt.atol = 1e-12;
    opt.method = m == 0 ? MultistepMethod::bdf : MultistepMethod::adams;
    HybridArc arc;
    const auto s = simulate_event_driven(thermostat, ctx, opt, arc);
    REQUIRE(s.ok());
    CHECK(s.method_used == opt.method);
    for (const auto& e : arc.events()) times[m].push_back(e.time);
  }
  REQUIRE(times[0].size() == times[1].size());
  for (std::size_t k = 0; k < times[0].size(); ++k) CHECK(times[0][k] == Approx(times[1][k]).epsilon(1e-7));
}

TEST_CASE("long runs report progress, short ones stay quiet") {
  const auto thermostat = models::thermostat({});
  auto ctx = thermostat.make_context("heating", Vector::Constant(1, 18.0));
  EventDrivenOptions opt;
  opt.t_end = 2000.0;
  opt.rtol = 1e-11;
  opt.atol = 1e-13;
  opt.progress_interval_s = 1e-9;  // every check: exercises the callback without a slow test
  long reports = 0;
  double last_t = 0.0;
  opt.progress = [&](double t, long, long) {
    CHECK(t >= last_t);
    last_t = t;
    ++reports;
  };
  HybridArc arc;
  REQUIRE(simulate_event_driven(thermostat, ctx, opt, arc).ok());
  CHECK(reports > 0);
  opt.progress_interval_s = 3600.0;
  reports = 0;
  auto ctx2 = thermostat.make_context("heating", Vector::Constant(1, 18.0));
  REQUIRE(simulate_event_driven(thermostat, ctx2, opt, arc).ok());
  CHECK(reports == 0);
}

namespace {

// A projectile x'' = -1 whose apex is 1 + delta, with a guard at x = 1 (rising): it crosses twice
// close together (delta > 0), touches tangentially (delta = 0) or just misses (delta < 0).
HybridAutomaton grazing_projectile() {
  HybridAutomaton::Builder b(2);
  b.add_mode({.name = "flying", .flow = [](double, ConstVectorRef x, ConstVectorRef, VectorRef dx) {
                dx[0] = x[1];
                dx[1] = -1.0;
              }});
  b.add_mode({.name = "above", .flow = [](double, ConstVectorRef x, ConstVectorRef, VectorRef dx) {
                dx[0] = x[1];
                dx[1] = -1.0;
              }});
  b.add_transition({.name = "reach", .from = "flying", .to = "above",
                    .guard = [](double, ConstVectorRef x, ConstVectorRef, VectorRef g) { g[0] = x[0] - 1.0; },
                    .direction = CrossingDirection::rising});
  return b.build();
}

std::size_t events_for_apex(double delta, int interior_checks) {
  const auto ha = grazing_projectile();
  auto ctx = ha.make_context("flying", (Vector(2) << 0.0, std::sqrt(2.0 * (1.0 + delta))).finished());
  EventDrivenOptions opt;
  opt.t_end = 3.0;
  opt.rtol = 1e-10;
  opt.atol = 1e-12;
  opt.interior_guard_checks = interior_checks;
  HybridArc arc;
  const auto s = simulate_event_driven(ha, ctx, opt, arc);
  REQUIRE(s.ok());
  return arc.events().size();
}

}  // namespace

TEST_CASE("grazing: a near miss does not fire, a shallow double crossing does") {
  CHECK(events_for_apex(-1e-6, 4) == 0);
  CHECK(events_for_apex(1e-2, 50) == 1);  // crossings 0.28 s apart, maybe within one step
  // (The projectile with apex exactly 1 is no test of tangency: whether the computed x passes 1
  // is decided by the integration error, about rtol, not by the model.)
}

namespace {

// xdot = 1 with the rising guard g = -(x - 1)^2 + lift: for lift = 0 it touches zero at t = 1 and
// is <= 0 everywhere, in floating point too (a negated square), whatever the integration error.
std::size_t events_for_touching_guard(double lift) {
  HybridAutomaton::Builder b(1);
  b.add_mode({.name = "a", .flow = [](double, ConstVectorRef, ConstVectorRef, VectorRef dx) { dx[0] = 1.0; }});
  b.add_mode({.name = "b", .flow = [](double, ConstVectorRef, ConstVectorRef, VectorRef dx) { dx[0] = 1.0; }});
  b.add_transition({.name = "touch", .from = "a", .to = "b",
                    .guard = [lift](double, ConstVectorRef x, ConstVectorRef, VectorRef g) {
                      g[0] = -(x[0] - 1.0) * (x[0] - 1.0) + lift;
                    },
                    .direction = CrossingDirection::rising});
  const HybridAutomaton ha = b.build();
  auto ctx = ha.make_context("a", Vector::Zero(1));
  EventDrivenOptions opt;
  opt.t_end = 3.0;
  opt.output_times = {1.0};  // a sample exactly on the tangency, where g = 0
  opt.interior_guard_checks = 50;
  HybridArc arc;
  const auto s = simulate_event_driven(ha, ctx, opt, arc);
  REQUIRE(s.ok());
  CHECK(s.t_final == 3.0);
  return arc.events().size();
}

}  // namespace

TEST_CASE("grazing: a guard that touches zero without crossing never fires, but lifted it does") {
  CHECK(events_for_touching_guard(0.0) == 0);  // touching zero is not a crossing
  CHECK(events_for_touching_guard(1e-2) == 1);  // a real double crossing, 0.2 s apart
}
