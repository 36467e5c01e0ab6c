// The observers' online step (one sample) and the plant + Lur'e observer Moreau step, each next to
// a hand-written, framework-free twin of the same scheme compiled here (the yardstick):
//   beam_pwl_observer_*   SampledPwlObserver on the paper's beam (6 states, 2 modes) vs fixed-size
//                         Phi_j xhat + Gamma_j [u; y] with the mode from H^T xhat
//   rotor_lure_observer_* SampledLureObserver on the loop-transformed rotor (l = 1) vs backward
//                         Euler + the scalar resolvent of the loop-transformed Stribeck law
//   rotor_joint_moreau_*  MoreauStepper on plant_and_observer() (z = [x; xhat], l = 2) vs the twin
//                         that uses the structure: W_z block lower triangular and M lower
//                         triangular, so the l = 2 problem is two scalar resolvents in sequence
// Counters: per_step (seconds per sample), rt_factor_1kHz / rt_factor_10kHz (sample period divided
// by the cost of a step: how many times faster than real time), and, on the hysim cases, agreement
// (max |hysim - twin| at the end, so the twin is known to compute the same thing).
//   observer_step_benchmark --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <Eigen/Dense>
#include <cmath>
#include <vector>

#include "hysim/core/input.hpp"
#include "hysim/core/set_valued/loop_transformation.hpp"
#include "hysim/core/set_valued/stribeck_friction.hpp"
#include "hysim/models/paper_beam.hpp"
#include "hysim/models/paper_rotor.hpp"
#include "hysim/observers/sampled_lure_observer.hpp"
#include "hysim/observers/sampled_pwl_observer.hpp"
#include "hysim/solvers/moreau.hpp"
#include "twins.hpp"

using namespace hysim;
using namespace hysim::twins;

namespace {

constexpr long kSamples = 20000;

void set_counters(benchmark::State& state, long steps) {
  state.counters["per_step"] =
      benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  // seconds per step s: real-time factor at f Hz is (1/f) / s = rate / f.
  state.counters["rt_factor_1kHz"] = benchmark::Counter(static_cast<double>(steps) / 1e3, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["rt_factor_10kHz"] = benchmark::Counter(static_cast<double>(steps) / 1e4, benchmark::Counter::kIsIterationInvariantRate);
}

// ---- beam: measured signals from the plant's own exact ZOH discretisation (zero gains) ----
struct BeamSignals {
  std::vector<double> y, u;
};

BeamSignals beam_signals(double h) {
  const models::PaperBeam beam = models::paper_beam();
  const PwlSystem plant = PwlSystem::from(beam.system());
  const Matrix zero = Matrix::Zero(6, 1);
  SampledPwlObserver exact_plant(plant, {zero, zero}, h);  // L = 0: the plant itself, input held
  SampledObserverState s = exact_plant.make_state(beam.x0);
  BeamSignals out;
  Vector u(1), y(1);
  for (long k = 0; k < kSamples; ++k) {
    u[0] = beam.input(k * h);
    y = plant.C * s.xhat;
    out.y.push_back(y[0]);
    out.u.push_back(u[0]);
    exact_plant.step(s, y, u);
  }
  return out;
}

Vector beam_hysim_run(SampledPwlObserver& observer, const Vector& xhat0, const BeamSignals& sig) {
  SampledObserverState s = observer.make_state(xhat0);
  Vector u(1), y(1);
  for (long k = 0; k < kSamples; ++k) {
    u[0] = sig.u[k];
    y[0] = sig.y[k];
    observer.step(s, y, u);
  }
  return s.xhat;
}

void beam_pwl_observer_hysim(benchmark::State& state) {
  const double h = 1.0 / static_cast<double>(state.range(0));
  const models::PaperBeam beam = models::paper_beam();
  SampledPwlObserver observer(PwlSystem::from(beam.system()), {beam.paper_L1, beam.paper_L2}, h);
  const BeamSignals sig = beam_signals(h);
  Vector xhat;
  for (auto _ : state) {
    xhat = beam_hysim_run(observer, beam.xhat0, sig);
    benchmark::DoNotOptimize(xhat.data());
  }
  BeamPwlObserverTwin twin(observer.transition_matrix(0), observer.input_matrix(0), observer.transition_matrix(1), observer.input_matrix(1),
                           PwlSystem::from(beam.system()).boundaries[0].H);
  state.counters["agreement"] = (twin.run(beam.xhat0, sig.y.data(), sig.u.data(), kSamples) - xhat).cwiseAbs().maxCoeff();
  set_counters(state, kSamples);
}

void beam_pwl_observer_twin(benchmark::State& state) {
  const double h = 1.0 / static_cast<double>(state.range(0));
  const models::PaperBeam beam = models::paper_beam();
  // The twin's matrices are precomputed by the library (set-up, not the loop being compared).
  SampledPwlObserver observer(PwlSystem::from(beam.system()), {beam.paper_L1, beam.paper_L2}, h);
  const BeamPwlObserverTwin twin(observer.transition_matrix(0), observer.input_matrix(0), observer.transition_matrix(1),
                                 observer.input_matrix(1), PwlSystem::from(beam.system()).boundaries[0].H);
  const BeamSignals sig = beam_signals(h);
  for (auto _ : state) {
    const auto xhat = twin.run(beam.xhat0, sig.y.data(), sig.u.data(), kSamples);
    benchmark::DoNotOptimize(xhat.data());
  }
  set_counters(state, kSamples);
}

// ---- rotor: Lur'e observer (10), paper gains, on the loop-transformed plant ----
struct RotorSetup {
  models::PaperRotor rotor = models::paper_rotor();
  LoopTransformation loop = loop_transform(rotor.inclusion());
  Vector u = Vector::Constant(1, rotor.input_voltage);
};

std::vector<double> rotor_measurements(const RotorSetup& r, double h) {
  // The plant's own backward-Euler Moreau step (L = K = 0 turns the observer into the plant).
  SampledLureObserver plant(LureObserver(r.loop.inclusion, Matrix::Zero(3, 1), Matrix::Zero(1, 1)), h);
  Vector y = r.loop.inclusion.system.C * r.rotor.x0;
  SampledObserverState s = plant.make_state(r.rotor.x0, y, r.u);
  std::vector<double> out;
  for (long k = 0; k < kSamples; ++k) {
    y = r.loop.inclusion.system.C * s.xhat;
    out.push_back(y[0]);
    plant.step(s, y, r.u);
  }
  return out;
}

RotorObserverTwin rotor_observer_twin(const RotorSetup& r, double h) {
  const LureSystem& s = r.loop.inclusion.system;
  return RotorObserverTwin(s.A - r.rotor.paper_L * s.C, s.B, r.rotor.paper_L, s.G, s.H - r.rotor.paper_K * s.C, r.rotor.paper_K(0, 0),
                           r.rotor.friction(), r.loop.m[0], h);
}

void rotor_lure_observer_hysim(benchmark::State& state) {
  const double h = 1.0 / static_cast<double>(state.range(0));
  const RotorSetup r;
  SampledLureObserver observer(LureObserver(r.loop.inclusion, r.rotor.paper_L, r.rotor.paper_K), h);
  const std::vector<double> y = rotor_measurements(r, h);
  Vector yk(1), xhat;
  for (auto _ : state) {
    SampledObserverState s = observer.make_state(r.rotor.xhat0, Vector::Constant(1, y[0]), r.u);
    for (long k = 0; k < kSamples; ++k) {
      yk[0] = y[k];
      observer.step(s, yk, r.u);
    }
    xhat = s.xhat;
    benchmark::DoNotOptimize(xhat.data());
  }
  const RotorObserverTwin twin = rotor_observer_twin(r, h);
  state.counters["agreement"] = (twin.run(r.rotor.xhat0, y.data(), r.u[0], kSamples) - xhat).cwiseAbs().maxCoeff();
  set_counters(state, kSamples);
}

void rotor_lure_observer_twin(benchmark::State& state) {
  const double h = 1.0 / static_cast<double>(state.range(0));
  const RotorSetup r;
  const RotorObserverTwin twin = rotor_observer_twin(r, h);
  const std::vector<double> y = rotor_measurements(r, h);
  for (auto _ : state) {
    const auto xhat = twin.run(r.rotor.xhat0, y.data(), r.u[0], kSamples);
    benchmark::DoNotOptimize(xhat.data());
  }
  set_counters(state, kSamples);
}

// ---- rotor plant + observer as one l = 2 inclusion (Moreau, h = 1e-4, 20 s) ----
constexpr long kJointSteps = 200000;

RotorJointTwin rotor_joint_twin(const RotorSetup& r, double h) {
  const LureSystem& s = r.loop.inclusion.system;
  return RotorJointTwin(s.A, s.B, s.C, s.G, s.H, r.rotor.paper_L, r.rotor.paper_K(0, 0), r.rotor.friction(), r.loop.m[0], h, r.u[0]);
}

void rotor_joint_moreau_hysim(benchmark::State& state) {
  const RotorSetup r;
  const LurePlantAndObserver joint = plant_and_observer(LureObserver(r.loop.inclusion, r.rotor.paper_L, r.rotor.paper_K));
  MoreauOptions options;
  options.h = 1e-4;
  MoreauStepper stepper(joint.inclusion, options);
  const Vector z0 = joint.stack(r.rotor.x0, r.rotor.xhat0);
  Vector z;
  for (auto _ : state) {
    MoreauState s = make_moreau_state(joint.inclusion, z0, 0.0, constant_input(r.u));
    for (long k = 0; k < kJointSteps; ++k) stepper.step(s, r.u, r.u);
    z = s.x;
    benchmark::DoNotOptimize(z.data());
  }
  const RotorJointTwin twin = rotor_joint_twin(r, 1e-4);
  Eigen::Matrix<double, 6, 1> zt = z0;
  for (long k = 0; k < kJointSteps; ++k) twin.step(zt);
  state.counters["agreement"] = (zt - z).cwiseAbs().maxCoeff();
  set_counters(state, kJointSteps);
}

void rotor_joint_moreau_twin(benchmark::State& state) {
  const RotorSetup r;
  const RotorJointTwin twin = rotor_joint_twin(r, 1e-4);
  Eigen::Matrix<double, 6, 1> z0;
  z0 << r.rotor.x0, r.rotor.xhat0;
  for (auto _ : state) {
    Eigen::Matrix<double, 6, 1> z = z0;
    for (long k = 0; k < kJointSteps; ++k) twin.step(z);
    benchmark::DoNotOptimize(z.data());
  }
  set_counters(state, kJointSteps);
}

BENCHMARK(beam_pwl_observer_hysim)->Arg(1000)->Arg(10000)->Unit(benchmark::kMillisecond);
BENCHMARK(beam_pwl_observer_twin)->Arg(1000)->Arg(10000)->Unit(benchmark::kMillisecond);
BENCHMARK(rotor_lure_observer_hysim)->Arg(1000)->Arg(10000)->Unit(benchmark::kMillisecond);
BENCHMARK(rotor_lure_observer_twin)->Arg(1000)->Arg(10000)->Unit(benchmark::kMillisecond);
BENCHMARK(rotor_joint_moreau_hysim)->Unit(benchmark::kMillisecond);
BENCHMARK(rotor_joint_moreau_twin)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
