// The event-driven step loop allocates nothing: a run ten times longer (ten times the steps and
// events) makes exactly as many heap allocations as a short one, once the arc has room for its
// samples and its event labels. The counter sees malloc and its kin, so Eigen temporaries, CVODE's
// own allocations and operator new all count (tests/support/allocation_counter_test.cpp shows it).
// Each model here exercises one step loop: plain guards (thermostat), the output grid, the
// stick/slip automaton's guards and stick flow, coupled components with the PWL observer's flow.
#include <catch2/catch.hpp>

#include "../support/allocation_counter.hpp"
#include "hysim/core/coupling.hpp"
#include "hysim/core/set_valued/stick_slip_automaton.hpp"
#include "hysim/models/belt_friction.hpp"
#include "hysim/models/paper_beam.hpp"
#include "hysim/models/thermostat.hpp"
#include "hysim/observers/pwl_observer_automaton.hpp"
#include "hysim/solvers/event_driven.hpp"

using namespace hysim;

namespace {

struct Count {
  long allocations = 0;
  long jumps = 0;
  long steps = 0;
};

// Runs `ha` from a fresh context to t_end and counts the allocations of simulate_event_driven alone.
template <class MakeContext>
Count count_run(const HybridAutomaton& ha, MakeContext make_context, EventDrivenOptions options, double t_end) {
  HybridArc arc(ha.mode_names(), ha.state_dim());
  arc.reserve(200000, 20000);
  for (TransitionId id = 0; id < ha.transition_count(); ++id) arc.add_label(ha.transition(id).name);
  Context ctx = make_context();
  options.t_end = t_end;
  const long before = test::heap_allocations();
  const EventDrivenSummary s = simulate_event_driven(ha, ctx, options, arc);
  const long used = test::heap_allocations() - before;
  REQUIRE(s.ok());
  return {used, s.jumps, s.steps};
}

template <class MakeContext>
void check_length_independent(const HybridAutomaton& ha, MakeContext make_context, const EventDrivenOptions& options,
                              double t_short, long min_long_jumps) {
  count_run(ha, make_context, options, t_short);  // warm-up: per-thread scratch buffers get their size
  const Count short_run = count_run(ha, make_context, options, t_short);
  const Count long_run = count_run(ha, make_context, options, 10.0 * t_short);
  INFO("short run: " << short_run.allocations << " allocations, " << short_run.steps << " steps, " << short_run.jumps
                     << " jumps; long run: " << long_run.allocations << " allocations, " << long_run.steps
                     << " steps, " << long_run.jumps << " jumps");
  REQUIRE(long_run.steps >= 5 * short_run.steps);
  REQUIRE(long_run.jumps >= min_long_jumps);
  CHECK(short_run.allocations > 0);  // set-up does allocate (CVODE's memory): the counter is live
  CHECK(long_run.allocations == short_run.allocations);
}

}  // namespace

TEST_CASE("event-driven runs allocate the same whatever their length", "[allocation]") {
  HYSIM_SKIP_UNLESS_COUNTING_ALLOCATIONS();
  const models::ThermostatParameters params{};
  const auto thermostat = models::thermostat(params);
  const auto start = [&] { return thermostat.make_context("heating", Vector::Constant(1, params.switch_on)); };
  check_length_independent(thermostat, start, EventDrivenOptions{}, 20.0, 20);
}

TEST_CASE("event-driven runs on an output grid allocate the same whatever their length", "[allocation]") {
  HYSIM_SKIP_UNLESS_COUNTING_ALLOCATIONS();
  const models::ThermostatParameters params{};
  const auto thermostat = models::thermostat(params);
  const auto start = [&] { return thermostat.make_context("heating", Vector::Constant(1, params.switch_on)); };
  EventDrivenOptions options;
  options.output_interval = 0.01;
  options.record_every_step = true;
  check_length_independent(thermostat, start, options, 20.0, 20);
}

TEST_CASE("event-driven runs of the stick/slip automaton allocate the same whatever their length", "[allocation]") {
  HYSIM_SKIP_UNLESS_COUNTING_ALLOCATIONS();
  const models::InclusionModel belt = models::belt_friction_model();
  const HybridAutomaton ha = models::stick_slip_automaton(belt);
  const auto start = [&] { return ha.make_context(belt.x0, 0.0, belt.input); };
  EventDrivenOptions options;
  options.output_interval = 0.01;
  // Every mode and every guard of the automaton is exercised: stick, slip+ and the stick/slip changes.
  check_length_independent(ha, start, options, 12.0, 10);
}

TEST_CASE("event-driven runs of coupled plant and PWL observer allocate the same whatever their length",
          "[allocation]") {
  HYSIM_SKIP_UNLESS_COUNTING_ALLOCATIONS();
  const models::PaperBeam beam = models::paper_beam();
  const BimodalPwlSystem plant = beam.system();
  std::vector<Component> parts;
  parts.push_back({.name = "plant", .automaton = to_hybrid_automaton(plant)});
  parts.push_back({.name = "observer",
                   .automaton = pwl_observer_automaton(plant, beam.paper_L1, beam.paper_L2),
                   .input = [](double, ConstVectorRef u, const ComponentOutputs& y, VectorRef uo) {
                     uo[0] = u[0];
                     uo[1] = y[0][0];
                   }});
  const HybridAutomaton pair = couple(std::move(parts), plant.input_dim()).automaton;
  Vector z0(12);
  z0 << beam.x0, beam.xhat0;
  const auto mode_of = [&](const Vector& x) { return plant.H.dot(x) <= 0.0 ? "mode1" : "mode2"; };
  const std::string first = std::string(mode_of(beam.x0)) + "|" + mode_of(beam.xhat0);
  const auto start = [&] {
    Context ctx = pair.make_context(first, z0);
    ctx.set_input([&](double t, VectorRef u) { u[0] = beam.input(t); });
    return ctx;
  };
  EventDrivenOptions options;
  options.output_interval = 1e-4;
  // 35 Hz excitation: two plant and two observer switches per period, 0.02 s is most of a period.
  check_length_independent(pair, start, options, 0.02, 20);
}
