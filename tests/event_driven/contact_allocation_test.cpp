// The per-contact event-driven step loop (RHS, roots, Jacobian, events, CVODE restarts)
// allocates nothing once warm. What is excluded, precisely: the solver's first run (it creates
// its CVODE integrator, names the region vectors it visits, makes their mode-table keys, the
// event labels and, for a general H G, the LU factors of the stuck sets), and the arc's growth
// (reserved here). A second run of the same solver over the same horizon on the same cleared
// arc visits the same region vectors, so it must allocate nothing but the summary it returns.
#include <catch2/catch.hpp>

#include <cmath>

#include "../support/allocation_counter.hpp"
#include "hysim/core/set_valued/piecewise_linear_maps.hpp"
#include "hysim/models/friction_chain.hpp"
#include "hysim/solvers/contact_event_driven.hpp"

using namespace hysim;

namespace {

struct Counted {
  long allocations = 0;
  EventDrivenSummary summary;
  long region_vectors = 0;
};

Counted counted_run(ContactEventDriven& solver, const ContactState& start, HybridArc& arc) {
  ContactState state = start;  // copied before counting: the copy allocates
  arc.clear();
  const long before = test::heap_allocations();
  EventDrivenSummary s = solver.run(state, arc);
  const long used = test::heap_allocations() - before;
  return {used, std::move(s), solver.stats().region_vectors_visited};
}

void check_warm_run_allocates_nothing(const LureSystem& system, const DiagonalMap& map, const Vector& x0, InputSignal input,
                                      double t_end, long min_jumps) {
  EventDrivenOptions options;
  options.t_end = t_end;
  options.max_step = 0.01;
  options.interior_guard_checks = 0;  // explicit: none (as unset)
  ContactEventDriven solver(LureInclusion{system, map}, options);
  const ContactState start = solver.make_state(x0, 0.0, std::move(input));
  HybridArc arc(std::vector<std::string>{}, system.state_dim());
  arc.reserve(100000, 10000);
  const Counted first = counted_run(solver, start, arc);
  REQUIRE(first.summary.ok());
  const Counted warm = counted_run(solver, start, arc);
  REQUIRE(warm.summary.ok());
  INFO("first run: " << first.allocations << " allocations; warm run: " << warm.allocations << " allocations, "
                     << warm.summary.steps << " steps, " << warm.summary.jumps << " events, " << warm.region_vectors
                     << " region vectors");
  REQUIRE(warm.summary.jumps >= min_jumps);
  REQUIRE(warm.summary.jumps == first.summary.jumps);
  REQUIRE(warm.region_vectors == first.region_vectors);  // no new region vector: nothing excluded in the warm run
  CHECK(first.allocations > 0);  // the counter is live: the first run creates CVODE and names modes
  // The one thing a warm run allocates is its returned summary (the default message string).
  const long before = test::heap_allocations();
  const EventDrivenSummary fresh;
  const long summary_allocations = test::heap_allocations() - before;
  CHECK(summary_allocations <= 1);
  CHECK(warm.allocations == summary_allocations);
}

}  // namespace

TEST_CASE("a warm contact event-driven run of a 16-mass friction chain allocates nothing", "[allocation][contacts]") {
  HYSIM_SKIP_UNLESS_COUNTING_ALLOCATIONS();
  const models::InclusionModel chain = models::friction_chain_model({.N = 16});
  check_warm_run_allocates_nothing(chain.inclusion.system, chain.inclusion.map, chain.x0, chain.input, 10.0, 10);
}

TEST_CASE("a warm contact event-driven run with coupled multipliers (LU per stuck set) allocates nothing",
          "[allocation][contacts]") {
  HYSIM_SKIP_UNLESS_COUNTING_ALLOCATIONS();
  Matrix A = Matrix::Zero(4, 4), B = Matrix::Zero(4, 1), H = Matrix::Zero(2, 4);
  A(0, 2) = A(1, 3) = 1.0;
  A(2, 0) = -2.0, A(2, 1) = 1.0, A(3, 0) = 1.0, A(3, 1) = -1.0;
  B(2, 0) = 1.0;
  H(0, 2) = 1.0;
  H(1, 2) = -1.0, H(1, 3) = 1.0;
  const LureSystem system{.A = A, .B = B, .C = Matrix::Zero(0, 4), .G = H.transpose(), .H = H};
  const DiagonalMap map = DiagonalMap::product(SignMap(-0.3, 0.3), SignMap(-0.15, 0.15));
  check_warm_run_allocates_nothing(system, map, Vector::Zero(4), [](double t, VectorRef u) { u[0] = 1.2 * std::sin(1.5 * t); },
                                   12.0, 6);
}
