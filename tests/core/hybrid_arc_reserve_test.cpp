// HybridArc's reservation survives a solver giving a default-constructed arc its dimension
// (HybridArc::reset): a caller's reserve() on HybridArc() is what makes a long run allocation-free.
#include <catch2/catch.hpp>

#include "../support/allocation_counter.hpp"
#include "hysim/core/errors.hpp"
#include "hysim/core/hybrid_arc.hpp"
#include "hysim/models/mechanical_model.hpp"
#include "hysim/solvers/moreau_jean.hpp"

using namespace hysim;

TEST_CASE("HybridArc: reset keeps what reserve asked for, for the dimension it is given", "[hybrid_arc][allocation]") {
  HYSIM_SKIP_UNLESS_COUNTING_ALLOCATIONS();
  HybridArc arc;
  arc.reserve(1000, 100);
  arc.reset({"a", "b"}, 3);
  CHECK(arc.state_dim() == 3);
  CHECK(arc.mode_names().size() == 2);
  const Vector x = Vector::Constant(3, 1.0);
  const std::size_t label = arc.add_label("go");
  const long before = test::heap_allocations();
  for (int i = 0; i < 1000; ++i) arc.add_sample(0.001 * i, 0, 0, x);
  for (int i = 0; i < 100; ++i) arc.add_event(0.01 * i, i, 0, 1, label, x, x);
  CHECK(test::heap_allocations() == before);
  CHECK(arc.size() == 1000);
}

TEST_CASE("HybridArc: reset refuses a dimension below 1", "[hybrid_arc]") {
  HybridArc arc;
  CHECK_THROWS_AS(arc.reset({}, 0), ArgumentError);
}

TEST_CASE("HybridArc: a Moreau-Jean run on a default-constructed, reserved arc allocates the same whatever its length", "[hybrid_arc][allocation]") {
  HYSIM_SKIP_UNLESS_COUNTING_ALLOCATIONS();
  // An elastic ball bounces about once a second: 10 events in 10 s, 100 in 100 s; the events only
  // are recorded, so the arc's growth is theirs.
  const models::MechanicalModel ball = models::ball_on_floor({.restitution = 1.0});
  const auto allocations = [&](double t_end) {
    MoreauJeanOptions options;
    options.h = 1.0 / 1024.0;
    options.record_every = 0;
    MoreauJeanStepper stepper(ball.system, options);
    MoreauJeanState state = make_moreau_jean_state(ball.system, ball.q0, ball.v0);
    HybridArc arc;  // no dimension yet: the stepper gives it one
    arc.reserve(1000, 1000);
    stepper.advance_to(0.0, state, arc);
    const long before = test::heap_allocations();
    stepper.advance_to(t_end, state, arc);
    return test::heap_allocations() - before;
  };
  CHECK(allocations(10.0) == allocations(100.0));
}
