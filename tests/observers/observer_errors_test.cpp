// Bad wiring, mismatched dimensions and gains of the wrong shape give errors that name the culprit.
#include <catch2/catch.hpp>

#include "hysim/core/coupling.hpp"
#include "hysim/core/errors.hpp"
#include "hysim/core/set_valued/piecewise_linear_maps.hpp"
#include "hysim/core/set_valued/stribeck_friction.hpp"
#include "hysim/models/paper_beam.hpp"
#include "hysim/models/paper_rotor.hpp"
#include "hysim/observers/lure_observer.hpp"
#include "hysim/observers/pwl_observer_automaton.hpp"
#include "hysim/observers/sampled_lure_observer.hpp"
#include "hysim/observers/sampled_pwl_observer.hpp"

using namespace hysim;
using Catch::Contains;

TEST_CASE("observers: PWL gains of the wrong number, shape or value are refused, naming the gain", "[observers][errors]") {
  const models::PaperBeam beam = models::paper_beam();
  const PwlSystem s = PwlSystem::from(beam.system());
  CHECK_THROWS_WITH(pwl_observer_automaton(s, {beam.paper_L1}), Contains("1 gains for 2 modes"));
  CHECK_THROWS_WITH(pwl_observer_automaton(s, {beam.paper_L1, Matrix::Ones(6, 2)}), Contains("L2 is 6x2 but must be 6x1"));
  CHECK_THROWS_WITH(pwl_observer_automaton(PwlSystem::from(beam.system()), {Matrix::Ones(1, 6), beam.paper_L2}), Contains("L1 is 1x6"));
  Matrix nan = beam.paper_L1;
  nan(2, 0) = std::nan("");
  CHECK_THROWS_WITH(SampledPwlObserver(s, {nan, beam.paper_L2}, 1e-4), Contains("L1 has a NaN"));
  CHECK_THROWS_WITH(SampledPwlObserver(s, {beam.paper_L1, beam.paper_L2}, 0.0), Contains("sample period h"));
  CHECK_THROWS_AS(couple_pwl_plant_and_observer(s, {beam.paper_L1}), ModelError);
}

TEST_CASE("observers: malformed N-mode PWL systems are refused", "[observers][errors]") {
  PwlSystem s = PwlSystem::from(models::paper_beam().system());
  s.B = Matrix::Ones(5, 1);
  CHECK_THROWS_WITH(s.validate(), Contains("B is 5x1"));
  s = PwlSystem::from(models::paper_beam().system());
  s.mode_names = {"only_one"};
  CHECK_THROWS_WITH(s.validate(), Contains("1 mode names for 2 modes"));
  s = PwlSystem::from(models::paper_beam().system());
  s.boundaries[0].mode_b = 5;
  CHECK_THROWS_WITH(s.validate(), Contains("boundary 0 joins modes 0 and 5"));
  s = PwlSystem::from(models::paper_beam().system());
  s.A[1](4, 4) += 1.0;  // damping changes across the plane: discontinuous
  CHECK_THROWS_WITH(s.validate(), Contains("discontinuous across boundary 0"));
}

TEST_CASE("observers: online steps with samples of the wrong size or non-finite values are refused", "[observers][errors]") {
  const models::PaperBeam beam = models::paper_beam();
  SampledPwlObserver pwl(PwlSystem::from(beam.system()), {beam.paper_L1, beam.paper_L2}, 1e-4);
  SampledObserverState s = pwl.make_state(beam.xhat0);
  CHECK_THROWS_WITH(pwl.step(s, Vector::Zero(2), Vector::Zero(1)), Contains("y has 2 entries (need p = 1)"));
  CHECK_THROWS_WITH(pwl.step(s, Vector::Zero(1), Vector::Zero(3)), Contains("u has 3 (need m = 1)"));
  CHECK_THROWS_WITH(pwl.step(s, Vector::Constant(1, std::nan("")), Vector::Zero(1)), Contains("non-finite y or u"));
  CHECK_THROWS_WITH(pwl.make_state(Vector::Zero(4)), Contains("xhat0 has 4 entries"));
  SampledObserverState wrong = s;
  wrong.xhat = Vector::Zero(3);
  CHECK_THROWS_WITH(pwl.step(wrong, Vector::Zero(1), Vector::Zero(1)), Contains("not made by this observer"));
  CHECK(s.steps == 0);  // nothing was advanced by the refused calls
}

TEST_CASE("observers: the Lur'e observer refuses gains of the wrong shape, a map of the wrong size and a non-monotone map",
          "[observers][errors][lure]") {
  const models::PaperRotor rotor = models::paper_rotor();
  const LureSystem plant = rotor.system();
  const DiagonalMap friction(StribeckFriction(rotor.friction()));
  const DiagonalMap relay(SignMap(-0.16, 0.16));
  CHECK_THROWS_WITH(LureObserver(LureInclusion{plant, relay}, Matrix::Ones(1, 3), rotor.paper_K), Contains("L is 1x3 but must be 3x1"));
  CHECK_THROWS_WITH(LureObserver(LureInclusion{plant, relay}, rotor.paper_L, Matrix::Ones(1, 2)), Contains("K is 1x2 but must be 1x1"));
  CHECK_THROWS_WITH(LureObserver(LureInclusion{plant, DiagonalMap::product(SignMap(), SignMap())}, rotor.paper_L, rotor.paper_K),
                    Contains("the map has 2 components but the system's G has 1 columns"));
  CHECK_THROWS_WITH(LureObserver(LureInclusion{plant, friction}, rotor.paper_L, rotor.paper_K),
                    Contains("LureObserver: component 0 of rho is not monotone") && Contains("Theorem II.2 needs a monotone map") &&
                        Contains("loop_transform"));
  Matrix inf_K = rotor.paper_K;
  inf_K(0, 0) = std::numeric_limits<double>::infinity();
  CHECK_THROWS_WITH(LureObserver(LureInclusion{plant, relay}, rotor.paper_L, inf_K), Contains("K has a NaN or infinite entry"));
  LureSystem blind = plant;
  blind.C = Matrix::Zero(0, 3);
  CHECK_THROWS_WITH(LureObserver(LureInclusion{blind, relay}, Matrix::Zero(3, 0), Matrix::Zero(1, 0)), Contains("no output"));

  const LureObserver observer(LureInclusion{plant, relay}, rotor.paper_L, rotor.paper_K);
  CHECK_THROWS_WITH(SampledLureObserver(observer, -1.0), Contains("sample period h"));
  SampledLureObserver online(observer, 1e-3);
  CHECK_THROWS_WITH(online.make_state(rotor.xhat0, Vector::Zero(2), Vector::Zero(1)), Contains("y0 2 (need p = 1)"));
  SampledObserverState s = online.make_state(rotor.xhat0, Vector::Zero(1), Vector::Zero(1));
  CHECK_THROWS_WITH(online.step(s, Vector::Zero(1), Vector::Zero(2)), Contains("u has 2 (need m = 1)"));
  // K = +2 instead of -2: (H - K C) G stays > 0 here, so the step is still well posed; a K that
  // flips the sign of M's diagonal is refused by name.
  LureSystem flipped = plant;
  flipped.H = -plant.H;  // the multiplier would push v away: M < 0
  CHECK_THROWS_WITH(SampledLureObserver(LureObserver(LureInclusion{flipped, relay}, rotor.paper_L, Matrix::Zero(1, 1)), 1e-3),
                    Contains("not > 0"));
  CHECK_THROWS_WITH(plant_and_observer(observer).stack(rotor.x0, Vector::Zero(2)), Contains("xhat 2, both need 3"));
}

TEST_CASE("observers: bad wiring of plant and observer is refused when coupled", "[observers][errors][wiring]") {
  const models::PaperBeam beam = models::paper_beam();
  const BimodalPwlSystem s = beam.system();
  const HybridAutomaton observer = pwl_observer_automaton(PwlSystem::from(s), {beam.paper_L1, beam.paper_L2});
  // The observer needs (u, y): left unwired, its input of 2 entries cannot be the external u.
  {
    std::vector<Component> parts{{.name = "plant", .automaton = to_hybrid_automaton(PwlSystem::from(s))}, {.name = "observer", .automaton = observer}};
    CHECK_THROWS_AS(couple(std::move(parts), 1), ModelError);
  }
  // Observer first, reading the plant's output that is not computed yet: an algebraic loop.
  {
    std::vector<Component> parts{{.name = "observer", .automaton = observer,
                                  .input = [](double, ConstVectorRef u, const ComponentOutputs& y, VectorRef uo) {
                                    // y[1] throws before the comma initializer exists: an exception
                                    // inside one trips Eigen's "too few coefficients" assertion.
                                    const Vector y_plant = y[1];
                                    uo << u, y_plant;
                                  }},
                                 {.name = "plant", .automaton = to_hybrid_automaton(PwlSystem::from(s))}};
    const HybridAutomaton coupled = couple(std::move(parts), 1).automaton;
    Vector dx(12), u(1);
    u << 0.0;
    CHECK_THROWS_AS(coupled.mode(0).flow(0.0, Vector::Zero(12), u, dx), ModelError);
  }
}
