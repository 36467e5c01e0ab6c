// The step loop allocates nothing: a run ten times longer (ten times the steps and events) makes
// exactly as many heap allocations as a short one, once the arc has room for its samples.
#include <catch2/catch.hpp>

#include "../support/allocation_counter.hpp"
#include "hysim/models/thermostat.hpp"
#include "hysim/solvers/event_driven.hpp"


using namespace hysim;

TEST_CASE("event-driven runs allocate the same whatever their length") {
#ifdef HYSIM_SANITIZED
  SUCCEED("allocation counting is off under the sanitizers, which replace operator new");
#else
  const models::ThermostatParameters params{};
  const auto thermostat = models::thermostat(params);
  auto count_for = [&](double t_end, long& jumps) {
    HybridArc arc(thermostat.mode_names(), 1);
    arc.reserve(10000, 10000);
    auto ctx = thermostat.make_context("heating", Vector::Constant(1, params.switch_on));
    EventDrivenOptions opt;
    opt.t_end = t_end;
    const long before = test::heap_allocations();
    const auto s = simulate_event_driven(thermostat, ctx, opt, arc);
    const long used = test::heap_allocations() - before;
    REQUIRE(s.ok());
    jumps = s.jumps;
    return used;
  };
  long short_jumps = 0, long_jumps = 0;
  const long short_run = count_for(20.0, short_jumps);
  const long long_run = count_for(200.0, long_jumps);
  INFO("short run: " << short_run << " allocations, " << short_jumps << " jumps; long run: " << long_run
                     << " allocations, " << long_jumps << " jumps");
  REQUIRE(long_jumps >= 10 * short_jumps - 2);
  CHECK(short_run > 0);  // the counter works: set-up does allocate
  CHECK(long_run == short_run);
#endif
}
