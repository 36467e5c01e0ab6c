// Moreau time-stepping hot path: wall time per step for runs of 100000 fixed steps (the one-off
// set-up - monotonicity scan, factorization - is measured separately by the *_setup cases).
// rotor_step_* compare the framework's step (MoreauStepper::step, nothing recorded) with a
// hand-written, framework-free twin of the same scheme (fixed-size backward Euler and the scalar
// resolvent of the loop-transformed Stribeck law); chain_N the cost per step for N friction contacts.
//   moreau_benchmark --benchmark_repetitions=10 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <Eigen/LU>
#include <cmath>

#include "twins.hpp"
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
  LureInclusion inclusion;
  Vector x0;
  InputSignal input;
};

Case relay_case() {
  const models::InclusionModel relay = models::relay_model();
  return {relay.inclusion, relay.x0, relay.input};
}

Case belt_case() {
  const models::InclusionModel belt = models::belt_friction_model();
  const LoopTransformation lt = loop_transform(belt.inclusion);
  return {lt.inclusion, belt.x0, belt.input};
}

// The rotor of Doris et al. 2008 (eq. 17, Table I) with its Stribeck friction, u = 2 V.
Case rotor_case() {
  const models::PaperRotor paper = models::paper_rotor();
  const LoopTransformation lt = loop_transform(paper.inclusion());
  return {lt.inclusion, paper.x0, constant_input(Vector::Constant(1, paper.input_voltage))};
}

// Two masses with Coulomb friction coupled by a spring and by the multipliers (l = 2, semismooth Newton).
Case coupled_case() {
  Matrix A(4, 4), B(4, 1), G = Matrix::Zero(4, 2), H = Matrix::Zero(2, 4);
  A << 0, 0, 1, 0, 0, 0, 0, 1, -2, 2, -0.1, 0, 2, -2, 0, -0.1;
  B << 0, 0, 1, 0;
  G(2, 0) = 1.0, G(3, 1) = 1.0, G(2, 1) = 0.3;
  H(0, 2) = 1.0, H(1, 3) = 1.0;
  return {LureInclusion{.system = {.A = A, .B = B, .C = Matrix::Zero(0, 4), .G = G, .H = H},
                        .map = DiagonalMap::product(SignMap(-0.4, 0.4), SignMap(-0.3, 0.3))},
          Vector::Zero(4),
          [](double t, VectorRef u) { u[0] = std::sin(t); }};
}

void run(benchmark::State& state, const Case& c, double t_end) {
  MoreauOptions options;
  options.h = 1e-3;
  options.t_end = t_end;
  HybridArc arc(c.inclusion.map.phase_names(), static_cast<int>(c.x0.size()));
  arc.reserve(static_cast<std::size_t>(t_end / options.h) + 1024, 4096);
  long steps = 0, changes = 0;
  for (auto _ : state) {
    arc.clear();
    MoreauState s = make_moreau_state(c.inclusion, c.x0, 0.0, c.input);
    const MoreauSummary summary = simulate_moreau(c.inclusion, s, options, arc);
    steps = summary.steps;
    changes = summary.jumps;
    benchmark::DoNotOptimize(s.x.data());
  }
  state.counters["steps"] = static_cast<double>(steps);
  state.counters["phase_changes"] = static_cast<double>(changes);
  // Seconds per step, set-up included (subtract the matching *_setup case for the loop alone).
  state.counters["per_step"] = benchmark::Counter(static_cast<double>(steps),
                                                  benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}


// The rotor's Moreau step written by hand: x+ = W (x + h B u) - h W G lambda, v = H x+, with
// lambda from the closed-form stuck test or Newton on the branch of rho~(v) = T(v) - m v.
struct RotorTwin {
  Eigen::Matrix3d W;
  Eigen::Vector3d WBu, WG, H;
  double M = 0.0, h = 0.0;
  twins::StribeckResolvent resolvent;

  RotorTwin(const LureSystem& s, const StribeckParameters& friction, double m, double h_, double u)
      : h(h_), resolvent{friction, m} {
    const Eigen::Matrix3d A = s.A;
    W = (Eigen::Matrix3d::Identity() - h * A).inverse();
    WBu = h * W * s.B.col(0) * u;
    WG = h * W * Eigen::Vector3d(s.G.col(0));
    H = s.H.row(0).transpose();
    M = H.dot(WG);
  }
  void step(Eigen::Vector3d& x) const {
    const Eigen::Vector3d free = W * x + WBu;
    const double w = H.dot(free);
    const double v = resolvent.solve(w, M);  // 0 when stuck: the multiplier w / M lies in [-Ts, Ts]
    x = free - WG * ((w - v) / M);
  }
};

void rotor_step_hand_written(benchmark::State& state) {
  const models::PaperRotor paper = models::paper_rotor();
  const LoopTransformation lt = loop_transform(paper.inclusion());
  const RotorTwin twin(lt.inclusion.system, paper.friction(), lt.m[0], 1e-4, paper.input_voltage);
  const long steps = 200000;  // 20 s at h = 1e-4
  for (auto _ : state) {
    Eigen::Vector3d x = paper.x0;
    for (long k = 0; k < steps; ++k) twin.step(x);
    benchmark::DoNotOptimize(x.data());
  }
  state.counters["per_step"] = benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsIterationInvariantRate |
                                                                                  benchmark::Counter::kInvert);
}

// The same 20 s with the framework: one MoreauStepper::step per step, nothing recorded.
void rotor_step_hysim(benchmark::State& state) {
  const Case c = rotor_case();
  MoreauOptions options;
  options.h = 1e-4;
  MoreauStepper stepper(c.inclusion, options);
  const long steps = 200000;
  const Vector u = Vector::Constant(1, models::paper_rotor().input_voltage);
  for (auto _ : state) {
    MoreauState s = make_moreau_state(c.inclusion, c.x0, 0.0, c.input);
    for (long k = 0; k < steps; ++k) stepper.step(s, u, u);
    benchmark::DoNotOptimize(s.x.data());
  }
  state.counters["per_step"] = benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsIterationInvariantRate |
                                                                                  benchmark::Counter::kInvert);
}

// The theta = 1/2 scheme with the split law (second order), at the step the issue compares with
// Siconos' EulerMoreauOSI theta = 1/2 (h = 1e-3; 4.1 us per step measured there): 20 s.
void rotor_step_theta_half(benchmark::State& state) {
  const Case c = rotor_case();
  MoreauOptions options;
  options.h = 1e-3;
  options.theta = 0.5;
  MoreauStepper stepper(c.inclusion, options);
  const long steps = 20000;
  const Vector u = Vector::Constant(1, models::paper_rotor().input_voltage);
  for (auto _ : state) {
    MoreauState s = make_moreau_state(c.inclusion, c.x0, 0.0, c.input);
    for (long k = 0; k < steps; ++k) stepper.step(s, u, u);
    benchmark::DoNotOptimize(s.x.data());
  }
  state.counters["per_step"] = benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsIterationInvariantRate |
                                                                                  benchmark::Counter::kInvert);
}

// A chain of N masses with a Coulomb contact each (l = N), springs between neighbours, 1000 steps.
Case chain_case(int N) {
  Matrix K = Matrix::Zero(N, N);
  for (int i = 0; i < N; ++i) {
    K(i, i) = 2.0;
    if (i > 0) K(i, i - 1) = -1.0;
    if (i + 1 < N) K(i, i + 1) = -1.0;
  }
  Matrix A = Matrix::Zero(2 * N, 2 * N), B = Matrix::Zero(2 * N, 1), G = Matrix::Zero(2 * N, N), H = Matrix::Zero(N, 2 * N);
  A.topRightCorner(N, N).setIdentity();
  A.bottomLeftCorner(N, N) = -K;
  A.bottomRightCorner(N, N) = -0.05 * Matrix::Identity(N, N);
  B(N, 0) = 1.0;
  G.bottomRows(N).setIdentity();
  H.rightCols(N).setIdentity();
  std::vector<std::shared_ptr<const ScalarSetValuedMap>> contacts;
  for (int i = 0; i < N; ++i) contacts.push_back(std::make_shared<const SignMap>(-0.1 - 0.05 * (i % 3), 0.1 + 0.05 * (i % 3)));
  return {LureInclusion{.system = {.A = A, .B = B, .C = Matrix::Zero(0, 2 * N), .G = G, .H = H}, .map = DiagonalMap(contacts)},
          Vector::Zero(2 * N),
          [](double t, VectorRef u) { u[0] = 1.5 * std::sin(2.0 * t); }};
}

void chain_steps(benchmark::State& state) {
  const Case c = chain_case(static_cast<int>(state.range(0)));
  MoreauOptions options;
  options.h = 1e-3;
  MoreauStepper stepper(c.inclusion, options);
  NullSink nothing;
  long steps = 0;
  for (auto _ : state) {
    MoreauState s = make_moreau_state(c.inclusion, c.x0, 0.0, c.input);
    steps = stepper.advance_to(2.0, s, nothing).steps;
    benchmark::DoNotOptimize(s.x.data());
  }
  state.counters["per_step"] = benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsIterationInvariantRate |
                                                                                  benchmark::Counter::kInvert);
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
BENCHMARK(rotor_step_hand_written)->Unit(benchmark::kMillisecond);
BENCHMARK(rotor_step_hysim)->Unit(benchmark::kMillisecond);
BENCHMARK(rotor_step_theta_half)->Unit(benchmark::kMillisecond);
BENCHMARK(chain_steps)->Arg(1)->Arg(8)->Arg(16)->Arg(32)->Arg(64)->Unit(benchmark::kMillisecond);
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
