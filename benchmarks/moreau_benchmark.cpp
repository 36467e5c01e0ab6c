// Moreau time-stepping hot path: wall time per step for runs of 100000 fixed steps (the one-off
// set-up - monotonicity scan, factorization - is measured separately by the *_setup cases).
//   moreau_benchmark --benchmark_repetitions=10 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <cmath>

#include "hysim/models/paper_rotor.hpp"
#include "hysim/core/set_valued/loop_transformation.hpp"
#include "hysim/core/set_valued/piecewise_linear_maps.hpp"
#include "hysim/core/set_valued/stribeck_friction.hpp"
#include "hysim/models/belt_friction.hpp"
#include "hysim/models/relay.hpp"
#include "hysim/solvers/moreau.hpp"

using namespace hysim;

namespace {

struct Case {
  LureSystem system;
  DiagonalMap map;
  Vector x0;
  InputSignal input;
};

Case relay_case() {
  const models::InclusionModel relay = models::relay_model();
  return {relay.system, relay.map, relay.x0, relay.input};
}

Case belt_case() {
  const models::InclusionModel belt = models::belt_friction_model();
  const LoopTransformation lt = loop_transform(belt.system, belt.map);
  return {lt.system, lt.map, belt.x0, belt.input};
}

// The rotor of Doris et al. 2008 (eq. 17, Table I) with its Stribeck friction, u = 2 V.
Case rotor_case() {
  const models::PaperRotor paper = models::paper_rotor();
  const LoopTransformation lt = loop_transform(paper.system(), StribeckFriction(paper.friction()));
  return {lt.system, lt.map, paper.x0, constant_input(Vector::Constant(1, paper.input_voltage))};
}

// Two masses with Coulomb friction coupled by a spring and by the multipliers (l = 2, semismooth Newton).
Case coupled_case() {
  Matrix A(4, 4), B(4, 1), G = Matrix::Zero(4, 2), H = Matrix::Zero(2, 4);
  A << 0, 0, 1, 0, 0, 0, 0, 1, -2, 2, -0.1, 0, 2, -2, 0, -0.1;
  B << 0, 0, 1, 0;
  G(2, 0) = 1.0, G(3, 1) = 1.0, G(2, 1) = 0.3;
  H(0, 2) = 1.0, H(1, 3) = 1.0;
  return {LureSystem{.A = A, .B = B, .C = Matrix::Zero(0, 4), .G = G, .H = H},
          DiagonalMap::product(SignMap(-0.4, 0.4), SignMap(-0.3, 0.3)), Vector::Zero(4),
          [](double t, VectorRef u) { u[0] = std::sin(t); }};
}

void run(benchmark::State& state, const Case& c, double t_end) {
  MoreauOptions options;
  options.h = 1e-3;
  options.t_end = t_end;
  HybridArc arc(c.map.phase_names(), static_cast<int>(c.x0.size()));
  arc.reserve(static_cast<std::size_t>(t_end / options.h) + 1024, 4096);
  long steps = 0, changes = 0;
  for (auto _ : state) {
    arc.clear();
    MoreauState s = make_moreau_state(c.system, c.map, c.x0, 0.0, c.input);
    const MoreauSummary summary = simulate_moreau(c.system, c.map, s, options, arc);
    steps = summary.steps;
    changes = summary.phase_changes;
    benchmark::DoNotOptimize(s.x.data());
  }
  state.counters["steps"] = static_cast<double>(steps);
  state.counters["phase_changes"] = static_cast<double>(changes);
  // Seconds per step, set-up included (subtract the matching *_setup case for the loop alone).
  state.counters["per_step"] = benchmark::Counter(static_cast<double>(steps),
                                                  benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

void relay_100k_steps(benchmark::State& state) { run(state, relay_case(), 100.0); }
void belt_100k_steps(benchmark::State& state) { run(state, belt_case(), 100.0); }
void rotor_100k_steps(benchmark::State& state) { run(state, rotor_case(), 100.0); }
void coupled_l2_100k_steps(benchmark::State& state) { run(state, coupled_case(), 100.0); }
// One step: the set-up every run pays once (monotonicity scan of rho, factorization of I - h theta A).
void relay_setup(benchmark::State& state) { run(state, relay_case(), 1e-3); }
void belt_setup(benchmark::State& state) { run(state, belt_case(), 1e-3); }
void rotor_setup(benchmark::State& state) { run(state, rotor_case(), 1e-3); }
void coupled_l2_setup(benchmark::State& state) { run(state, coupled_case(), 1e-3); }
BENCHMARK(relay_100k_steps)->Unit(benchmark::kMillisecond);
BENCHMARK(belt_100k_steps)->Unit(benchmark::kMillisecond);
BENCHMARK(rotor_100k_steps)->Unit(benchmark::kMillisecond);
BENCHMARK(coupled_l2_100k_steps)->Unit(benchmark::kMillisecond);
BENCHMARK(relay_setup)->Unit(benchmark::kMillisecond);
BENCHMARK(belt_setup)->Unit(benchmark::kMillisecond);
BENCHMARK(rotor_setup)->Unit(benchmark::kMillisecond);
BENCHMARK(coupled_l2_setup)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
