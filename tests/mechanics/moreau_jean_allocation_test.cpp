// The Moreau–Jean step loop allocates nothing: a run ten times longer makes exactly as many heap
// allocations as a short one once the arc has room (the ball at rest: one contact, closed-form
// solve; the touching cradle of 8: the coupled LCP every step).
#include <catch2/catch.hpp>

#include "../support/allocation_counter.hpp"
#include "hysim/models/mechanical_model.hpp"
#include "hysim/solvers/moreau_jean.hpp"

using namespace hysim;

namespace {

long allocations_for(const models::MechanicalModel& m, double t_end, double h) {
  MoreauJeanOptions options;
  options.h = h;
  options.record_every = 0;  // events only: the arc's growth is the events'
  MoreauJeanStepper stepper(m.system, options);
  MoreauJeanState state = make_moreau_jean_state(m.system, m.q0, m.v0);
  HybridArc arc({}, m.system.state_dim());  // of the system's dimension, so the reservation is kept
  arc.reserve(1000, 1000);
  stepper.advance_to(0.0, state, arc);  // names the modes and labels in the arc
  const long before = test::heap_allocations();
  stepper.advance_to(t_end, state, arc);
  return test::heap_allocations() - before;
}

}  // namespace

TEST_CASE("Moreau-Jean runs allocate the same whatever their length", "[moreau_jean][allocation]") {
  HYSIM_SKIP_UNLESS_COUNTING_ALLOCATIONS();
  constexpr double h = 1.0 / 1024.0;  // t_end / h exact: no shortened last step
  // The ball from rest on the floor: held every step.
  models::MechanicalModel ball = models::ball_on_floor();
  ball.q0 = Vector::Zero(1);
  CHECK(allocations_for(ball, 1.0, h) == allocations_for(ball, 10.0, h));
  // Eight touching balls pushed together: eight contacts coupled in every step's LCP.
  models::MechanicalModel cradle = models::newton_cradle({.balls = 8, .gap = 0.0, .restitution = 0.0, .v0 = 1.0});
  cradle.system.f0 = Vector::Zero(8);
  cradle.system.f0[0] = 1.0;  // a constant push on the first ball keeps every contact pressed
  CHECK(allocations_for(cradle, 1.0, h) == allocations_for(cradle, 10.0, h));
}
