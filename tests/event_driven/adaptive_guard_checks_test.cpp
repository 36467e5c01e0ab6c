// The adaptive in-step guard checks (EventDrivenOptions::adaptive_guard_checks): a step goes
// without interior samples only when its ends show every guard clear of zero by more than the
// guard's curvature allows. These tests compare runs with the test on and off.
#include <catch2/catch.hpp>

#include <cmath>

#include "hysim/solvers/event_driven.hpp"

using namespace hysim;

namespace {

// x'' = -x from x = (0, 1): x0(t) = sin t, amplitude 1. The rising guard x0 - level is positive
// only for a short window around each peak (t = pi/2 + 2 pi k), 2 acos(level) long: for level
// close to 1 both crossings fall inside one CVODE step.
HybridAutomaton oscillator(double level) {
  HybridAutomaton::Builder b(2);
  auto flow = [](double, ConstVectorRef x, ConstVectorRef, VectorRef dx) {
    dx[0] = x[1];
    dx[1] = -x[0];
  };
  b.add_mode({.name = "a", .flow = flow});
  b.add_mode({.name = "b", .flow = flow});
  b.add_transition({.name = "peak", .from = "a", .to = "b",
                    .guard = [level](double, ConstVectorRef x, ConstVectorRef, VectorRef g) { g[0] = x[0] - level; },
                    .direction = CrossingDirection::rising});
  b.add_transition({.name = "back", .from = "b", .to = "a",
                    .guard = [level](double, ConstVectorRef x, ConstVectorRef, VectorRef g) { g[0] = level - x[0]; },
                    .direction = CrossingDirection::rising});
  return b.build();
}

EventDrivenSummary run(const HybridAutomaton& ha, bool adaptive, HybridArc& arc, int interior_checks = 4) {
  EventDrivenOptions opt;
  opt.interior_guard_checks = interior_checks;
  opt.t_end = 40.0;
  opt.rtol = 1e-6;
  opt.atol = 1e-9;
  opt.adaptive_guard_checks = adaptive;
  auto ctx = ha.make_context("a", (Vector(2) << 0.0, 1.0).finished());
  const EventDrivenSummary s = simulate_event_driven(ha, ctx, opt, arc);
  REQUIRE(s.ok());
  return s;
}

}  // namespace

TEST_CASE("adaptive guard checks find the same narrow peak windows as sampling every step") {
  for (const double level : {0.99, 0.999, 0.9999}) {
    const auto ha = oscillator(level);
    HybridArc adaptive_arc, full_arc;
    const EventDrivenSummary adaptive = run(ha, true, adaptive_arc);
    const EventDrivenSummary full = run(ha, false, full_arc);
    INFO("level " << level << ": events " << adaptive_arc.events().size() << " / " << full_arc.events().size()
                  << ", interior crossings " << adaptive.interior_crossings << " / " << full.interior_crossings
                  << ", unsampled steps " << adaptive.steps_without_interior_checks << " of " << adaptive.steps);
    CHECK(full.steps_without_interior_checks == 0);
    CHECK(adaptive.steps_without_interior_checks > 0);  // the test does skip steps away from the peaks
    // 7 peaks in 40 s, each a pair of crossings: 14 jumps.
    CHECK(full_arc.events().size() == 14);
    REQUIRE(adaptive_arc.events().size() == full_arc.events().size());
    for (std::size_t k = 0; k < full_arc.events().size(); ++k)
      CHECK(adaptive_arc.events()[k].time == Approx(full_arc.events()[k].time).margin(1e-9));
  }
}

TEST_CASE("the narrowest peak windows fall inside one step: without interior checks they are missed") {
  const auto ha = oscillator(0.9999);
  HybridArc arc;
  const EventDrivenSummary s = run(ha, true, arc, 0);
  INFO("events " << arc.events().size());
  CHECK(arc.events().size() < 14);  // so the adaptive run above did find pairs CVODE cannot see
  CHECK(s.interior_crossings == 0);
}
