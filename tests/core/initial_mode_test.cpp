// The initial mode follows from the state: make_context(x0) picks the mode whose invariant holds
// x0, on a boundary the one the flow moves into; a context in a mode x0 violates is refused.
#include <catch2/catch.hpp>
#include <vector>

#include <cmath>

#include "hysim/core/errors.hpp"
#include "hysim/core/piecewise_linear_system.hpp"
#include "hysim/models/paper_beam.hpp"
#include "hysim/solvers/event_driven.hpp"
#include "../support/one_sided_oscillator.hpp"

using namespace hysim;
using Catch::Contains;

namespace {

using test::one_sided_oscillator;

Vector state(double a, double b) { return (Vector(2) << a, b).finished(); }

}  // namespace

TEST_CASE("PWL: the mode follows from H^T x0, on the plane from the side the flow moves into", "[core][initial_mode]") {
  const HybridAutomaton pwl = to_hybrid_automaton(PwlSystem::from(one_sided_oscillator()));
  CHECK(pwl.mode(pwl.initial_mode(0.0, state(-0.3, 0.0))).name == "mode1");
  CHECK(pwl.mode(pwl.initial_mode(0.0, state(0.3, 0.0))).name == "mode2");
  // On the plane the first derivative of H^T x decides: x1' = x2.
  CHECK(pwl.mode(pwl.initial_mode(0.0, state(0.0, 1.0))).name == "mode2");
  CHECK(pwl.mode(pwl.initial_mode(0.0, state(0.0, -1.0))).name == "mode1");
  // x1' = 0 too: the second derivative x1'' = u decides (a push by the input).
  const InputSignal push = [](double, VectorRef u) { u[0] = 1.0; };
  const InputSignal pull = [](double, VectorRef u) { u[0] = -1.0; };
  CHECK(pwl.mode(pwl.initial_mode(0.0, state(0.0, 0.0), push)).name == "mode2");
  CHECK(pwl.mode(pwl.initial_mode(0.0, state(0.0, 0.0), pull)).name == "mode1");
  // Third derivative: u(t) = sin t starts at 0, x1''' = u'(0) = 1.
  const InputSignal sine = [](double t, VectorRef u) { u[0] = std::sin(t); };
  CHECK(pwl.mode(pwl.initial_mode(0.0, state(0.0, 0.0), sine)).name == "mode2");
  const InputSignal minus_sine = [](double t, VectorRef u) { u[0] = -std::sin(t); };
  CHECK(pwl.mode(pwl.initial_mode(0.0, state(0.0, 0.0), minus_sine)).name == "mode1");
  // Fourth derivative: u(t) = 1 - cos t has u(0) = u'(0) = 0, so x1'''' = u''(0) = 1 decides.
  const InputSignal ramp_up = [](double t, VectorRef u) { u[0] = 1.0 - std::cos(t); };
  const InputSignal ramp_down = [](double t, VectorRef u) { u[0] = std::cos(t) - 1.0; };
  CHECK(pwl.mode(pwl.initial_mode(0.0, state(0.0, 0.0), ramp_up)).name == "mode2");
  CHECK(pwl.mode(pwl.initial_mode(0.0, state(0.0, 0.0), ramp_down)).name == "mode1");
  // At rest at the origin without input both modes stay on the plane: ambiguous, and said so.
  CHECK_THROWS_AS(pwl.initial_mode(0.0, state(0.0, 0.0)), ModelError);
  CHECK_THROWS_WITH(pwl.make_context(state(0.0, 0.0)), Contains("'mode1', 'mode2'") && Contains("name the mode"));
}

TEST_CASE("PWL: a context in a mode whose region x0 is not in is refused, by make_context and by the solver",
          "[core][initial_mode]") {
  const HybridAutomaton pwl = to_hybrid_automaton(PwlSystem::from(one_sided_oscillator()));
  // H^T x0 = -1: mode1's region. Started in mode2 it used to run on A2 with 0 events.
  CHECK_THROWS_WITH(pwl.make_context("mode2", state(-1.0, 0.0)),
                    Contains("outside the invariant of mode 'mode2'") && Contains("component 0 = -1"));
  Context ctx = pwl.make_context(state(-1.0, 0.0));
  CHECK(pwl.mode(ctx.mode()).name == "mode1");
  ctx.set_mode(pwl.mode_id("mode2"));  // behind make_context's back
  EventDrivenOptions options;
  options.t_end = 5.0;
  HybridArc arc;
  const EventDrivenSummary summary = simulate_event_driven(pwl, ctx, options, arc);
  CHECK(summary.termination == Termination::left_invariant);
  CHECK(ctx.time() == 0.0);
  // The right mode runs to the end, switching at the plane (the region invariant never stops it).
  Context good = pwl.make_context(state(-1.0, 0.0));
  HybridArc good_arc;
  options.t_end = 20.0;
  const EventDrivenSummary run = simulate_event_driven(pwl, good, options, good_arc);
  CHECK(run.ok());
  CHECK(run.jumps >= 4);
}

TEST_CASE("modes without invariants: one is chosen, several are ambiguous", "[core][initial_mode]") {
  HybridAutomaton::Builder one(1);
  one.add_mode({.name = "only", .flow = [](double, ConstVectorRef, ConstVectorRef, VectorRef dx) { dx[0] = 1.0; }});
  const HybridAutomaton single = one.build();
  CHECK(single.make_context(Vector::Zero(1)).mode() == 0);

  HybridAutomaton::Builder two(1);
  two.add_mode({.name = "a", .flow = [](double, ConstVectorRef, ConstVectorRef, VectorRef dx) { dx[0] = 1.0; }});
  two.add_mode({.name = "b", .flow = [](double, ConstVectorRef, ConstVectorRef, VectorRef dx) { dx[0] = -1.0; }});
  CHECK_THROWS_WITH(two.build().make_context(Vector::Zero(1)), Contains("2 modes ('a', 'b')"));
  CHECK(two.build().admissible_modes(0.0, Vector::Zero(1)) == std::vector<ModeId>{0, 1});
  CHECK(single.admissible_modes(0.0, Vector::Zero(1)) == std::vector<ModeId>{0});

  HybridAutomaton::Builder none(1);
  none.add_mode({.name = "positive",
                 .flow = [](double, ConstVectorRef, ConstVectorRef, VectorRef dx) { dx[0] = 0.0; },
                 .invariant = [](double, ConstVectorRef x, ConstVectorRef, VectorRef c) { c[0] = x[0]; },
                 .invariant_dim = 1});
  CHECK_THROWS_WITH(none.build().make_context(Vector::Constant(1, -2.0)),
                    Contains("no mode admits x0") && Contains("'positive'") && Contains("-2"));
  CHECK(none.build().admissible_modes(0.0, Vector::Constant(1, -2.0)).empty());
  CHECK_THROWS_WITH(single.make_context(Vector::Zero(2)), Contains("x0 has 2 entries"));
  CHECK_THROWS_WITH(single.admissible_modes(0.0, Vector::Zero(2)), Contains("x0 has 2 entries"));
}

TEST_CASE("the paper's beam at rest starts in the mode the forcing moves it into, without a switch", "[core][initial_mode][paper]") {
  const models::PaperBeam beam = models::paper_beam();
  const HybridAutomaton plant = to_hybrid_automaton(PwlSystem::from(beam.system()));
  const InputSignal forcing = [&](double t, VectorRef u) { u[0] = beam.input(t); };
  // u = u0 sin(omega t) >= 0 just after 0 pushes q_mid = H^T x up (mode2, free beam): q_mid''' = u'(0) h^T M^-1 h > 0.
  REQUIRE((beam.h.transpose() * beam.M_r.inverse() * beam.h)(0, 0) > 0.0);
  Context ctx = plant.make_context(beam.x0, 0.0, forcing);
  CHECK(plant.mode(ctx.mode()).name == "mode2");
  EventDrivenOptions options;
  options.t_end = 0.1;
  options.rtol = 1e-10;
  options.atol = 1e-14;
  HybridArc arc;
  const EventDrivenSummary summary = simulate_event_driven(plant, ctx, options, arc);
  REQUIRE(summary.ok());
  REQUIRE_FALSE(arc.events().empty());
  // The first switch is the beam coming back down through q_mid = 0, half a forcing period on, not a jump at t = 0.
  CHECK(arc.event_label(0) == "enter_mode1");
  CHECK(arc.events()[0].time > 0.25 / beam.excitation_frequency_hz);
}
