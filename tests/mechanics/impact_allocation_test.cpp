// The event-driven impact solver's step loop allocates nothing: a run ten times longer makes as
// many heap allocations as a short one (the oscillator held on its stop and then impacting once
// per period: CVODE steps with a held contact's force as a root, events, restarts).
#include <catch2/catch.hpp>

#include "../support/allocation_counter.hpp"
#include "hysim/models/mechanical_model.hpp"
#include "hysim/solvers/impact_event_driven.hpp"

using namespace hysim;

namespace {

long allocations_for(double periods, long& events) {
  const models::MechanicalModel osc = models::impact_oscillator({.omega = 2.5, .r = 0.8, .sigma = 0.0});
  EventDrivenOptions options;
  options.t_end = periods * 2.0 * M_PI / 2.5;
  ImpactEventDriven solver(osc.system, options);
  ImpactState state = solver.make_state(osc.q0, osc.v0, 0.0, osc.input, osc.input_time_scale);
  HybridArc arc({}, 2);  // of this state dimension, so that the run keeps its reservation
  arc.reserve(10000, 10000);
  const long before = test::heap_allocations();
  solver.run(state, arc);
  events = static_cast<long>(arc.events().size());
  return test::heap_allocations() - before;
}

}  // namespace

TEST_CASE("impact event-driven runs allocate the same whatever their length", "[impact_event_driven][allocation]") {
  HYSIM_SKIP_UNLESS_COUNTING_ALLOCATIONS();
  long short_events = 0, long_events = 0;
  const long short_run = allocations_for(10, short_events);
  const long long_run = allocations_for(100, long_events);
  INFO(short_events << " events: " << short_run << " allocations; " << long_events << " events: " << long_run);
  CHECK(long_events > 5 * short_events);
  CHECK(long_run == short_run);
}
