// The event-driven step loop allocates nothing: a run ten times longer (ten times the steps and
// events) makes exactly as many heap allocations as a short one, once the arc has room for its
// samples and its event labels. The counter sees malloc and its kin, so Eigen temporaries, CVODE's
// own allocations and operator new all count (tests/support/allocation_counter_test.cpp shows it).
// Each model here exercises one step loop: plain guards (thermostat), the output grid, the
// stick/slip automaton's guards and stick flow, coupled components with the PWL observer's flow.
#include <catch2/catch.hpp>

#include "../support/allocation_counter.hpp"
#include "hysim/core/input.hpp"
#include "hysim/core/coupling.hpp"
#include "hysim/core/set_valued/stick_slip_automaton.hpp"
#include "hysim/core/set_valued/stribeck_friction.hpp"
#include "hysim/models/belt_friction.hpp"
#include "hysim/models/paper_beam.hpp"
#include "hysim/models/paper_rotor.hpp"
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
  parts.push_back({.name = "plant", .automaton = to_hybrid_automaton(PwlSystem::from(plant))});
  parts.push_back({.name = "observer",
                   .automaton = pwl_observer_automaton(PwlSystem::from(plant), {beam.paper_L1, beam.paper_L2}),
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

namespace {

HybridAutomaton rotor_automaton(const models::PaperRotor& rotor) {
  return make_stick_slip_automaton(LureInclusion{rotor.system(), std::make_shared<const StribeckFriction>(rotor.friction())});
}

// Every mode's flow, Jacobian and invariant and every transition's guard and reset, at a state
// where the stick/slip automaton's closures take their slipping branches (v != 0).
long allocations_of_direct_evaluations(const HybridAutomaton& ha, const Vector& x, const Vector& u, int repeats) {
  const int n = ha.state_dim();
  Vector dx(n), xp(n), g(4), c(8);
  Matrix J(n, n);
  const long before = test::heap_allocations();
  for (int k = 0; k < repeats; ++k) {
    for (ModeId q = 0; q < ha.mode_count(); ++q) {
      const Mode& mode = ha.mode(q);
      mode.flow(0.1 * k, x, u, dx);
      if (mode.jacobian) mode.jacobian(0.1 * k, x, u, J);
      if (mode.invariant) mode.invariant(0.1 * k, x, u, c.head(mode.invariant_dim));
    }
    for (TransitionId id = 0; id < ha.transition_count(); ++id) {
      const Transition& tr = ha.transition(id);
      if (tr.guard) tr.guard(0.1 * k, x, u, g.head(tr.guard_dim));
      if (tr.reset) tr.reset(0.1 * k, x, u, xp);
    }
  }
  return test::heap_allocations() - before;
}

}  // namespace

TEST_CASE("the stick/slip automaton's flows, guards, Jacobians and resets allocate nothing", "[allocation]") {
  HYSIM_SKIP_UNLESS_COUNTING_ALLOCATIONS();
  const models::PaperRotor rotor = models::paper_rotor();
  const HybridAutomaton ha = rotor_automaton(rotor);
  const Vector u = Vector::Constant(1, rotor.input_voltage);
  for (const double v : {0.3, -0.2, 0.0}) {  // slip+, slip- and stuck (v = x3 for the rotor)
    const Vector x = (Vector(3) << 0.01, 0.5, v).finished();
    allocations_of_direct_evaluations(ha, x, u, 1);  // warm-up: per-thread scratch gets its size
    INFO("v = " << v);
    CHECK(allocations_of_direct_evaluations(ha, x, u, 1000) == 0);
  }
}

TEST_CASE("an EventDrivenSimulator of the stick/slip rotor allocates nothing per step or event", "[allocation]") {
  HYSIM_SKIP_UNLESS_COUNTING_ALLOCATIONS();
  const models::PaperRotor rotor = models::paper_rotor();
  const HybridAutomaton ha = rotor_automaton(rotor);
  EventDrivenOptions options;
  options.t_end = 20.0;
  options.rtol = 1e-10;
  options.atol = 1e-12;
  // No output grid: the arc records the event samples and one sample per advance_to, in room
  // reserved beforehand (reserve_arc). Recording an event's label for the first time allocates it
  // (the arc stores names), so the counted window starts after every transition the run takes has
  // fired once. The window ends at t_end, so the end of the run is counted too.
  EventDrivenSimulator sim(ha, ha.make_context(rotor.x0, 0.0, constant_input(Vector::Constant(1, rotor.input_voltage))),
                           options);
  sim.advance_to(5.0);
  REQUIRE(sim.summary().ok());
  sim.reserve_arc(1000, 100);
  const long steps_before = sim.summary().steps, jumps_before = sim.summary().jumps;
  const std::size_t labels_before = sim.arc().labels().size();
  const long before = test::heap_allocations();
  for (int k = 1; k <= 30; ++k) sim.advance_to(5.0 + 0.5 * k);
  const long during = test::heap_allocations() - before;
  REQUIRE(sim.summary().ok());
  REQUIRE(sim.context().time() == 20.0);
  INFO("steps " << sim.summary().steps - steps_before << ", jumps " << sim.summary().jumps - jumps_before);
  REQUIRE(sim.summary().steps - steps_before > 1000);
  REQUIRE(sim.summary().jumps - jumps_before >= 2);  // stick -> slip and back while counting
  REQUIRE(sim.arc().labels().size() == labels_before);
  CHECK(during == 0);
}

TEST_CASE("the PWL plant + observer product allocates nothing in advance_to once warm", "[allocation]") {
  HYSIM_SKIP_UNLESS_COUNTING_ALLOCATIONS();
  const models::PaperBeam beam = models::paper_beam();
  const HybridAutomaton pair = couple_pwl_plant_and_observer(PwlSystem::from(beam.system()), {beam.paper_L1, beam.paper_L2}).automaton;
  Vector z0(12);
  z0 << beam.x0, beam.xhat0;
  EventDrivenOptions options;
  options.t_end = 0.2;
  options.rtol = 1e-10;
  options.atol = 1e-12;
  EventDrivenSimulator sim(pair, pair.make_context(z0, 0.0, [&](double t, VectorRef u) { u[0] = beam.input(t); }),
                           options);
  sim.advance_to(0.05);  // every product transition the run takes has fired once (labels recorded)
  REQUIRE(sim.summary().ok());
  sim.reserve_arc(1000, 100);
  const long steps_before = sim.summary().steps, jumps_before = sim.summary().jumps;
  const std::size_t labels_before = sim.arc().labels().size();
  const long before = test::heap_allocations();
  for (int k = 1; k <= 15; ++k) sim.advance_to(0.05 + 0.01 * k);
  const long during = test::heap_allocations() - before;
  REQUIRE(sim.summary().ok());
  INFO("steps " << sim.summary().steps - steps_before << ", jumps " << sim.summary().jumps - jumps_before);
  REQUIRE(sim.summary().steps - steps_before > 1000);
  REQUIRE(sim.summary().jumps - jumps_before >= 10);
  REQUIRE(sim.arc().labels().size() == labels_before);
  CHECK(during == 0);
}
