// Guards that depend on time while the state stands still: CVODE's error control sees nothing and
// takes huge steps, so only a declared time scale (Transition::time_scale, or the input's in
// Context::set_input) makes the short windows of sin(2t) > 0.99 visible; without one the run
// says so in its summary.
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

#include "hysim/models/thermostat.hpp"
#include "hysim/solvers/event_driven.hpp"

using namespace hysim;

namespace {

// x' = 0 in both modes; "peak_in" (rising) and "peak_out" (falling) track the windows where
// sin(2t) > 0.99, written either with explicit t (input_dim 0) or through u = sin(2t) (input_dim 1).
HybridAutomaton still_state_with_peak(bool through_input, double time_scale) {
  HybridAutomaton::Builder b(1, through_input ? 1 : 0);
  auto still = [](double, ConstVectorRef, ConstVectorRef, VectorRef dx) { dx[0] = 0.0; };
  b.add_mode({.name = "below", .flow = still});
  b.add_mode({.name = "above", .flow = still});
  GuardFunction guard;
  if (through_input) {
    guard = [](double, ConstVectorRef, ConstVectorRef u, VectorRef g) { g[0] = u[0] - 0.99; };
  } else {
    guard = [](double t, ConstVectorRef, ConstVectorRef, VectorRef g) { g[0] = std::sin(2.0 * t) - 0.99; };
  }
  const double declared = through_input ? 0.0 : time_scale;
  b.add_transition({.name = "peak_in", .from = "below", .to = "above", .guard = guard,
                    .direction = CrossingDirection::rising, .time_scale = declared});
  b.add_transition({.name = "peak_out", .from = "above", .to = "below", .guard = guard,
                    .direction = CrossingDirection::falling, .time_scale = declared});
  return b.build();
}

// Crossings of sin(2t) = 0.99 in [0, 10]: in at asin(0.99)/2 + k pi, out at (pi - asin(0.99))/2 + k pi.
std::vector<double> peak_times() {
  std::vector<double> times;
  for (int k = 0; k < 3; ++k) {
    times.push_back(std::asin(0.99) / 2.0 + k * std::numbers::pi);
    times.push_back((std::numbers::pi - std::asin(0.99)) / 2.0 + k * std::numbers::pi);
  }
  return times;
}

EventDrivenSummary run(const HybridAutomaton& ha, Context& ctx, HybridArc& arc, int interior_checks = 4) {
  EventDrivenOptions opt;
  opt.t_end = 10.0;
  opt.interior_guard_checks = interior_checks;
  return simulate_event_driven(ha, ctx, opt, arc);
}

}  // namespace

TEST_CASE("a guard with explicit t and a declared time scale: all three windows of sin(2t) > 0.99 are found, in and out") {
  const auto ha = still_state_with_peak(false, 0.05);
  auto ctx = ha.make_context("below", Vector::Zero(1));
  HybridArc arc;
  const auto s = run(ha, ctx, arc);
  INFO(s.brief_report());
  REQUIRE(s.ok());
  CHECK(s.warnings.empty());
  const auto expected = peak_times();
  REQUIRE(arc.events().size() == expected.size());
  for (std::size_t k = 0; k < expected.size(); ++k) CHECK(arc.events()[k].time == Approx(expected[k]).epsilon(1e-9));
}

TEST_CASE("a guard reading the input: the input's time scale from Context::set_input is honoured") {
  const auto ha = still_state_with_peak(true, 0.0);
  auto ctx = ha.make_context("below", Vector::Zero(1));
  ctx.set_input([](double t, VectorRef u) { u[0] = std::sin(2.0 * t); }, /*time_scale=*/0.05);
  HybridArc arc;
  const auto s = run(ha, ctx, arc);
  INFO(s.brief_report());
  REQUIRE(s.ok());
  CHECK(s.warnings.empty());
  const auto expected = peak_times();
  REQUIRE(arc.events().size() == expected.size());
  for (std::size_t k = 0; k < expected.size(); ++k) CHECK(arc.events()[k].time == Approx(expected[k]).epsilon(1e-9));

  // The same declared in one call, make_context(mode, x0, t0, input, time_scale): the same run.
  auto made = ha.make_context("below", Vector::Zero(1), 0.0, [](double t, VectorRef u) { u[0] = std::sin(2.0 * t); }, 0.05);
  CHECK(made.input_time_scale() == 0.05);
  HybridArc arc_made;
  REQUIRE(run(ha, made, arc_made).ok());
  REQUIRE(arc_made.events().size() == arc.events().size());
  for (std::size_t k = 0; k < arc.events().size(); ++k) CHECK(arc_made.events()[k].time == arc.events()[k].time);
  CHECK_THROWS_WITH(ha.make_context("below", Vector::Zero(1), 0.0, {}, -1.0), Catch::Contains("time_scale"));
}

TEST_CASE("the guarantee at its edge: a window just longer than the time scale is found with no interior checks") {
  // sin(2t) > 0.99 holds on windows of width (pi - 2 asin 0.99) / 2 = 0.1415; a sampling interval
  // 1 % shorter, with interior_guard_checks = 0, still has a sample in each window.
  const double window = (std::numbers::pi - 2.0 * std::asin(0.99)) / 2.0;
  const auto ha = still_state_with_peak(false, window / 1.01);
  auto ctx = ha.make_context("below", Vector::Zero(1));
  HybridArc arc;
  const auto s = run(ha, ctx, arc, /*interior_checks=*/0);
  INFO(s.brief_report());
  REQUIRE(s.ok());
  const auto expected = peak_times();
  REQUIRE(arc.events().size() == expected.size());
  for (std::size_t k = 0; k < expected.size(); ++k) CHECK(arc.events()[k].time == Approx(expected[k]).epsilon(1e-9));
}

TEST_CASE("time-dependent guards without a declared time scale are reported, not silently trusted") {
  SECTION("explicit t") {
    const auto ha = still_state_with_peak(false, 0.0);
    auto ctx = ha.make_context("below", Vector::Zero(1));
    HybridArc arc;
    const auto s = run(ha, ctx, arc);
    INFO(s.brief_report());
  REQUIRE(s.ok());
    REQUIRE(!s.warnings.empty());
    CHECK(s.warnings[0].find("'peak_in'") != std::string::npos);
    CHECK(s.brief_report().find("warning: guard 'peak_in'") != std::string::npos);
  }
  SECTION("through an input set without a time scale") {
    const auto ha = still_state_with_peak(true, 0.0);
    auto ctx = ha.make_context("below", Vector::Zero(1));
    ctx.set_input([](double t, VectorRef u) { u[0] = std::sin(2.0 * t); });
    HybridArc arc;
    const auto s = run(ha, ctx, arc);
    INFO(s.brief_report());
  REQUIRE(s.ok());
    REQUIRE(!s.warnings.empty());
    CHECK(s.full_report().find("warning") != std::string::npos);
  }
  SECTION("a guard of the state only gives no warning") {
    const models::ThermostatParameters params{};
    const auto thermostat = models::thermostat(params);
    auto ctx = thermostat.make_context("heating", Vector::Constant(1, params.switch_on));
    HybridArc arc;
    EventDrivenOptions opt;
    opt.t_end = 20.0;
    const auto s = simulate_event_driven(thermostat, ctx, opt, arc);
    INFO(s.brief_report());
  REQUIRE(s.ok());
    REQUIRE(s.jumps > 4);
    CHECK(s.warnings.empty());
  }
}

TEST_CASE("bad time scales are refused, naming the culprit") {
  const auto ha = still_state_with_peak(true, 0.0);
  auto ctx = ha.make_context("below", Vector::Zero(1));
  CHECK_THROWS_WITH(ctx.set_input({}, -1.0), Catch::Contains("time_scale"));
  CHECK_THROWS_WITH(ctx.set_input({}, std::nan("")), Catch::Contains("time_scale"));
  CHECK_THROWS_WITH(still_state_with_peak(false, -0.1), Catch::Contains("'peak_in'") && Catch::Contains("time_scale"));
}
