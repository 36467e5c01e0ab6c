// The steps of the contact and complementarity time-steppers, per step (nothing recorded):
//   ball_mj_step       Moreau–Jean, the ball resting on its floor (one contact, closed form)
//   disk_friction_step Moreau–Jean with Coulomb friction: the rolling disk (Lemke on 4 unknowns)
//   pendulum_lagrangian_step  Moreau–Jean on a LagrangianSystem: the pendulum against its wall
//                      (the linearisation re-formed and factorized every step)
//   diode_bridge_step  complementarity time-stepping of the diode bridge (4 pairs, warm-started Lemke)
// Each case runs 10000 steps from the model's start per iteration. Counter per_step: seconds per step.
//   contact_step_benchmark --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <stdexcept>

#include "hysim/models/complementarity_model.hpp"
#include "hysim/models/mechanical_model.hpp"
#include "hysim/solvers/complementarity_stepping.hpp"
#include "hysim/solvers/moreau_jean.hpp"

using namespace hysim;

namespace {

constexpr long kSteps = 10000;

void per_step(benchmark::State& state) {
  state.counters["per_step"] =
      benchmark::Counter(static_cast<double>(kSteps), benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

template <class System>
void run_moreau_jean(benchmark::State& state, const System& system, const Vector& q0, const Vector& v0, double h) {
  MoreauJeanOptions options;
  options.h = h;
  MoreauJeanStepper stepper(system, options);
  for (auto _ : state) {
    MoreauJeanState s = make_moreau_jean_state(system, q0, v0);
    for (long k = 0; k < kSteps; ++k)
      if (!stepper.step(s).ok) throw std::runtime_error(stepper.last_failure());
    benchmark::DoNotOptimize(s.v.data());
  }
  per_step(state);
}

void ball_mj_step(benchmark::State& state) {
  const models::MechanicalModel ball = models::ball_on_floor();
  run_moreau_jean(state, ball.system, Vector::Zero(1), Vector::Zero(1), 1e-3);
}

void disk_friction_step(benchmark::State& state) {
  const models::MechanicalModel disk = models::rolling_disk();
  run_moreau_jean(state, disk.system, disk.q0, disk.v0, 1e-4);  // slips for 0.23 s, then rolls
}

void pendulum_lagrangian_step(benchmark::State& state) {
  const models::MechanicalModel pendulum = models::pendulum_wall();
  run_moreau_jean(state, *pendulum.lagrangian, pendulum.q0, pendulum.v0, 1e-3);
}

void diode_bridge_step(benchmark::State& state) {
  const models::ComplementarityModel bridge = models::diode_bridge();
  ComplementarityStepOptions options;
  options.h = bridge.h;
  ComplementarityStepper stepper(bridge.system, options);
  for (auto _ : state) {
    ComplementarityState s = make_complementarity_state(bridge.system, bridge.x0);
    for (long k = 0; k < kSteps; ++k)
      if (!stepper.step(s).ok) throw std::runtime_error(stepper.last_failure());
    benchmark::DoNotOptimize(s.x.data());
  }
  per_step(state);
}

BENCHMARK(ball_mj_step)->Unit(benchmark::kMicrosecond);
BENCHMARK(disk_friction_step)->Unit(benchmark::kMicrosecond);
BENCHMARK(pendulum_lagrangian_step)->Unit(benchmark::kMicrosecond);
BENCHMARK(diode_bridge_step)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
