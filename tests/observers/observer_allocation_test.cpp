// The online observers' steps allocate nothing once constructed (the counting allocator).
#include <catch2/catch.hpp>

#include "../support/allocation_counter.hpp"
#include "hysim/core/set_valued/loop_transformation.hpp"
#include "hysim/core/set_valued/piecewise_linear_maps.hpp"
#include "hysim/core/set_valued/stribeck_friction.hpp"
#include "hysim/models/paper_beam.hpp"
#include "hysim/models/paper_rotor.hpp"
#include "hysim/observers/sampled_lure_observer.hpp"
#include "hysim/observers/sampled_pwl_observer.hpp"

using namespace hysim;

TEST_CASE("observers: the sampled PWL observer's step allocates nothing", "[observers][allocation]") {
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
  if (test::allocation_counting()) {  // the counter counts
    const long probe = test::heap_allocations();
    std::vector<double> v(10);
    CHECK(test::heap_allocations() > probe);
  }
}

TEST_CASE("observers: the sampled Lur'e observer's step allocates nothing (l = 1 and l = 2)", "[observers][allocation]") {
  const models::PaperRotor rotor = models::paper_rotor();
  const LoopTransformation loop = loop_transform(rotor.system(), DiagonalMap(StribeckFriction(rotor.friction())));
  SampledLureObserver scalar(LureObserver(loop.system, loop.map, rotor.paper_L, rotor.paper_K), 1e-3);
  LureSystem pair;
  pair.A = (Matrix(3, 3) << -0.2, 1.0, 0.0, -1.0, -0.1, 0.5, 0.0, -0.5, -0.3).finished();
  pair.B = (Matrix(3, 1) << 0.0, 1.0, 0.0).finished();
  pair.C = (Matrix(1, 3) << 1.0, 0.0, 0.0).finished();
  pair.G = (Matrix(3, 2) << 0.0, 0.0, 1.0, 0.2, 0.2, 1.0).finished();
  pair.H = (Matrix(2, 3) << 0.0, 1.0, 0.0, 0.0, 0.0, 1.0).finished();
  SampledLureObserver coupled(LureObserver(pair, DiagonalMap::product(SignMap(-0.3, 0.3), SignMap(-0.5, 0.5)),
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
    INFO("l = " << observer->observer().map().dimension() << ", phase switches " << state.mode_switches);
    CHECK(state.mode_switches > 0);  // the set-valued part changed phase while counting
    CHECK(during == 0);
  }
}
