// The hybrid strategy (simulate_impacts_hybrid) on a model of the test's own: a ball on a floor
// lifted now and then by a force, so that it flies, bounces to rest (an accumulation) and is
// lifted again. With the event-driven Zeno completion switched off, each accumulation is handed
// to Moreau–Jean and each lift-off back to event-driven; the result is checked against the
// event-driven run with completion (an independent path through the same physics).
#include <catch2/catch.hpp>

#include <cmath>

#include "hysim/models/mechanical_model.hpp"
#include "hysim/solvers/impact_hybrid.hpp"

using namespace hysim;

namespace {

// m h'' = -m g + u(t), u = 12 max(0, sin t)^4: a short push each period that lifts the ball
// when it exceeds g (from t = 1.256 for 0.63 s); it lands and bounces to rest before the next.
LinearMechanicalSystem lifted_ball() {
  LinearMechanicalSystem s;
  s.M = Matrix::Identity(1, 1);
  s.f0 = Vector::Constant(1, -9.81);
  s.F = Matrix::Identity(1, 1);
  s.W = Matrix::Identity(1, 1);
  s.g0 = Vector::Zero(1);
  s.restitution = Vector::Constant(1, 0.5);
  s.contact_names = {"floor"};
  return s;
}

void lift(double t, VectorRef u) {
  const double s = std::max(0.0, std::sin(t));
  u[0] = 12.0 * s * s * s * s;
}

}  // namespace

TEST_CASE("hybrid impacts: accumulations go to Moreau-Jean and lift-offs back, logged, and the ball does what the completed event-driven run says",
          "[impact_hybrid]") {
  const LinearMechanicalSystem ball = lifted_ball();
  const double t_end = 4.0 * M_PI;  // two lifts
  HybridImpactOptions options;
  options.event.t_end = t_end;
  options.event.rtol = 1e-10;
  options.event.atol = 1e-14;
  options.impact.complete_zeno = false;
  options.moreau_jean.h = 1e-5;
  options.moreau_jean.record_every = 100;
  HybridArc arc;
  const HybridImpactSummary hybrid = simulate_impacts_hybrid(ball, Vector::Zero(1), Vector::Zero(1), options, arc, lift, 1.0);
  INFO(hybrid.brief_report());
  REQUIRE(hybrid.ok());
  // Two accumulations (one per lift), each one switch there and one back at the next lift-off.
  REQUIRE(hybrid.switches.size() >= 3);
  CHECK(hybrid.switches[0].from == "event");
  CHECK(hybrid.switches[0].to == "moreau-jean");
  CHECK(hybrid.switches[1].from == "moreau-jean");
  CHECK(hybrid.switches[1].to == "event");
  CHECK(hybrid.accumulations.empty());
  // The reference: event-driven throughout, accumulations completed.
  EventDrivenOptions reference_options = options.event;
  ImpactEventDriven reference(ball, reference_options);
  ImpactState state = reference.make_state(Vector::Zero(1), Vector::Zero(1), 0.0, lift, 1.0);
  HybridArc reference_arc;
  REQUIRE(reference.run(state, reference_arc).ok());
  REQUIRE(reference.accumulations().size() == 2);
  // Lift-off times (contact->free) agree to the Moreau–Jean step; the final state too.
  std::vector<double> lifts_hybrid, lifts_reference;
  for (std::size_t i = 0; i < arc.events().size(); ++i)
    if (arc.event_label(i) == "contact->free") lifts_hybrid.push_back(arc.event_time(i));
  for (std::size_t i = 0; i < reference_arc.events().size(); ++i)
    if (reference_arc.event_label(i) == "contact->free") lifts_reference.push_back(reference_arc.event_time(i));
  REQUIRE(lifts_reference.size() == 2);
  REQUIRE(lifts_hybrid.size() >= 2);
  CHECK(lifts_hybrid.front() == Approx(lifts_reference.front()).margin(1e-9));  // the first lift is event-driven in both
  CHECK(std::abs(lifts_hybrid.back() - lifts_reference.back()) < 3 * options.moreau_jean.h);
  CHECK(std::abs(hybrid.q[0] - state.q[0]) < 1e-3);
  // One arc through both paradigms: its times never go back.
  long backwards = 0;
  for (std::size_t i = 1; i < arc.size(); ++i) backwards += arc.time(i) < arc.time(i - 1);
  CHECK(backwards == 0);
}

TEST_CASE("hybrid impacts: the paper's beam against a rigid stop, where event-driven alone stops at the chatter", "[impact_hybrid][beam]") {
  const models::MechanicalModel beam = models::beam_with_stop();
  EventDrivenOptions event;
  event.t_end = beam.t_end;
  // Event-driven alone, at CVODE's default tolerances: the chatter at the stop (three coupled
  // modes) is not a geometric sequence, so it is a Zeno stop that says what to do.
  ImpactEventDriven alone(beam.system, event);
  ImpactState state = alone.make_state(beam.q0, beam.v0, 0.0, beam.input, beam.input_time_scale);
  HybridArc arc_alone;
  const EventDrivenSummary stopped = alone.run(state, arc_alone);
  REQUIRE(stopped.termination == Termination::zeno);
  CHECK_THAT(stopped.message, Catch::Contains("run Moreau-Jean"));
  // The hybrid strategy hands that chatter to Moreau–Jean and reaches the end.
  HybridImpactOptions options;
  options.event = event;
  options.moreau_jean.h = 1e-5;
  options.moreau_jean.record_every = 0;
  HybridArc arc;
  const HybridImpactSummary hybrid = simulate_impacts_hybrid(beam.system, beam.q0, beam.v0, options, arc, beam.input, beam.input_time_scale);
  INFO(hybrid.brief_report());
  REQUIRE(hybrid.ok());
  REQUIRE(!hybrid.switches.empty());
  CHECK(hybrid.switches.front().t == Approx(stopped.t_final).epsilon(1e-12));
  CHECK(hybrid.moreau_jean_steps > 0);
  // Never penetrating beyond Moreau–Jean's O(h) at the end.
  CHECK(beam.system.gaps(hybrid.q)[0] > -1e-6);
}

TEST_CASE("hybrid impacts: a Moreau-Jean step longer than the input's time scale is refused before anything runs", "[impact_hybrid][errors]") {
  // The oscillator has no accumulation at omega = 2.5, so Moreau–Jean would never run: the step
  // must still be refused, not accepted until the first accumulation hands it over.
  const models::MechanicalModel osc = models::impact_oscillator();
  HybridImpactOptions options;
  options.event.t_end = 10.0;
  options.moreau_jean.h = 1.0;  // the input's time scale is 1 / omega = 0.4
  HybridArc arc;
  CHECK_THROWS_WITH(simulate_impacts_hybrid(osc.system, osc.q0, osc.v0, options, arc, osc.input, osc.input_time_scale),
                    Catch::Contains("take h <= 0.4"));
  CHECK(arc.empty());
}

TEST_CASE("hybrid impacts: more held contacts than max_held_contacts go to Moreau-Jean, with the reason", "[impact_hybrid]") {
  // Three unit masses dropped onto a floor and onto each other, e = 0: they land one by one and
  // end as a resting stack with all three contacts held (floor|b0, b0|b1, b1|b2).
  LinearMechanicalSystem stack;
  stack.M = Matrix::Identity(3, 3);
  stack.f0 = Vector::Constant(3, -9.81);
  stack.W.resize(3, 3);
  stack.W << 1, -1, 0, 0, 1, -1, 0, 0, 1;
  stack.g0 = Vector::Zero(3);
  stack.restitution = Vector::Zero(3);
  stack.contact_names = {"floor|b0", "b0|b1", "b1|b2"};
  const Vector q0 = (Vector(3) << 0.1, 0.3, 0.6).finished(), v0 = Vector::Zero(3);
  EventDrivenOptions event;
  event.t_end = 2.0;
  // Event-driven without a limit: the stack at rest, every gap 0 exactly.
  {
    ImpactEventDriven solver(stack, event);
    ImpactState s = solver.make_state(q0, v0);
    HybridArc arc;
    REQUIRE(solver.run(s, arc).ok());
    CHECK(contact_phase_name(stack, s.phases) == "contact:floor|b0+b0|b1+b1|b2");
    CHECK(stack.gaps(s.q).cwiseAbs().maxCoeff() < 1e-12);
  }
  // With max_held_contacts = 2 it stops when the third contact closes...
  ImpactOptions limited;
  limited.max_held_contacts = 2;
  {
    ImpactEventDriven solver(stack, event, limited);
    ImpactState s = solver.make_state(q0, v0);
    HybridArc arc;
    const EventDrivenSummary summary = solver.run(s, arc);
    CHECK(summary.termination == Termination::contact_limit);
    CHECK_THAT(summary.message, Catch::Contains("3 contacts held (floor|b0, b0|b1, b1|b2), more than max_held_contacts = 2"));
    CHECK(summary.t_final < 1.0);
  }
  // ... and the hybrid strategy hands the stack to Moreau-Jean there and runs to the end.
  HybridImpactOptions options;
  options.event = event;
  options.impact = limited;
  options.moreau_jean.h = 1e-4;
  HybridArc arc;
  const HybridImpactSummary summary = simulate_impacts_hybrid(stack, q0, v0, options, arc);
  REQUIRE(summary.ok());
  REQUIRE(summary.switches.size() == 1);
  CHECK(summary.switches[0].from == "event");
  CHECK(summary.switches[0].to == "moreau-jean");
  CHECK_THAT(summary.switches[0].reason, Catch::Contains("more than max_held_contacts = 2"));
  CHECK(summary.moreau_jean_steps > 0);
  CHECK(summary.v.cwiseAbs().maxCoeff() < 1e-9);
  CHECK(stack.gaps(summary.q).minCoeff() > -1e-6);
  CHECK(stack.gaps(summary.q).maxCoeff() < 1e-6);
}
