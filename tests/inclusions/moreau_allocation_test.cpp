// The Moreau step loop allocates nothing: a run ten times longer (ten times the steps, several times the phase
// changes) makes exactly as many heap allocations as a short one, once the arc has room.
#include <catch2/catch.hpp>


#include "../support/allocation_counter.hpp"
#include "hysim/core/set_valued/loop_transformation.hpp"
#include "hysim/models/belt_friction.hpp"
#include "hysim/solvers/moreau.hpp"


using namespace hysim;

TEST_CASE("Moreau runs allocate the same whatever their length", "[moreau][allocation]") {
#ifdef HYSIM_SANITIZED
  SUCCEED("allocation counting is off under the sanitizers, which replace operator new");
#else
  const models::InclusionModel belt = models::belt_friction_model();
  const LoopTransformation lt = loop_transform(belt.system, belt.map);
  auto count_for = [&](double t_end, long& phase_changes) {
    HybridArc arc(lt.map.phase_names(), 2);
    arc.reserve(200000, 1000);
    arc.add_label("slip-->stick");  // labels are registered once per kind of change, at its first occurrence
    arc.add_label("stick->slip-");
    MoreauState state = make_moreau_state(lt.system, lt.map, belt.x0, 0.0, belt.input);
    MoreauOptions options;
    options.h = 1e-3;
    options.t_end = t_end;
    const long before = test::heap_allocations();
    const MoreauSummary summary = simulate_moreau(lt.system, lt.map, state, options, arc);
    const long used = test::heap_allocations() - before;
    REQUIRE(summary.ok());
    phase_changes = summary.phase_changes;
    return used;
  };
  long short_changes = 0, long_changes = 0;
  const long short_run = count_for(12.0, short_changes);
  const long long_run = count_for(120.0, long_changes);
  INFO("short run: " << short_run << " allocations, " << short_changes << " phase changes; long run: " << long_run
                     << " allocations, " << long_changes << " phase changes");
  REQUIRE(long_changes >= 5 * short_changes);
  CHECK(short_run > 0);  // the counter works: set-up does allocate
  CHECK(long_run == short_run);
#endif
}
