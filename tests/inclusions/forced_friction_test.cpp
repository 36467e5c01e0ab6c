// The forced friction oscillator x'' + x + Fc Sign(x') ∋ sin(2t) (models/forced_friction): its event
// sequence by both paradigms against an independent piecewise closed-form computation.
#include <catch2/catch.hpp>

#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "hysim/core/errors.hpp"
#include "hysim/core/set_valued/loop_transformation.hpp"
#include "hysim/models/forced_friction.hpp"
#include "hysim/solvers/event_driven.hpp"
#include "hysim/solvers/moreau.hpp"

using namespace hysim;
using namespace hysim::models;

namespace {

using Event = std::pair<std::string, double>;

// Independent reference for k = 1, c = 0, omega = 2 (k != omega^2), written without the
// library: between events the motion is known in closed form, and each event time is a root of
// a closed-form function, bracketed on a grid of 1e-3 and bisected to 1e-14.
//   stick at x_s:  leaves when lambda = (F0 sin(2t) - x_s) / Fc leaves [-1, 1]
//   slip, sign s:  x = a cos(t - t0) + b sin(t - t0) + F0/(1 - 4) sin(2t) - s Fc, until x' = 0;
//                  there it sticks if lambda is inside [-1, 1] (as seen from its side), else reverses.
std::vector<Event> reference_events(double Fc, double F0, double t_end) {
  const double p = F0 / (1.0 - 4.0);  // particular amplitude of sin(2t)
  auto bisect = [](auto f, double a, double b) {
    double fa = f(a);
    for (int i = 0; i < 200 && b - a > 1e-14; ++i) {
      const double m = 0.5 * (a + b), fm = f(m);
      if ((fm > 0) == (fa > 0)) {
        a = m;
        fa = fm;
      } else {
        b = m;
      }
    }
    return 0.5 * (a + b);
  };
  std::vector<Event> events;
  double t = 0.0, x = 0.0, v = 0.0;
  enum { stick, plus, minus } phase = stick;
  const double dt = 1e-3;
  while (t < t_end) {
    if (phase == stick) {
      const double xs = x;
      auto lambda = [&](double s) { return (F0 * std::sin(2 * s) - xs) / Fc; };
      double a = t, next = -1.0;
      for (double b = t + dt; b <= t_end + dt; a = b, b += dt)
        if (lambda(b) > 1.0 || lambda(b) < -1.0) {
          const bool up = lambda(b) > 1.0;
          next = bisect([&](double s) { return up ? lambda(s) - 1.0 : -1.0 - lambda(s); }, a, b);
          phase = up ? plus : minus;
          break;
        }
      if (next < 0.0 || next > t_end) break;
      events.emplace_back(phase == plus ? "stick->slip+" : "stick->slip-", next);
      t = next;
      v = 0.0;
    } else {
      const double s = phase == plus ? 1.0 : -1.0, t0 = t;
      const double a0 = x - p * std::sin(2 * t0) + s * Fc, b0 = v - 2 * p * std::cos(2 * t0);
      auto pos = [&](double r) { return a0 * std::cos(r - t0) + b0 * std::sin(r - t0) + p * std::sin(2 * r) - s * Fc; };
      auto vel = [&](double r) { return -a0 * std::sin(r - t0) + b0 * std::cos(r - t0) + 2 * p * std::cos(2 * r); };
      double a = t0, next = -1.0;
      for (double b = t0 + dt; b <= t_end + dt; a = b, b += dt)
        if (s * vel(b) <= 0.0) {
          next = bisect([&](double r) { return s * vel(r); }, a, b);
          break;
        }
      if (next < 0.0 || next > t_end) break;
      x = pos(next);
      v = 0.0;
      t = next;
      const double lambda = (F0 * std::sin(2 * t) - x) / Fc;
      if (phase == plus) {
        events.emplace_back(lambda >= -1.0 ? "slip+->stick" : "slip+->slip-", t);
        phase = lambda >= -1.0 ? stick : minus;
      } else {
        events.emplace_back(lambda <= 1.0 ? "slip-->stick" : "slip-->slip+", t);
        phase = lambda <= 1.0 ? stick : plus;
      }
    }
  }
  return events;
}

std::vector<Event> event_driven_events(const InclusionModel& model) {
  const HybridAutomaton automaton = stick_slip_automaton(model);
  Context ctx = automaton.make_context(model.x0, 0.0, model.input);
  REQUIRE(automaton.mode(ctx.mode()).name == "stick");  // at rest, |sin 0 - 0| < Fc
  EventDrivenOptions options;
  options.t_end = model.t_end;
  options.rtol = 1e-10;
  options.atol = 1e-12;
  // The guards depend on time through u(t) while the state sits still: until the solver honours
  // the input's declared time scale (model.input_time_scale), a step limit well below 1/omega
  // keeps CVODE from stepping over the exits from stick.
  options.max_step = 0.01;
  HybridArc arc;
  const EventDrivenSummary summary = simulate_event_driven(automaton, ctx, options, arc);
  REQUIRE(summary.ok());
  std::vector<Event> events;
  for (std::size_t e = 0; e < arc.events().size(); ++e) events.emplace_back(arc.event_label(e), arc.events()[e].time);
  return events;
}

// Moreau on the same model; a reversal that shows as a one-step stick (the step ends on v = 0)
// is read as the reversal.
std::vector<Event> moreau_events(const InclusionModel& model, double h) {
  const LoopTransformation lt = loop_transform(model.inclusion);
  REQUIRE(lt.monotone());
  MoreauOptions options;
  options.h = h;
  options.t_end = model.t_end;
  MoreauState state = make_moreau_state(lt.inclusion, model.x0, 0.0, model.input);
  HybridArc arc;
  REQUIRE(simulate_moreau(lt.inclusion, state, options, arc).ok());
  std::vector<Event> events;
  for (std::size_t e = 0; e < arc.events().size(); ++e) {
    const std::string& label = arc.event_label(e);
    const bool one_step_stick = e + 1 < arc.events().size() && arc.events()[e + 1].time - arc.events()[e].time <= h * (1 + 1e-9) &&
                                ((label == "slip-->stick" && arc.event_label(e + 1) == "stick->slip+") ||
                                 (label == "slip+->stick" && arc.event_label(e + 1) == "stick->slip-"));
    if (one_step_stick) {
      events.emplace_back(label == "slip-->stick" ? "slip-->slip+" : "slip+->slip-", arc.events()[e].time);
      ++e;
    } else {
      events.emplace_back(label, arc.events()[e].time);
    }
  }
  return events;
}

void compare(const std::vector<Event>& got, const std::vector<Event>& expected, double tolerance) {
  REQUIRE(got.size() == expected.size());
  for (std::size_t e = 0; e < got.size(); ++e) {
    INFO("event " << e << ": " << got[e].first << " at " << got[e].second << ", reference " << expected[e].first
                  << " at " << expected[e].second);
    CHECK(got[e].first == expected[e].first);
    CHECK(got[e].second == Approx(expected[e].second).margin(tolerance));  // with -s: both times
  }
}

}  // namespace

TEST_CASE("forced friction: parameters are checked and the input carries its time scale", "[models][forced_friction]") {
  const InclusionModel m = forced_friction_model();
  CHECK(m.name == "forced-friction");
  CHECK(m.t_end == 20.0);
  CHECK(m.input_time_scale == 0.5);
  CHECK_FALSE(m.input_is_constant());
  CHECK(m.input_at(0.25)[0] == Approx(std::sin(0.5)));
  CHECK_THROWS_WITH(forced_friction_model({.Fc = 0.0}), Catch::Contains("Fc = 0 must be > 0"));
  CHECK_THROWS_WITH(forced_friction_model({.omega = -1.0}), Catch::Contains("omega"));
  CHECK_THROWS_WITH(forced_friction_model({.k = NAN}), Catch::Contains("k = nan is not finite"));
}

TEST_CASE("forced friction, Fc = 0.8: sticks and slips repeatedly, both paradigms match the closed form",
          "[models][forced_friction][paradigms]") {
  const InclusionModel model = forced_friction_model();
  const std::vector<Event> reference = reference_events(0.8, 1.0, model.t_end);
  REQUIRE(reference.size() > 6);
  REQUIRE(reference[0].first == "stick->slip+");
  CHECK(reference[0].second == Approx(std::asin(0.8) / 2).margin(1e-12));
  int sticks = 0;
  for (const auto& [label, time] : reference) sticks += label.find("->stick") != std::string::npos;
  CHECK(sticks >= 3);  // repeatedly

  const std::vector<Event> event_driven = event_driven_events(model);
  CHECK(event_driven[0].second == Approx(std::asin(0.8) / 2).margin(1e-7));
  compare(event_driven, reference, 1e-6);

  // Moreau locates each event within the step that brackets it, and its trajectory is O(h) off:
  // the times are within 2 h (measured: 0.9 h at Fc = 0.8, 1.2 h at Fc = 0.4), at two step sizes.
  for (double h : {1e-3, 1e-4}) compare(moreau_events(model, h), reference, 2 * h);
}

TEST_CASE("forced friction, Fc = 0.4: sticks once, then only reverses", "[models][forced_friction][paradigms]") {
  const InclusionModel model = forced_friction_model({.Fc = 0.4});
  const std::vector<Event> reference = reference_events(0.4, 1.0, model.t_end);
  REQUIRE(reference.size() > 3);
  CHECK(reference[0].first == "stick->slip+");
  CHECK(reference[0].second == Approx(std::asin(0.4) / 2).margin(1e-12));
  for (std::size_t e = 1; e < reference.size(); ++e) CHECK(reference[e].first.find("stick") == std::string::npos);

  compare(event_driven_events(model), reference, 1e-6);
  // Moreau locates each event within the step that brackets it, and its trajectory is O(h) off:
  // the times are within 2 h (measured: 0.9 h at Fc = 0.8, 1.2 h at Fc = 0.4), at two step sizes.
  for (double h : {1e-3, 1e-4}) compare(moreau_events(model, h), reference, 2 * h);
}

TEST_CASE("forced friction: a context started in stick while slipping is refused", "[models][forced_friction][errors]") {
  const InclusionModel model = forced_friction_model({.xdot0 = 5.0});
  const HybridAutomaton automaton = stick_slip_automaton(model);
  CHECK_THROWS_WITH(automaton.make_context("stick", model.x0, 0.0, model.input),
                    Catch::Contains("outside the invariant of mode 'stick'"));
  CHECK(automaton.mode(automaton.make_context(model.x0, 0.0, model.input).mode()).name == "slip+");
  // Started in stick behind make_context's back, the solver refuses to run it.
  Context ctx = automaton.make_context("slip+", model.x0, 0.0, model.input);
  ctx.set_mode(automaton.mode_id("stick"));
  EventDrivenOptions options;
  options.t_end = 1.0;
  HybridArc arc;
  const EventDrivenSummary summary = simulate_event_driven(automaton, ctx, options, arc);
  CHECK(summary.termination == Termination::left_invariant);
  CHECK(summary.jumps == 0);
  CHECK(ctx.time() == 0.0);
}
