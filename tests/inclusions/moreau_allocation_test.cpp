// The Moreau step loop allocates nothing: a run ten times longer (ten times the steps, several times the phase
// changes) makes exactly as many heap allocations as a short one, once the arc has room. The counter
// sees malloc and its kin (Eigen's temporaries included), for l = 1 and for coupled multipliers
// (l = 2: the semismooth Newton's Jacobian and its factorization).
#include <catch2/catch.hpp>


#include "../support/allocation_counter.hpp"
#include "hysim/core/set_valued/loop_transformation.hpp"
#include "hysim/core/input.hpp"
#include "hysim/core/set_valued/piecewise_linear_maps.hpp"
#include "hysim/core/set_valued/stribeck_friction.hpp"
#include "hysim/models/belt_friction.hpp"
#include "hysim/models/friction_chain.hpp"
#include "hysim/models/paper_rotor.hpp"
#include "hysim/observers/lure_observer.hpp"
#include "hysim/solvers/moreau.hpp"


using namespace hysim;

namespace {
// A power of two, so that t_end / h is exact for both run lengths: a last step shorter than h
// builds its own step operator (a factorization, once per distinct length), which is set-up
// for that step size, not a cost of the loop.
constexpr double kStep = 1.0 / 1024.0;
}  // namespace

TEST_CASE("Moreau runs allocate the same whatever their length", "[moreau][allocation]") {
  HYSIM_SKIP_UNLESS_COUNTING_ALLOCATIONS();
  const models::InclusionModel belt = models::belt_friction_model();
  const LoopTransformation lt = loop_transform(belt.inclusion);
  auto count_for = [&](double t_end, long& phase_changes) {
    HybridArc arc(lt.inclusion.map.phase_names(), 2);
    arc.reserve(200000, 1000);
    arc.add_label("slip-->stick");  // labels are registered once per kind of change, at its first occurrence
    arc.add_label("stick->slip-");
    MoreauState state = make_moreau_state(lt.inclusion, belt.x0, 0.0, belt.input);
    MoreauOptions options;
    options.h = kStep;
    options.t_end = t_end;
    const long before = test::heap_allocations();
    const MoreauSummary summary = simulate_moreau(lt.inclusion, state, options, arc);
    const long used = test::heap_allocations() - before;
    REQUIRE(summary.ok());
    phase_changes = summary.jumps;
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
}

TEST_CASE("Moreau runs with coupled multipliers (l = 2) allocate the same whatever their length", "[moreau][allocation]") {
  HYSIM_SKIP_UNLESS_COUNTING_ALLOCATIONS();
  // Two masses on a spring with Coulomb friction each, a sine force on the first, and G coupling
  // the multipliers so that every step needs the Newton on the full l = 2 problem.
  Matrix A(4, 4), B(4, 1), G = Matrix::Zero(4, 2), H = Matrix::Zero(2, 4);
  A << 0, 0, 1, 0,  //
      0, 0, 0, 1,   //
      -2, 2, -0.1, 0,  //
      2, -2, 0, -0.1;
  B << 0, 0, 1, 0;
  G(2, 0) = 1.0;
  G(3, 1) = 1.0;
  G(2, 1) = 0.3;
  H(0, 2) = 1.0;
  H(1, 3) = 1.0;
  const LureInclusion masses{.system = {.A = A, .B = B, .C = Matrix::Identity(4, 4), .G = G, .H = H},
                             .map = DiagonalMap::product(SignMap(-0.4, 0.4), SignMap(-0.3, 0.3))};
  const std::vector<std::string> phases = masses.map.phase_names();
  auto count_for = [&](double t_end, long& phase_changes, long& newton) {
    HybridArc arc(phases, 4);
    arc.reserve(200000, 20000);
    for (const std::string& from : phases)  // every label a phase change can carry, registered up front
      for (const std::string& to : phases)
        if (from != to) arc.add_label(from + "->" + to);
    MoreauState state = make_moreau_state(masses, Vector::Zero(4), 0.0, [](double t, VectorRef u) { u[0] = std::sin(t); });
    MoreauOptions options;
    options.h = kStep;
    options.t_end = t_end;
    const long before = test::heap_allocations();
    const MoreauSummary summary = simulate_moreau(masses, state, options, arc);
    const long used = test::heap_allocations() - before;
    REQUIRE(summary.ok());
    phase_changes = summary.jumps;
    newton = summary.newton_iterations;
    return used;
  };
  long short_changes = 0, long_changes = 0, short_newton = 0, long_newton = 0;
  const long short_run = count_for(10.0, short_changes, short_newton);
  const long long_run = count_for(100.0, long_changes, long_newton);
  INFO("short run: " << short_run << " allocations, " << short_changes << " phase changes, " << short_newton
                     << " Newton iterations; long run: " << long_run << " allocations, " << long_changes
                     << " phase changes, " << long_newton << " Newton iterations");
  REQUIRE(long_changes >= 5 * short_changes);
  REQUIRE(long_newton >= 5 * short_newton);
  CHECK(short_run > 0);
  CHECK(long_run == short_run);
}

namespace {

hysim::LurePlantAndObserver rotor_plant_and_observer() {
  const models::PaperRotor rotor = models::paper_rotor();
  const LoopTransformation loop = loop_transform(rotor.inclusion());
  return plant_and_observer(LureObserver(loop.inclusion, rotor.paper_L, rotor.paper_K));
}

// Three masses, friction on each, G coupling the multipliers both ways: M is not triangular.
LureInclusion coupled_l3() {
  Matrix A = Matrix::Zero(6, 6), B = Matrix::Zero(6, 1), G = Matrix::Zero(6, 3), H = Matrix::Zero(3, 6);
  A.topRightCorner(3, 3).setIdentity();
  A.bottomLeftCorner(3, 3) << -2, 1, 0, 1, -2, 1, 0, 1, -2;
  A.bottomRightCorner(3, 3) = -0.1 * Matrix::Identity(3, 3);
  B(3, 0) = 1.0;
  G.bottomRows(3) << 1.0, 0.3, 0.0, 0.2, 1.0, 0.3, 0.0, 0.2, 1.0;
  H.rightCols(3).setIdentity();
  return {.system = {.A = A, .B = B, .C = Matrix::Zero(0, 6), .G = G, .H = H},
          .map = DiagonalMap::product(SignMap(-0.4, 0.4), SignMap(-0.3, 0.3), SignMap(-0.2, 0.2))};
}

// The friction chain of models/friction_chain.hpp (l = N): the sparse path's case.
LureInclusion friction_chain(int N) { return models::friction_chain_model({.N = N}).inclusion; }

const InputSignal chain_forcing = models::friction_chain_model({.N = 1}).input;

}  // namespace

// (MoreauStepper::step for l = 1 is counted in moreau_single_step_test.)
TEST_CASE("MoreauStepper::step allocates nothing: plant + observer (l = 2, triangular M)", "[moreau][allocation]") {
  HYSIM_SKIP_UNLESS_COUNTING_ALLOCATIONS();
  const LurePlantAndObserver joint = rotor_plant_and_observer();
  const models::PaperRotor rotor = models::paper_rotor();
  MoreauOptions options;
  options.h = 1e-3;
  MoreauStepper stepper(joint.inclusion, options);
  const Vector u = Vector::Constant(1, rotor.input_voltage);
  MoreauState state = make_moreau_state(joint.inclusion, joint.stack(rotor.x0, rotor.xhat0), 0.0, constant_input(u));
  const long before = test::heap_allocations();
  for (int k = 0; k < 20000; ++k) REQUIRE(stepper.step(state, u, u).ok);
  const long during = test::heap_allocations() - before;
  INFO("phase changes " << state.jump_index);
  REQUIRE(state.jump_index >= 4);  // both components changed phase while counting
  CHECK(during == 0);
}

TEST_CASE("MoreauStepper::step allocates nothing: coupled l = 3 (semismooth Newton)", "[moreau][allocation]") {
  HYSIM_SKIP_UNLESS_COUNTING_ALLOCATIONS();
  const LureInclusion chain = coupled_l3();
  MoreauStepper stepper(chain, MoreauOptions{});
  MoreauState state = make_moreau_state(chain, Vector::Zero(6), 0.0,
                                        [](double t, VectorRef u) { u[0] = 1.5 * std::sin(t); });
  long iterations = 0;
  const long before = test::heap_allocations();
  for (int k = 0; k < 20000; ++k) {
    const MoreauStepReport report = stepper.step(state);
    REQUIRE(report.ok);
    iterations += report.iterations;
  }
  const long during = test::heap_allocations() - before;
  INFO("phase changes " << state.jump_index << ", Newton iterations " << iterations);
  REQUIRE(state.jump_index >= 4);
  REQUIRE(iterations > 100);  // the Newton did work while counting
  CHECK(during == 0);
}

TEST_CASE("advance_to allocates nothing with a NullSink, and with an events-only ArcRecorder once warmed up",
          "[moreau][allocation]") {
  HYSIM_SKIP_UNLESS_COUNTING_ALLOCATIONS();
  const LurePlantAndObserver joint = rotor_plant_and_observer();
  const models::PaperRotor rotor = models::paper_rotor();
  const LureInclusion chain = coupled_l3();
  struct Setup {
    const LureInclusion& inclusion;
    Vector x0;
    InputSignal input;
  };
  const Setup setups[] = {
      {joint.inclusion, joint.stack(rotor.x0, rotor.xhat0), constant_input(Vector::Constant(1, rotor.input_voltage))},
      {chain, Vector::Zero(6), [](double t, VectorRef u) { u[0] = 1.5 * std::sin(t); }}};
  for (const Setup& setup : setups) {
    INFO("l = " << setup.inclusion.map.dimension());
    MoreauOptions options;
    options.h = kStep;
    MoreauStepper stepper(setup.inclusion, options);

    MoreauState state = make_moreau_state(setup.inclusion, setup.x0, 0.0, setup.input);
    NullSink nothing;
    (void)stepper.advance_to(1.0, state, nothing);
    long before = test::heap_allocations();
    const MoreauSummary quiet = stepper.advance_to(20.0, state, nothing);
    long during = test::heap_allocations() - before;
    REQUIRE(quiet.ok());
    REQUIRE(quiet.jumps >= 2);
    CHECK(during == 0);

    // Events only: memory grows with the events, reserved up front; the first visit of a phase
    // and the first change of each kind name themselves (a warm-up run visits them).
    state = make_moreau_state(setup.inclusion, setup.x0, 0.0, setup.input);
    HybridArc arc;
    ArcRecorder events(arc, setup.inclusion.map, static_cast<int>(setup.x0.size()), /*every=*/0);
    events.reserve(0, 20000);
    (void)stepper.advance_to(20.0, state, events);
    const std::size_t modes_seen = arc.mode_names().size(), events_seen = arc.events().size();
    before = test::heap_allocations();
    const MoreauSummary recorded = stepper.advance_to(40.0, state, events);
    during = test::heap_allocations() - before;
    REQUIRE(recorded.ok());
    INFO("events before " << events_seen << ", after " << arc.events().size() << "; modes " << modes_seen << " -> "
                          << arc.mode_names().size());
    REQUIRE(arc.events().size() >= events_seen + 2);  // the counted run recorded events
    REQUIRE(arc.mode_names().size() == modes_seen);   // and visited no new phase (else naming it allocates)
    CHECK(during == 0);
  }
}

TEST_CASE("The sparse step path (a chain, l = 40) allocates nothing after the first step, phase changes included",
          "[moreau][allocation][sparse]") {
  HYSIM_SKIP_UNLESS_COUNTING_ALLOCATIONS();
  const LureInclusion chain40 = friction_chain(40);
  MoreauOptions options;
  options.h = 1e-3;
  options.linear_algebra = MoreauLinearAlgebra::sparse;
  MoreauStepper stepper(chain40, options);
  MoreauState state = make_moreau_state(chain40, Vector::Zero(80), 0.0, chain_forcing);
  REQUIRE(stepper.step(state).ok);
  // The phases change during the counted steps, so the Newton system is refactorized there (a new
  // set of resolvent derivatives), not only solved.
  REQUIRE(stepper.linear_algebra().sparse);
  const long factorizations_before = stepper.linear_algebra().newton_factorizations;
  long changes = 0, iterations = 0;
  const long before = test::heap_allocations();
  for (int k = 0; k < 6000; ++k) {
    const MoreauStepReport report = stepper.step(state);
    REQUIRE(report.ok);
    changes += report.jumps;
    iterations += report.iterations;
  }
  const long used = test::heap_allocations() - before;
  const long factorizations = stepper.linear_algebra().newton_factorizations - factorizations_before;
  INFO(changes << " phase changes, " << iterations << " Newton iterations, " << factorizations
               << " factorizations of the Newton system in the counted steps");
  REQUIRE(changes >= 4);
  REQUIRE(factorizations >= 4);
  CHECK(used == 0);
}

TEST_CASE("Sparse-path runs allocate the same whatever their length", "[moreau][allocation][sparse]") {
  HYSIM_SKIP_UNLESS_COUNTING_ALLOCATIONS();
  const LureInclusion chain40 = friction_chain(40);
  auto count_for = [&](double t_end, long& phase_changes) {
    MoreauOptions options;
    options.h = kStep;
    options.linear_algebra = MoreauLinearAlgebra::sparse;
    MoreauStepper stepper(chain40, options);
    MoreauState state = make_moreau_state(chain40, Vector::Zero(80), 0.0, chain_forcing);
    NullSink sink;
    const long before = test::heap_allocations();
    const MoreauSummary summary = stepper.advance_to(t_end, state, sink);
    const long used = test::heap_allocations() - before;
    REQUIRE(summary.ok());
    phase_changes = summary.jumps;
    return used;
  };
  long short_changes = 0, long_changes = 0;
  const long short_run = count_for(2.0, short_changes);
  const long long_run = count_for(20.0, long_changes);
  INFO("short run: " << short_run << " allocations, " << short_changes << " phase changes; long run: " << long_run
                     << " allocations, " << long_changes << " phase changes");
  REQUIRE(long_changes >= 5 * short_changes);
  CHECK(long_run == short_run);
}
