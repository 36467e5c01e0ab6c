// Exact propagation of PWL systems: switch times against closed forms, and the paper's beam
// against the event-driven solver.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

#include "hysim/core/errors.hpp"
#include "hysim/core/coupling.hpp"
#include "hysim/core/run_comparison.hpp"
#include "hysim/models/paper_beam.hpp"
#include "hysim/observers/pwl_observer_automaton.hpp"
#include "hysim/core/piecewise_linear_system.hpp"
#include "hysim/solvers/event_driven.hpp"
#include "hysim/solvers/pwl_exact.hpp"
#include "../support/one_sided_oscillator.hpp"

using namespace hysim;
using std::numbers::pi;

namespace {

// The bilinear oscillator q'' = -w1^2 q (q <= 0), -w2^2 q (q > 0): from q = 0, q' = v0 > 0 it
// spends pi/w2 above and pi/w1 below the plane, and crosses it with |q'| = v0 every time.
BimodalPwlSystem bilinear_oscillator(double w1, double w2) {
  BimodalPwlSystem s;
  s.A1 = (Matrix(2, 2) << 0.0, 1.0, -w1 * w1, 0.0).finished();
  s.A2 = (Matrix(2, 2) << 0.0, 1.0, -w2 * w2, 0.0).finished();
  s.B = (Matrix(2, 1) << 0.0, 1.0).finished();
  s.C = (Matrix(1, 2) << 1.0, 0.0).finished();
  s.H = Vector::Unit(2, 0);
  return s;
}

// x' = a_j x + u0 sin(w t): between switches x(t) = e^{a (t - ts)} (x(ts) - p(ts)) + p(t), with the
// periodic particular solution p(t) = u0 (a sin wt + w cos wt) / -(a^2 + w^2)... written out below.
double scalar_closed_form(double a, double u0, double w, double ts, double xs, double t) {
  auto p = [&](double s) { return -u0 * (a * std::sin(w * s) + w * std::cos(w * s)) / (a * a + w * w); };
  return std::exp(a * (t - ts)) * (xs - p(ts)) + p(t);
}

// Same labels in the same order, and the largest difference of switch times.
double largest_switch_time_difference(const HybridArc& exact, const HybridArc& reference) {
  const EventMatch m = match_events(exact, reference);
  CHECK(m.same_sequence);
  UNSCOPED_INFO("largest switch-time difference " << m.max_gap << " s over " << exact.events().size() << " switches");
  return m.max_gap;
}

}  // namespace

TEST_CASE("pwl_exact: the bilinear oscillator switches at the closed-form times pi/w2, pi/w1, ...", "[pwl][exact]") {
  const double w1 = 3.0, w2 = 1.3, v0 = 0.7;
  ExactPwlOptions opt;
  opt.t_end = 40.0;
  HybridArc arc;
  const auto s = simulate_pwl_exact(PwlSystem::from(bilinear_oscillator(w1, w2)), {}, 0.0, (Vector(2) << 0.0, v0).finished(), opt, arc);
  INFO(s.brief_report());
  REQUIRE(s.ok());
  // x(0) is on the plane moving up: it starts in mode2 (no switch at t = 0), comes back down
  // through the plane pi/w2 later, and then alternately pi/w1 and pi/w2 later.
  CHECK(arc.mode_names()[arc.mode(0)] == "mode2");
  std::vector<double> expected;
  for (double t = pi / w2; t < opt.t_end; t += expected.size() % 2 ? pi / w1 : pi / w2) expected.push_back(t);
  REQUIRE(arc.events().size() == expected.size());
  for (std::size_t e = 0; e < expected.size(); ++e) {
    CHECK(arc.event_label(e) == (e % 2 == 0 ? "enter_mode1" : "enter_mode2"));
    CHECK(arc.events()[e].time == Approx(expected[e]).margin(1e-13 * std::max(1.0, expected[e])));
    CHECK(std::abs(arc.state_before(e)[1]) == Approx(v0).epsilon(1e-13));
    CHECK(std::abs(arc.state_before(e)[0]) <= 1e-14);
  }
}

TEST_CASE("pwl_exact: a forced scalar PWL system switches where its closed-form solution crosses zero", "[pwl][exact]") {
  // Mode 1 (x <= 0): a = -0.5, mode 2: a = -4. The independent check: for each switch, the closed
  // form from the previous switch, bisected to 1e-15 in t.
  const double a1 = -0.5, a2 = -4.0, u0 = 2.0, w = 5.0;
  BimodalPwlSystem s;
  s.A1 = Matrix::Constant(1, 1, a1);
  s.A2 = Matrix::Constant(1, 1, a2);
  s.B = Matrix::Constant(1, 1, 1.0);
  s.C = Matrix::Constant(1, 1, 1.0);
  s.H = Vector::Constant(1, 1.0);
  ExactPwlOptions opt;
  opt.t_end = 10.0;
  HybridArc arc;
  const auto run = simulate_pwl_exact(PwlSystem::from(s), {.amplitude = u0, .angular_frequency = w}, 0.0, Vector::Constant(1, -0.3), opt, arc);
  INFO(run.brief_report());
  REQUIRE(run.ok());
  REQUIRE(arc.events().size() >= 10);
  double ts = 0.0, xs = -0.3;
  double a = a1;
  for (std::size_t e = 0; e < arc.events().size(); ++e) {
    // The first zero of the closed form after ts: scan with a step far below the period, bisect.
    auto x = [&](double t) { return scalar_closed_form(a, u0, w, ts, xs, t); };
    double lo = ts + 1e-9, hi = lo;
    const double sign0 = a == a1 ? -1.0 : 1.0;  // the side the mode lives on
    while (sign0 * x(hi) > 0.0) lo = hi, hi += 1e-3;
    for (int it = 0; it < 200 && hi - lo > 1e-16 * hi; ++it) {
      const double m = 0.5 * (lo + hi);
      (sign0 * x(m) > 0.0 ? lo : hi) = m;
    }
    CHECK(arc.events()[e].time == Approx(hi).epsilon(1e-13));
    ts = arc.events()[e].time;
    xs = 0.0;
    a = a == a1 ? a2 : a1;
  }
  // Between switches the state follows the closed form too (final sample).
  const std::size_t last = arc.size() - 1;
  CHECK(arc.state(last)[0] == Approx(scalar_closed_form(a, u0, w, ts, 0.0, 10.0)).epsilon(1e-12));
}

TEST_CASE("pwl_exact: the paper's beam switches when the event-driven solver (rtol 1e-12) says, over 2 s", "[pwl][exact][paper]") {
  const auto beam = models::paper_beam();
  const auto system = beam.system();
  const double omega = 2.0 * pi * beam.excitation_frequency_hz;
  ExactPwlOptions opt;
  opt.t_end = 2.0;
  HybridArc exact;
  const auto s = simulate_pwl_exact(PwlSystem::from(system), {.amplitude = beam.excitation_amplitude_N, .angular_frequency = omega}, 0.0, beam.x0,
                                    opt, exact);
  INFO(s.brief_report());
  REQUIRE(s.ok());

  // The beam at rest is on the plane; u'(0) > 0 moves it into mode2 (the third derivative of
  // H^T x is u'(0) h^T M^-1 h > 0), and both solvers start there by their own rules: no switch
  // near t = 0.
  const HybridAutomaton ha = to_hybrid_automaton(PwlSystem::from(system));
  Context ctx = ha.make_context(beam.x0, 0.0, [&](double t, VectorRef u) { u[0] = beam.input(t); });
  CHECK(ha.mode(ctx.mode()).name == "mode2");
  CHECK(exact.mode_names()[exact.mode(0)] == "mode2");
  EventDrivenOptions eo;
  eo.t_end = 2.0;
  eo.rtol = 1e-12;
  eo.atol = 1e-16;
  HybridArc reference;
  const auto r = simulate_event_driven(ha, ctx, eo, reference);
  INFO(r.brief_report());
  REQUIRE(r.ok());
  REQUIRE(exact.mode_names() == reference.mode_names());
  REQUIRE(exact.events().size() == reference.events().size());
  REQUIRE(exact.events().size() > 50);
  CHECK(exact.events()[0].time > 0.25 / beam.excitation_frequency_hz);  // the first switch: coming back down
  CHECK(largest_switch_time_difference(exact, reference) <= 1e-9);
  // And the states at the end agree to the reference's accuracy.
  const Vector xe = exact.state(exact.size() - 1), xr = reference.state(reference.size() - 1);
  CHECK((xe - xr).norm() <= 1e-8 * xr.norm());
}

TEST_CASE("pwl_exact: beam plant and observer stacked switch with the coupled automaton on the event-driven solver",
          "[pwl][exact][paper]") {
  const auto beam = models::paper_beam();
  const auto system = beam.system();
  ExactPwlOptions opt;
  opt.t_end = 0.5;
  ExactPwlSimulator sim(sign_switched_plant_and_observer(PwlSystem::from(system), {beam.paper_L1, beam.paper_L2}),
                        {.amplitude = beam.excitation_amplitude_N, .angular_frequency = 2.0 * pi * beam.excitation_frequency_hz}, opt);
  Vector z0(12);
  z0 << beam.x0, beam.xhat0;
  HybridArc exact;
  REQUIRE(sim.run(0.0, z0, exact).ok());

  std::vector<Component> parts;
  parts.push_back({.name = "plant", .automaton = to_hybrid_automaton(PwlSystem::from(system))});
  parts.push_back({.name = "observer",
                   .automaton = pwl_observer_automaton(PwlSystem::from(system), {beam.paper_L1, beam.paper_L2}),
                   .input = [](double, ConstVectorRef u, const ComponentOutputs& y, VectorRef uo) {
                     uo[0] = u[0];
                     uo[1] = y[0][0];
                   }});
  const HybridAutomaton pair = couple(std::move(parts), 1).automaton;
  Context ctx = pair.make_context(z0, 0.0, [&](double t, VectorRef u) { u[0] = beam.input(t); });
  CHECK(pair.mode(ctx.mode()).name == "mode2|mode2");  // the plant at rest moves into mode2, as above
  CHECK(exact.mode_names()[exact.mode(0)] == "mode2|mode2");
  EventDrivenOptions eo;
  eo.t_end = 0.5;
  eo.rtol = 1e-12;
  eo.atol = 1e-16;
  HybridArc reference;
  REQUIRE(simulate_event_driven(pair, ctx, eo, reference).ok());
  REQUIRE(exact.mode_names() == reference.mode_names());
  REQUIRE(exact.events().size() == reference.events().size());
  REQUIRE(exact.events().size() > 20);
  CHECK(largest_switch_time_difference(exact, reference) <= 1e-9);
}

TEST_CASE("pwl_exact: beam plant and observer over 2 s, x(2) 5e-11 from the event-driven solver at rtol 1e-12, as README.md states",
          "[pwl][exact][paper]") {
  // The cross-check README.md's work-precision table rests on (benchmarks/work_precision.cpp,
  // system beam_observer): plant + observer with the paper's gains, 12 states, 2 s, x(2) by
  // exact propagation against the event-driven reference at rtol 1e-12, atol 1e-16 (the
  // benchmark's 1e-4 rtol), the distance the largest |difference| of a component. Both start where
  // the state says (the plant at rest moves into mode2), so they switch alike: the same 152
  // switches, at times 1e-11 s apart.
  const auto beam = models::paper_beam();
  const PwlSystem plant = PwlSystem::from(beam.system());
  Vector z0(12);
  z0 << beam.x0, beam.xhat0;
  ExactPwlOptions opt;
  opt.t_end = 2.0;
  ExactPwlSimulator sim(sign_switched_plant_and_observer(plant, {beam.paper_L1, beam.paper_L2}),
                        {.amplitude = beam.excitation_amplitude_N, .angular_frequency = 2.0 * pi * beam.excitation_frequency_hz}, opt);
  HybridArc exact;
  REQUIRE(sim.run(0.0, z0, exact).ok());
  const HybridAutomaton coupled = couple_pwl_plant_and_observer(plant, {beam.paper_L1, beam.paper_L2}).automaton;
  const auto input = [&](double t, VectorRef u) { u[0] = beam.input(t); };
  Context ctx = coupled.make_context(z0, 0.0, input);
  ctx.set_input(input);
  CHECK(coupled.mode(ctx.mode()).name == "mode2|mode2");
  EventDrivenOptions eo;
  eo.t_end = 2.0;
  eo.rtol = 1e-12;
  eo.atol = 1e-16;
  HybridArc reference;
  REQUIRE(simulate_event_driven(coupled, ctx, eo, reference).ok());
  REQUIRE(exact.mode_names() == reference.mode_names());
  REQUIRE(reference.events().size() == exact.events().size());
  REQUIRE(exact.events().size() > 100);
  CHECK(largest_switch_time_difference(exact, reference) <= 1e-9);
  const Vector xr = reference.state(reference.size() - 1);
  const double distance = final_state_error(exact, reference);
  INFO("max |x_exact(2) - x_event_driven(2)| = " << distance << " (|x(2)| = " << xr.cwiseAbs().maxCoeff() << ")");
  // README: "cross-checked by pwl_exact for the beam, 5e-11 apart". The distance is the
  // reference's own error (CVODE at rtol 1e-12 over 2 s of 35 Hz forcing; the exact solution's
  // switch times agree with it to 1e-11 s): fixed for a given build, but its second digit follows
  // CVODE's step sequence, so the README states one digit: it must round to 5e-11, [4.5e-11, 5.5e-11).
  CHECK(distance >= 4.5e-11);
  CHECK(distance < 5.5e-11);
}

TEST_CASE("pwl_exact: a state at rest on the plane starts on the side the input moves it to, as make_context does",
          "[pwl][exact][initial_mode]") {
  // x = 0, u = a sin(w t): H^T x = x1 has x1' = x1'' = 0 and x1''' = a w, so the sign of a
  // decides, from the third Taylor coefficient. No switch at t = 0, and the same first switch as
  // the event-driven solver started by HybridAutomaton's rule.
  const BimodalPwlSystem s = test::one_sided_oscillator();
  const HybridAutomaton ha = to_hybrid_automaton(PwlSystem::from(s));
  for (const double amplitude : {1.0, -1.0}) {
    INFO("amplitude " << amplitude);
    const double w = 3.0;
    ExactPwlOptions opt;
    opt.t_end = 5.0;
    HybridArc exact;
    REQUIRE(simulate_pwl_exact(PwlSystem::from(s), {.amplitude = amplitude, .angular_frequency = w}, 0.0, Vector::Zero(2), opt, exact).ok());
    const std::string expected = amplitude > 0.0 ? "mode2" : "mode1";
    CHECK(exact.mode_names()[exact.mode(0)] == expected);
    Context ctx = ha.make_context(Vector::Zero(2), 0.0, [=](double t, VectorRef u) { u[0] = amplitude * std::sin(w * t); });
    CHECK(ha.mode(ctx.mode()).name == expected);
    EventDrivenOptions eo;
    eo.t_end = 5.0;
    eo.rtol = 1e-12;
    eo.atol = 1e-16;
    HybridArc reference;
    REQUIRE(simulate_event_driven(ha, ctx, eo, reference).ok());
    REQUIRE(!exact.events().empty());
    REQUIRE(exact.events().size() == reference.events().size());
    CHECK(exact.events()[0].time > 0.1);
    CHECK(largest_switch_time_difference(exact, reference) <= 1e-9);
  }
}

TEST_CASE("pwl_exact: bad input is refused with a message naming it", "[pwl][exact][bad-input]") {
  const BimodalPwlSystem s = bilinear_oscillator(1.0, 2.0);
  ExactPwlOptions bad;
  bad.step_fraction = 0.5;
  CHECK_THROWS_AS(ExactPwlSimulator(SignSwitchedLinearSystem::from(PwlSystem::from(s)), {}, bad), ArgumentError);
  CHECK_THROWS_AS(ExactPwlSimulator(SignSwitchedLinearSystem::from(PwlSystem::from(s)), {.amplitude = 1.0, .angular_frequency = -1.0}, {}),
                  ArgumentError);
  ExactPwlSimulator sim(SignSwitchedLinearSystem::from(PwlSystem::from(s)), {}, {});
  HybridArc arc;
  CHECK_THROWS_AS(sim.run(0.0, Vector::Zero(3), arc), ArgumentError);
  BimodalPwlSystem two_inputs = s;
  two_inputs.B = Matrix::Zero(2, 2);
  CHECK_THROWS_WITH(SignSwitchedLinearSystem::from(PwlSystem::from(two_inputs)), Catch::Contains("2 inputs"));
  SignSwitchedLinearSystem broken = SignSwitchedLinearSystem::from(PwlSystem::from(s));
  broken.A.pop_back();
  CHECK_THROWS_WITH(broken.validate(), Catch::Contains("need 2 matrices"));
  // Three regions are not the sign pattern of one plane.
  PwlSystem three = PwlSystem::from(s);
  three.A.push_back(s.A2);
  three.boundaries.push_back({.mode_a = 1, .mode_b = 2, .H = (Vector(2) << 0.0, 1.0).finished()});
  three.mode_names.clear();
  CHECK_THROWS_WITH(SignSwitchedLinearSystem::from(three), Catch::Contains("3 modes and 2 boundaries"));
}
