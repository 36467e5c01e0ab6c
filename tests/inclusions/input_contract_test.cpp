// The input contract (core/input.hpp) read the same way by every paradigm: a time scale is 0
// (not declared) or positive and finite, a declared one is carried out or refused, and a constant
// input is recognised from its signal.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include "hysim/core/errors.hpp"
#include "hysim/core/input.hpp"
#include "hysim/core/set_valued/loop_transformation.hpp"
#include "hysim/core/set_valued/stick_slip_automaton.hpp"
#include "hysim/models/belt_friction.hpp"
#include "hysim/models/forced_friction.hpp"
#include "hysim/solvers/contact_event_driven.hpp"
#include "hysim/solvers/event_driven.hpp"
#include "hysim/solvers/moreau.hpp"

using namespace hysim;
using Catch::Contains;

TEST_CASE("Every paradigm refuses the same input time scales with the same words", "[input][contract]") {
  const models::InclusionModel forced = models::forced_friction_model();
  const HybridAutomaton automaton = models::stick_slip_automaton(forced);
  const ContactEventDriven contacts(forced.inclusion, EventDrivenOptions{});
  for (double bad : {std::numeric_limits<double>::infinity(), -1.0, std::nan("")}) {
    INFO("time scale " << bad);
    REQUIRE_THROWS_AS(automaton.make_context(forced.x0, 0.0, forced.input, bad), ArgumentError);
    REQUIRE_THROWS_AS(contacts.make_state(forced.x0, 0.0, forced.input, bad), ArgumentError);
    REQUIRE_THROWS_AS(make_moreau_state(forced.inclusion, forced.x0, 0.0, forced.input, bad), ArgumentError);
    REQUIRE_THROWS_WITH(automaton.make_context(forced.x0, 0.0, forced.input, bad), Contains("input_time_scale = "));
    REQUIRE_THROWS_WITH(contacts.make_state(forced.x0, 0.0, forced.input, bad), Contains("input_time_scale = "));
    REQUIRE_THROWS_WITH(make_moreau_state(forced.inclusion, forced.x0, 0.0, forced.input, bad), Contains("input_time_scale = "));
  }
  // Infinity never meant "constant": the message says where constancy comes from.
  const double inf = std::numeric_limits<double>::infinity();
  REQUIRE_THROWS_WITH(automaton.make_context(forced.x0, 0.0, forced.input, inf), Contains("recognised from its signal"));
  REQUIRE_THROWS_WITH(contacts.make_state(forced.x0, 0.0, forced.input, inf), Contains("recognised from its signal"));
  REQUIRE_THROWS_WITH(make_moreau_state(forced.inclusion, forced.x0, 0.0, forced.input, inf),
                      Contains("recognised from its signal"));
}

TEST_CASE("A declared input time scale is carried out by the event-driven paradigms and refused by a longer fixed step",
          "[input][contract]") {
  const models::InclusionModel forced = models::forced_friction_model();  // u = F0 sin(2 t)
  const double time_scale = 0.01, t_end = 2.0;
  EventDrivenOptions options;
  options.t_end = t_end;

  const HybridAutomaton automaton = models::stick_slip_automaton(forced);
  Context ctx = automaton.make_context(forced.x0, 0.0, forced.input, time_scale);
  HybridArc automaton_arc;
  const EventDrivenSummary automaton_run = simulate_event_driven(automaton, ctx, options, automaton_arc);
  REQUIRE(automaton_run.ok());
  CHECK(automaton_run.steps >= static_cast<long>(t_end / time_scale));

  ContactEventDriven contacts(forced.inclusion, options);
  ContactState contact_state = contacts.make_state(forced.x0, 0.0, forced.input, time_scale);
  HybridArc contact_arc;
  const EventDrivenSummary contact_run = contacts.run(contact_state, contact_arc);
  REQUIRE(contact_run.ok());
  CHECK(contact_run.steps >= static_cast<long>(t_end / time_scale));

  MoreauOptions coarse;
  coarse.h = 5 * time_scale;
  coarse.t_end = t_end;
  MoreauState state = make_moreau_state(forced.inclusion, forced.x0, 0.0, forced.input, time_scale);
  HybridArc moreau_arc;
  REQUIRE_THROWS_AS(simulate_moreau(forced.inclusion, state, coarse, moreau_arc), ArgumentError);
  REQUIRE_THROWS_WITH(simulate_moreau(forced.inclusion, state, coarse, moreau_arc),
                      Contains("longer than the input's declared time scale 0.01") && Contains("take h <= 0.01"));
  // The single steps of an online loop are held to it as advance_to is.
  MoreauStepper coarse_stepper(forced.inclusion, coarse);
  REQUIRE_THROWS_WITH(coarse_stepper.step(state), Contains("MoreauStepper::step: the step h = 0.05 is longer"));
  REQUIRE_THROWS_WITH(coarse_stepper.step(state, Vector::Zero(1), Vector::Zero(1)), Contains("MoreauStepper::step: the step"));
  REQUIRE_THROWS_WITH(coarse_stepper.step_to(state.t + 2 * time_scale, state), Contains("MoreauStepper::step_to: the step h = 0.02"));
  MoreauOptions fine = coarse;
  fine.h = time_scale;
  MoreauStepper fine_stepper(forced.inclusion, fine);
  CHECK(fine_stepper.step_to(state.t + time_scale, state).ok);
  CHECK(simulate_moreau(forced.inclusion, state, fine, moreau_arc).ok());
}

TEST_CASE("A constant input is recognised from its signal: a feedthrough D needs one in both event-driven paradigms",
          "[input][contract]") {
  CHECK(is_constant_input(InputSignal{}));
  CHECK(is_constant_input(constant_input(Vector::Constant(1, 0.2))));
  const InputSignal drifting = [](double t, VectorRef u) { u[0] = 0.2 + 0.01 * t; };
  CHECK_FALSE(is_constant_input(drifting));

  const models::InclusionModel belt = models::belt_friction_model();  // v = xdot - v_belt: D = -1
  REQUIRE(is_constant_input(belt.input));
  const HybridAutomaton automaton = models::stick_slip_automaton(belt);
  CHECK_FALSE(automaton.constant_input_reason().empty());
  CHECK_NOTHROW(automaton.make_context(belt.x0, 0.0, belt.input));
  REQUIRE_THROWS_AS(automaton.make_context(belt.x0, 0.0, drifting), ArgumentError);
  REQUIRE_THROWS_WITH(automaton.make_context(belt.x0, 0.0, drifting),
                      Contains("needs a constant input") && Contains("feedthrough") && Contains("constant_input(u)"));

  const ContactEventDriven contacts(belt.inclusion, EventDrivenOptions{});
  CHECK_NOTHROW(contacts.make_state(belt.x0, 0.0, belt.input));
  REQUIRE_THROWS_AS(contacts.make_state(belt.x0, 0.0, drifting), ArgumentError);
  REQUIRE_THROWS_WITH(contacts.make_state(belt.x0, 0.0, drifting), Contains("feedthrough") && Contains("constant_input(u)"));

  // The Moreau step takes u at the step's end, so it carries out a moving D u.
  const LoopTransformation loop = loop_transform(belt.inclusion);
  MoreauState state = make_moreau_state(loop.inclusion, belt.x0, 0.0, drifting);
  MoreauOptions options;
  options.t_end = 1.0;
  HybridArc arc;
  CHECK(simulate_moreau(loop.inclusion, state, options, arc).ok());
}
