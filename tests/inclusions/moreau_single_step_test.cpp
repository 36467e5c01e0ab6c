// The online single step of the Moreau scheme (MoreauStepper::step), as an observer at its sample
// rate uses it: the same numbers as a recorded run, no allocation, a failed step leaves the state alone.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include "../support/allocation_counter.hpp"
#include "hysim/core/errors.hpp"
#include "hysim/core/set_valued/piecewise_linear_maps.hpp"
#include "hysim/models/relay.hpp"
#include "hysim/solvers/moreau.hpp"

using namespace hysim;

namespace {

// x'' + x + Fc Sign(x') ∋ sin(2t): A = [[0,1],[-1,0]], B = G = [0;1], H = [0 1], map Fc Sign.
LureSystem forced_friction_oscillator() {
  Matrix A(2, 2), B(2, 1), G(2, 1), H(1, 2);
  A << 0, 1, -1, 0;
  B << 0, 1;
  G << 0, 1;
  H << 0, 1;
  return LureSystem{.A = A, .B = B, .C = Matrix::Identity(2, 2), .G = G, .H = H};
}

void step_forcing(double t, VectorRef u) { u[0] = std::sin(2.0 * t); }

}  // namespace

TEST_CASE("step() repeated gives the states of a recorded run, step for step", "[moreau][single_step]") {
  const LureSystem system = forced_friction_oscillator();
  const DiagonalMap rho = SignMap(-0.4, 0.4);
  MoreauOptions options;
  options.h = 1e-3;
  MoreauStepper stepper(LureInclusion{system, rho}, options);

  MoreauState recorded = make_moreau_state(LureInclusion{system, rho}, Vector::Zero(2), 0.0, step_forcing);
  HybridArc arc;
  ArcRecorder every_step(arc, rho, 2, 1);
  const long steps = 5000;
  REQUIRE(stepper.advance_to(static_cast<double>(steps) * options.h, recorded, every_step).ok());

  MoreauState online = make_moreau_state(LureInclusion{system, rho}, Vector::Zero(2), 0.0, step_forcing);
  std::size_t sample = 1;  // arc sample 0 is the start
  for (long k = 1; k <= steps; ++k) {
    // The recorded run computes t_k = k h; step() adds h each time: the inputs differ by rounding only.
    const MoreauStepReport report = stepper.step(online);
    REQUIRE(report.ok);
    while (arc.time(sample) < online.t - 1e-9) ++sample;
    REQUIRE(arc.time(sample) == Approx(online.t).margin(1e-9));
    REQUIRE((arc.state(sample) - online.x).lpNorm<Eigen::Infinity>() <= 1e-12);
  }
  REQUIRE(online.jump_index >= 2);  // it stuck and slipped: the phases are tracked without a sink
  REQUIRE(online.regions == recorded.regions);
}

TEST_CASE("step(state, u_now, u_next) is step(state) with the input passed in", "[moreau][single_step]") {
  const LureInclusion inclusion{.system = forced_friction_oscillator(), .map = SignMap(-0.4, 0.4)};
  MoreauOptions options;
  options.h = 1e-2;
  options.theta = 0.5;  // the input at both ends of the step matters
  MoreauStepper stepper(inclusion, options);
  MoreauState from_signal = make_moreau_state(inclusion, Vector::Zero(2), 0.0, step_forcing);
  MoreauState given = make_moreau_state(inclusion, Vector::Zero(2));
  Vector u_now(1), u_next(1);
  for (int k = 0; k < 1000; ++k) {
    step_forcing(given.t, u_now);
    step_forcing(given.t + options.h, u_next);
    REQUIRE(stepper.step(given, u_now, u_next).ok);
    REQUIRE(stepper.step(from_signal).ok);
    REQUIRE(given.x == from_signal.x);  // bit for bit
    REQUIRE(given.t == from_signal.t);
  }
}

TEST_CASE("step() allocates nothing", "[moreau][single_step][allocation]") {
  HYSIM_SKIP_UNLESS_COUNTING_ALLOCATIONS();
  const LureInclusion inclusion{.system = forced_friction_oscillator(), .map = SignMap(-0.4, 0.4)};
  MoreauStepper stepper(inclusion, MoreauOptions{});
  MoreauState state = make_moreau_state(inclusion, Vector::Zero(2));
  Vector u_now(1), u_next(1);
  const long before = test::heap_allocations();
  for (int k = 0; k < 20000; ++k) {
    step_forcing(state.t, u_now);
    step_forcing(state.t + 1e-3, u_next);
    REQUIRE(stepper.step(state, u_now, u_next).ok);
  }
  CHECK(test::heap_allocations() - before == 0);
  REQUIRE(state.jump_index >= 4);  // phase changes happened in the counted loop
  std::vector<int> probe(8);       // the counter counts
  CHECK(test::heap_allocations() - before == 1);
}

TEST_CASE("A failed step reports it and leaves the state as it was", "[moreau][single_step][errors]") {
  const LureInclusion inclusion{.system = forced_friction_oscillator(), .map = SignMap(-0.4, 0.4)};
  MoreauStepper stepper(inclusion, MoreauOptions{});
  MoreauState state = make_moreau_state(inclusion, (Vector(2) << 1.0, 0.5).finished());
  const Vector x_before = state.x;
  const Vector u_now = Vector::Zero(1), u_bad = Vector::Constant(1, std::numeric_limits<double>::quiet_NaN());
  const MoreauStepReport report = stepper.step(state, u_now, u_bad);
  REQUIRE_FALSE(report.ok);
  REQUIRE(state.x == x_before);
  REQUIRE(state.t == 0.0);
  REQUIRE_THROWS_AS(stepper.step_to(0.0, state), ArgumentError);
  REQUIRE(stepper.step_to(0.25, state).ok);  // another step size: its own factorization
  REQUIRE(state.t == 0.25);
}
