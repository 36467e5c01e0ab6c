// What a Moreau run logs: velocity reversals as reversals (the rule in moreau.hpp), so the event
// log of the forced friction oscillator matches the event-driven stick/slip automaton label for
// label; and per-component phases for maps whose phase product cannot be enumerated.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "hysim/core/run_comparison.hpp"
#include "hysim/core/set_valued/piecewise_linear_maps.hpp"
#include "hysim/core/set_valued/stick_slip_automaton.hpp"
#include "hysim/solvers/event_driven.hpp"
#include "hysim/solvers/moreau.hpp"

using namespace hysim;

namespace {

// x'' + x + Fc Sign(x') ∋ sin(2t), unit mass, built here as a LureSystem.
LureSystem forced_friction_oscillator(double Fc) {
  Matrix A(2, 2), B(2, 1), G(2, 1), H(1, 2);
  A << 0, 1, -1, 0;
  B << 0, 1;
  G << 0, Fc;
  H << 0, 1;
  return LureSystem{.A = A, .B = B, .C = Matrix::Identity(2, 2), .G = G, .H = H};
}

void forcing(double t, VectorRef u) { u[0] = std::sin(2.0 * t); }

std::vector<std::string> labels(const HybridArc& arc) {
  std::vector<std::string> out;
  for (std::size_t e = 0; e < arc.events().size(); ++e) out.push_back(arc.event_label(e));
  return out;
}

}  // namespace

TEST_CASE("Forced friction oscillator: the Moreau event log matches the event-driven one label for label",
          "[moreau][reversal][paradigms]") {
  for (double Fc : {0.4, 0.8}) {
    const LureSystem system = forced_friction_oscillator(Fc);
    const DiagonalMap sign = SignMap(-1.0, 1.0);
    const double t_end = 20.0;

    const HybridAutomaton automaton = make_stick_slip_automaton(LureInclusion{system, sign.component_ptr(0)});
    Context ctx = automaton.make_context(Vector::Zero(2), 0.0, forcing);  // the mode follows from x0
    ctx.set_input(forcing, 0.5);  // sin(2 t): declared time scale 1/omega
    EventDrivenOptions event_options;
    event_options.t_end = t_end;
    event_options.rtol = 1e-10;
    event_options.atol = 1e-12;
    event_options.max_step = 1e-2;  // the guards depend on t through the input: sample them finely
    HybridArc reference;
    REQUIRE(simulate_event_driven(automaton, ctx, event_options, reference).ok());

    MoreauOptions options;
    options.h = 1e-4;
    options.t_end = t_end;
    MoreauState state = make_moreau_state(LureInclusion{system, sign}, Vector::Zero(2), 0.0, forcing);
    HybridArc arc;
    REQUIRE(simulate_moreau(LureInclusion{system, sign}, state, options, arc).ok());

    INFO("Fc = " << Fc);
    const std::vector<std::string> expected = labels(reference);
    REQUIRE(expected.size() >= 3);
    const EventMatch match = match_events(arc, reference, 20 * options.h);
    REQUIRE(labels(arc) == expected);
    INFO("largest gap " << match.max_gap << " s");
    CHECK(match.complete());  // every change within 20 h of its event-driven partner
    if (Fc == 0.4) {  // it sticks once (from the start) and then only reverses
      REQUIRE(expected[0] == "stick->slip+");
      for (std::size_t e = 1; e < expected.size(); ++e) REQUIRE(expected[e].find("stick") == std::string::npos);
      // The first stick->slip is where sin(2t) reaches Fc.
      REQUIRE(arc.events()[0].time == Approx(std::asin(Fc) / 2).margin(options.h));
    }
  }
}

TEST_CASE("Reversal rule: a one-step stop between opposite slips is one reversal at the arrival time", "[moreau][reversal]") {
  // x'' = -x - sign(x'), x(0) = 4.5, x'(0) = 0: slip- until the velocity reverses at t = pi, then
  // slip+ until it sticks for good at t = 2 pi. With h = pi / 1000 the step ending at t = pi puts
  // the velocity (nearly) on zero; whatever the step shows there, the log has the reversal.
  Matrix A(2, 2), G(2, 1), H(1, 2);
  A << 0, 1, -1, 0;
  G << 0, 1;
  H << 0, 1;
  const LureSystem oscillator{.A = A, .B = Matrix::Zero(2, 0), .C = Matrix::Identity(2, 2), .G = G, .H = H};
  const DiagonalMap sign = SignMap(-1.0, 1.0);
  const double pi = std::acos(-1.0);
  int held_reversals = 0;
  for (double h : {pi / 1000, 1e-3, 7e-4}) {
    MoreauOptions options;
    options.h = h;
    MoreauStepper stepper(LureInclusion{oscillator, sign}, options);
    MoreauState state = make_moreau_state(LureInclusion{oscillator, sign}, (Vector(2) << 4.5, 0.0).finished());
    HybridArc arc;
    ArcRecorder events_only(arc, sign, 2, 0);
    REQUIRE(stepper.advance_to(8.0, state, events_only).ok());
    INFO("h = " << h);
    REQUIRE(labels(arc) == std::vector<std::string>{"slip-->slip+", "slip+->stick"});
    REQUIRE(std::abs(arc.events()[0].time - pi) <= 2 * h);
    REQUIRE(std::abs(arc.events()[1].time - 2 * pi) <= 5 * h);
    REQUIRE(state.x[1] == 0.0);
    // The reversal's recorded state is where the velocity passed zero (within one step's change).
    REQUIRE(std::abs(arc.state_before(0)[1]) <= 2 * h);

    // The same by single steps: count the steps that ended exactly on v = 0 coming from slip-
    // and were then reported as the reversal (the case the rule exists for).
    MoreauState s = make_moreau_state(LureInclusion{oscillator, sign}, (Vector(2) << 4.5, 0.0).finished());
    while (s.t < 4.0) {
      const bool was_pending = s.any_pending();
      REQUIRE(stepper.step(s).ok);
      if (was_pending && s.regions[0] == 2 && s.jump_index == 1) ++held_reversals;
    }
    REQUIRE(s.jump_index == 1);
  }
  REQUIRE(held_reversals >= 1);  // the rule was exercised, not only direct slip- -> slip+ steps
}

TEST_CASE("A stick reached on the last step of advance_to is reported, step() keeps it pending", "[moreau][reversal]") {
  // xdot in -sign(x) + 0.5 from x = 1 reaches 0 at t = 2 and sticks.
  const LureSystem relay{.A = Matrix::Zero(1, 1), .B = Matrix::Ones(1, 1), .C = Matrix::Ones(1, 1),
                         .G = Matrix::Ones(1, 1), .H = Matrix::Ones(1, 1)};
  const DiagonalMap sign = SignMap(-1.0, 1.0);
  MoreauOptions options;
  options.h = 0.1;
  MoreauStepper stepper(LureInclusion{relay, sign}, options);
  MoreauState state = make_moreau_state(LureInclusion{relay, sign}, Vector::Ones(1), 0.0, constant_input(Vector::Constant(1, 0.5)));
  HybridArc arc;
  REQUIRE(stepper.advance_to(2.05, state, arc).ok());  // the step ending at 2.05 is the first on x = 0
  REQUIRE(state.x[0] == 0.0);
  REQUIRE(labels(arc) == std::vector<std::string>{"slip+->stick"});
  REQUIRE(sign.phase_name(state.regions) == "stick");
  REQUIRE_FALSE(state.any_pending());

  MoreauState online = make_moreau_state(LureInclusion{relay, sign}, Vector::Ones(1), 0.0, constant_input(Vector::Constant(1, 0.5)));
  while (online.x[0] != 0.0) REQUIRE(stepper.step(online).ok);
  REQUIRE(online.any_pending());  // reached the point; the next step says stick or reversal
  REQUIRE(sign.phase_name(online.regions) == "slip+");
  REQUIRE(online.jump_index == 0);
  REQUIRE(stepper.step(online).jumps == 1);
  REQUIRE(sign.phase_name(online.regions) == "stick");
  REQUIRE(online.jump_index == 1);
}

TEST_CASE("Events only and a streaming sink keep memory bounded, the CSV stream has the events", "[moreau][recording]") {
  const LureSystem system = forced_friction_oscillator(0.8);
  const DiagonalMap sign = SignMap(-1.0, 1.0);
  MoreauOptions options;
  options.h = 1e-4;
  MoreauStepper stepper(LureInclusion{system, sign}, options);

  MoreauState state = make_moreau_state(LureInclusion{system, sign}, Vector::Zero(2), 0.0, forcing);
  HybridArc arc;
  ArcRecorder events_only(arc, sign, 2, 0);
  const MoreauSummary summary = stepper.advance_to(200.0, state, events_only);  // 2e6 steps
  REQUIRE(summary.ok());
  REQUIRE(summary.jumps >= 100);
  REQUIRE(arc.events().size() == static_cast<std::size_t>(summary.jumps));
  // Two samples per event and the two ends: nothing per step.
  REQUIRE(arc.size() <= 2 * arc.events().size() + 2);

  MoreauState every_100 = make_moreau_state(LureInclusion{system, sign}, Vector::Zero(2), 0.0, forcing);
  HybridArc thinned;
  ArcRecorder recorder(thinned, sign, 2, 100);
  REQUIRE(stepper.advance_to(20.0, every_100, recorder).ok());
  std::size_t regular = 0;
  for (std::size_t i = 0; i < thinned.size(); ++i) {
    const double k = thinned.time(i) / options.h;
    if (std::abs(k - std::round(k / 100) * 100) < 1e-6) ++regular;
  }
  REQUIRE(regular >= 2000);
  REQUIRE(thinned.size() <= 2001 + 2 * thinned.events().size() + 1);

  std::ostringstream samples, events;
  CsvStreamRecorder csv(&samples, &events, sign, 2, 1000);
  MoreauState streamed = make_moreau_state(LureInclusion{system, sign}, Vector::Zero(2), 0.0, forcing);
  REQUIRE(stepper.advance_to(20.0, streamed, csv).ok());
  REQUIRE(streamed.x == every_100.x);
  std::istringstream event_lines(events.str());
  std::string line;
  std::getline(event_lines, line);
  REQUIRE(line == "t,j,label,x0,x1");
  std::size_t e = 0;
  while (std::getline(event_lines, line)) {
    REQUIRE(e < thinned.events().size());
    REQUIRE(line.find("," + thinned.event_label(e) + ",") != std::string::npos);
    ++e;
  }
  REQUIRE(e == thinned.events().size());
  const std::string all = samples.str();
  REQUIRE(static_cast<long>(std::count(all.begin(), all.end(), '\n')) == 1 + 1 + 200);  // header, start, every 1000th of 2e5
}

TEST_CASE("Progress is reported during a long run", "[moreau][progress]") {
  const LureInclusion inclusion{.system = forced_friction_oscillator(0.8), .map = SignMap(-1.0, 1.0)};
  MoreauOptions options;
  options.h = 1e-5;
  options.t_end = 1.0;  // 1e5 steps
  // The clock is read every 1024 steps; an interval far below the time 1024 steps take makes
  // every reading report, so the count is the number of readings, whatever the machine's speed.
  options.progress_interval_s = 1e-9;
  std::vector<double> reported;
  options.progress = [&](double t, long, long steps) {
    reported.push_back(t);
    REQUIRE(steps == std::lround(t / options.h));
  };
  MoreauState state = make_moreau_state(inclusion, Vector::Zero(2), 0.0, forcing);
  NullSink nothing;
  REQUIRE(simulate_moreau(inclusion, state, options, nothing).ok());
  INFO(reported.size() << " reports");
  REQUIRE(reported.size() >= 1e5 / 1024 - 1);
  REQUIRE(reported.size() <= 1e5 / 1024 + 1);
  for (std::size_t i = 1; i < reported.size(); ++i) REQUIRE(reported[i] > reported[i - 1]);
  REQUIRE(reported.back() < options.t_end);
  // An interval longer than any run reports nothing.
  options.progress_interval_s = 3600.0;
  reported.clear();
  MoreauState again = make_moreau_state(inclusion, Vector::Zero(2), 0.0, forcing);
  REQUIRE(simulate_moreau(inclusion, again, options, nothing).ok());
  REQUIRE(reported.empty());
}
