// Event-driven hot path: runs of 1000 events, a run resumed in 10^4 pieces, and the per-contact
// solver on a 16-mass friction chain. Report medians over repetitions:
//   event_driven_benchmark --benchmark_repetitions=10 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include "hysim/models/bouncing_ball.hpp"
#include "hysim/models/friction_chain.hpp"
#include "hysim/models/thermostat.hpp"
#include "hysim/solvers/contact_event_driven.hpp"
#include "hysim/solvers/event_driven.hpp"

using namespace hysim;

namespace {

// Thermostat: 1000 switchings = 500 periods of 4 ln 1.5 s.
void thermostat_1000_events(benchmark::State& state) {
  const models::ThermostatParameters params{};
  const auto thermostat = models::thermostat(params);
  EventDrivenOptions opt;
  opt.t_end = 500.0 * models::thermostat_period(params) - 0.1;
  opt.rtol = 1e-10;
  opt.atol = 1e-12;
  HybridArc arc(thermostat.mode_names(), 1);
  arc.reserve(4096, 2048);
  long events = 0;
  for (auto _ : state) {
    arc.clear();
    auto ctx = thermostat.make_context("heating", Vector::Constant(1, params.switch_on));
    const auto summary = simulate_event_driven(thermostat, ctx, opt, arc);
    events = summary.jumps;
    benchmark::DoNotOptimize(summary.t_final);
  }
  state.counters["events"] = static_cast<double>(events);
  state.counters["per_event_us"] =
      benchmark::Counter(static_cast<double>(events), benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(thermostat_1000_events)->Unit(benchmark::kMillisecond);

// Elastic bouncing ball (e = 1): 1000 impacts, each a reset onto the guard.
void elastic_ball_1000_impacts(benchmark::State& state) {
  const models::BouncingBallParameters params{.restitution = 1.0};
  const auto ball = models::bouncing_ball(params);
  EventDrivenOptions opt;
  opt.t_end = models::bouncing_ball_impact_time(params, 1.0, 1000) + 0.1;
  opt.rtol = 1e-10;
  opt.atol = 1e-12;
  HybridArc arc(ball.mode_names(), 2);
  arc.reserve(4096, 2048);
  long events = 0;
  for (auto _ : state) {
    arc.clear();
    auto ctx = ball.make_context("flight", (Vector(2) << 1.0, 0.0).finished());
    const auto summary = simulate_event_driven(ball, ctx, opt, arc);
    events = summary.jumps;
    benchmark::DoNotOptimize(summary.t_final);
  }
  state.counters["events"] = static_cast<double>(events);
}
BENCHMARK(elastic_ball_1000_impacts)->Unit(benchmark::kMillisecond);

// One run against the same run cut into 10^4 EventDrivenSimulator::advance_to pieces (ball with
// e = 0.9 over [0, 8]); the ratio of the two medians is the cost of resuming.
EventDrivenOptions piecewise_ball_options() {
  EventDrivenOptions opt;
  opt.t_end = 8.0;
  opt.rtol = 1e-10;
  opt.atol = 1e-12;
  return opt;
}

void ball_one_run(benchmark::State& state) {
  const auto ball = models::bouncing_ball({.restitution = 0.9});
  const auto opt = piecewise_ball_options();
  for (auto _ : state) {
    EventDrivenSimulator sim(ball, ball.make_context("flight", (Vector(2) << 1.0, 0.0).finished()), opt);
    benchmark::DoNotOptimize(sim.advance_to(opt.t_end).t_final);
  }
}
BENCHMARK(ball_one_run)->Unit(benchmark::kMillisecond);

void ball_10000_pieces(benchmark::State& state) {
  const auto ball = models::bouncing_ball({.restitution = 0.9});
  const auto opt = piecewise_ball_options();
  const int pieces = 10000;
  for (auto _ : state) {
    EventDrivenSimulator sim(ball, ball.make_context("flight", (Vector(2) << 1.0, 0.0).finished()), opt);
    for (int k = 1; k <= pieces; ++k) benchmark::DoNotOptimize(sim.advance_to(opt.t_end * k / pieces).t_final);
  }
}
BENCHMARK(ball_10000_pieces)->Unit(benchmark::kMillisecond);

// ContactEventDriven on the 16-mass friction chain (one Coulomb contact per mass, forced by
// 1.5 sin 2t) over 10 s, max_step 0.01; the solver is made once and warmed up (its first run
// creates CVODE and names the region vectors), as a caller running many pieces would.
void contact_chain16_10s(benchmark::State& state) {
  const models::InclusionModel chain = models::friction_chain_model({.N = 16});
  EventDrivenOptions opt;
  opt.t_end = 10.0;
  opt.max_step = 0.01;
  opt.interior_guard_checks = 0;  // the per-contact solver compares roots at step ends only
  ContactEventDriven solver(chain.inclusion, opt);
  const ContactState start = solver.make_state(chain.x0, 0.0, chain.input);
  HybridArc arc(std::vector<std::string>{}, chain.inclusion.system.state_dim());
  arc.reserve(100000, 10000);
  {
    ContactState s = start;
    solver.run(s, arc);
  }
  long events = 0;
  for (auto _ : state) {
    ContactState s = start;
    arc.clear();
    const EventDrivenSummary summary = solver.run(s, arc);
    events = summary.jumps;
    benchmark::DoNotOptimize(summary.t_final);
  }
  state.counters["events"] = static_cast<double>(events);
}
BENCHMARK(contact_chain16_10s)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
