// The behaviours commit e5f3c56 fixed that had no test: an `either` guard that starts on zero stays
// masked until it clears guard_zero_band (noise inside the band never fires it), and an invariant
// that returns NaN is reported as such, naming the mode and the component, not as "left the
// invariant".
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include "hysim/core/hybrid_automaton.hpp"
#include "hysim/solvers/event_driven.hpp"

using namespace hysim;
using Catch::Contains;

namespace {

// x = amplitude sin(10 t) from x = 0, with an `either` guard g = x into a mode without exits.
HybridAutomaton oscillating_on_either_guard(double amplitude) {
  HybridAutomaton::Builder b(1);
  const auto flow = [amplitude](double t, ConstVectorRef, ConstVectorRef, VectorRef dx) {
    dx[0] = 10.0 * amplitude * std::cos(10.0 * t);
  };
  b.add_mode({.name = "start", .flow = flow});
  b.add_mode({.name = "crossed", .flow = flow});
  b.add_transition({.name = "cross", .from = "start", .to = "crossed",
                    .guard = [](double, ConstVectorRef x, ConstVectorRef, VectorRef g) { g[0] = x[0]; },
                    .direction = CrossingDirection::either});
  return b.build();
}

HybridArc run_oscillation(double amplitude, EventDrivenSummary& summary) {
  const HybridAutomaton ha = oscillating_on_either_guard(amplitude);
  auto ctx = ha.make_context("start", Vector::Zero(1));
  EventDrivenOptions opt;
  opt.t_end = 3.0;
  opt.rtol = 1e-10;
  opt.atol = 1e-24;  // x is relative-accurate even at 1e-15, so the band, not the solver, decides
  opt.max_step = 0.01;
  HybridArc arc;
  summary = simulate_event_driven(ha, ctx, opt, arc);
  return arc;
}

}  // namespace

TEST_CASE("an either guard that starts on zero and wobbles inside guard_zero_band never fires") {
  // 5e-15 < guard_zero_band = 1e-14: thirty sign changes in [0, 3], all of them noise. Unmasking on
  // the sign alone (the old rule) would take the first one for the side it left and fire on the next.
  EventDrivenSummary s;
  const HybridArc arc = run_oscillation(5e-15, s);
  REQUIRE(s.ok());
  CHECK(s.t_final == 3.0);
  CHECK(arc.events().empty());
}

TEST_CASE("an either guard that starts on zero and leaves the band fires at its first real crossing") {
  // The same flow with amplitude 1e-3: it clears the band at once and crosses back at t = pi/10.
  EventDrivenSummary s;
  const HybridArc arc = run_oscillation(1e-3, s);
  REQUIRE(s.ok());
  REQUIRE(arc.events().size() == 1);
  CHECK(arc.events()[0].time == Approx(std::acos(-1.0) / 10.0).epsilon(1e-7));
  CHECK(arc.event_label(0) == "cross");
}

TEST_CASE("an invariant that returns NaN stops the run as non_finite_state, naming mode and component") {
  HybridAutomaton::Builder b(1);
  b.add_mode({.name = "guarded",
              .flow = [](double, ConstVectorRef, ConstVectorRef, VectorRef dx) { dx[0] = 1.0; },
              .invariant =
                  [](double, ConstVectorRef x, ConstVectorRef, VectorRef c) {
                    c[0] = 10.0 - x[0];  // always inside
                    c[1] = x[0] < 0.5 ? 1.0 : std::numeric_limits<double>::quiet_NaN();
                  },
              .invariant_dim = 2});
  const HybridAutomaton ha = b.build();
  auto ctx = ha.make_context("guarded", Vector::Zero(1));
  EventDrivenOptions opt;
  opt.t_end = 2.0;
  HybridArc arc;
  const EventDrivenSummary s = simulate_event_driven(ha, ctx, opt, arc);
  CHECK(s.termination == Termination::non_finite_state);
  CHECK_THAT(s.message, Contains("invariant of mode 'guarded' returned NaN in component 1"));
  CHECK(s.t_final >= 0.5);
  CHECK(s.t_final < 2.0);
  CHECK(std::isfinite(ctx.state()[0]));
}
