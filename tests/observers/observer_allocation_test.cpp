// The online observers' steps allocate nothing once constructed (the counting allocator).
#include <catch2/catch.hpp>

#include "../support/allocation_counter.hpp"
#include "hysim/core/set_valued/loop_transformation.hpp"
#include "hysim/core/set_valued/piecewise_linear_maps.hpp"
#include "hysim/core/set_valued/stribeck_friction.hpp"
#include "hysim/models/paper_beam.hpp"
#include "hysim/models/paper_rotor.hpp"
#include "hysim/observers/pwl_observer_automaton.hpp"
#include "hysim/observers/sampled_lure_observer.hpp"
#include "hysim/observers/sampled_pwl_observer.hpp"

using namespace hysim;

TEST_CASE("observers: the sampled PWL observer's step allocates nothing", "[observers][allocation]") {
  HYSIM_SKIP_UNLESS_COUNTING_ALLOCATIONS();
  const models::PaperBeam beam = models::paper_beam();
  SampledPwlObserver observer(PwlSystem::from(beam.system()), {beam.paper_L1, beam.paper_L2}, 1e-4);
  SampledObserverState state = observer.make_state(beam.xhat0);
  Vector y(1), u(1);
  const long before = test::heap_allocations();
  for (int k = 0; k < 2000; ++k) {
    y[0] = 1e-4 * std::sin(220.0 * k * 1e-4);  // an output that crosses the plane
    u[0] = beam.input(k * 1e-4);
    observer.step(state, y, u);
  }
  const long during = test::heap_allocations() - before;
  CHECK(state.mode_switches > 0);  // both modes were stepped
  CHECK(during == 0);
  const long probe = test::heap_allocations();  // the counter counts: 0 above is not its silence
  std::vector<double> v(10);
  CHECK(test::heap_allocations() > probe);
}

TEST_CASE("observers: the sampled Lur'e observer's step allocates nothing (l = 1 and l = 2)", "[observers][allocation]") {
  HYSIM_SKIP_UNLESS_COUNTING_ALLOCATIONS();
  const models::PaperRotor rotor = models::paper_rotor();
  const LoopTransformation loop = loop_transform(rotor.inclusion());
  SampledLureObserver scalar(LureObserver(loop.inclusion, rotor.paper_L, rotor.paper_K), 1e-3);
  LureSystem pair;
  pair.A = (Matrix(3, 3) << -0.2, 1.0, 0.0, -1.0, -0.1, 0.5, 0.0, -0.5, -0.3).finished();
  pair.B = (Matrix(3, 1) << 0.0, 1.0, 0.0).finished();
  pair.C = (Matrix(1, 3) << 1.0, 0.0, 0.0).finished();
  pair.G = (Matrix(3, 2) << 0.0, 0.0, 1.0, 0.2, 0.2, 1.0).finished();
  pair.H = (Matrix(2, 3) << 0.0, 1.0, 0.0, 0.0, 0.0, 1.0).finished();
  SampledLureObserver coupled(LureObserver(LureInclusion{pair, DiagonalMap::product(SignMap(-0.3, 0.3), SignMap(-0.5, 0.5))},
                                           (Matrix(3, 1) << 1.0, 0.5, 0.2).finished(), Matrix::Zero(2, 1)),
                              1e-2);
  for (SampledLureObserver* observer : {&scalar, &coupled}) {
    const Vector y0 = Vector::Zero(1), u0 = Vector::Zero(1);
    const Vector xhat0 = observer == &scalar ? rotor.xhat0 : Vector((Vector(3) << 0.3, 0.01, -0.02).finished());
    SampledObserverState state = observer->make_state(xhat0, y0, u0);
    Vector y(1), u(1);
    u[0] = observer == &scalar ? 2.0 : 0.7;
    const long before = test::heap_allocations();
    for (int k = 0; k < 3000; ++k) {
      y[0] = 0.3 * std::sin(1e-3 * k);
      (void)observer->step(state, y, u);
    }
    const long during = test::heap_allocations() - before;
    INFO("l = " << observer->observer().plant().map.dimension() << ", phase switches " << state.mode_switches);
    CHECK(state.mode_switches > 0);  // the set-valued part changed phase while counting
    CHECK(during == 0);
  }
}

TEST_CASE("observers: the PWL observer automaton's flows, guards and Jacobians allocate nothing", "[observers][allocation]") {
  HYSIM_SKIP_UNLESS_COUNTING_ALLOCATIONS();
  const models::PaperBeam beam = models::paper_beam();
  const PwlSystem plant = PwlSystem::from(beam.system());
  const HybridAutomaton observer = pwl_observer_automaton(plant, {beam.paper_L1, beam.paper_L2});
  const HybridAutomaton pair = couple_pwl_plant_and_observer(plant, {beam.paper_L1, beam.paper_L2}).automaton;
  for (const HybridAutomaton* ha : {&observer, &pair}) {
    const int n = ha->state_dim();
    Vector x = Vector::LinSpaced(n, -1e-3, 2e-3), dx(n), g(4), c(8), y(ha->output_dim());
    Vector u = Vector::Constant(ha->input_dim(), 0.3);
    Matrix J(n, n);
    auto evaluate_all = [&](int k) {
      x[0] = 1e-3 * std::sin(0.1 * k);  // both sides of the plane
      for (ModeId q = 0; q < ha->mode_count(); ++q) {
        const Mode& mode = ha->mode(q);
        mode.flow(0.0, x, u, dx);
        mode.jacobian(0.0, x, u, J);
        if (mode.invariant) mode.invariant(0.0, x, u, c.head(mode.invariant_dim));
        ha->output(q, 0.0, x, u, y);
      }
      for (TransitionId id = 0; id < ha->transition_count(); ++id)
        ha->transition(id).guard(0.0, x, u, g.head(ha->transition(id).guard_dim));
    };
    evaluate_all(0);  // warm-up: the product's per-thread scratch gets its size
    const long before = test::heap_allocations();
    for (int k = 1; k <= 1000; ++k) evaluate_all(k);
    const long during = test::heap_allocations() - before;  // before INFO, which allocates its message
    INFO(ha->state_dim() << " states, " << ha->mode_count() << " modes");
    CHECK(during == 0);
  }
}
