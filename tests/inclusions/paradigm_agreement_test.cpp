// The two paradigms on the same inclusion: Moreau time-stepping (on the loop-transformed system)
// against the event-driven stick/slip automaton (on the original one), run on CVODE.
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "hysim/models/paper_rotor.hpp"
#include "hysim/core/errors.hpp"
#include "hysim/core/run_comparison.hpp"
#include "hysim/core/set_valued/loop_transformation.hpp"
#include "hysim/core/set_valued/piecewise_linear_maps.hpp"
#include "hysim/core/set_valued/stick_slip_automaton.hpp"
#include "hysim/core/set_valued/stribeck_friction.hpp"
#include "hysim/models/belt_friction.hpp"
#include "hysim/models/forced_friction.hpp"
#include "hysim/solvers/event_driven.hpp"
#include "hysim/solvers/moreau.hpp"

using namespace hysim;
using namespace hysim::models;

namespace {

// The rotor of Doris et al. 2008, eq. (17) with T_fu = b_up x2 and Table I (hysim::models).
InclusionModel doris2008_rotor() {
  const models::PaperRotor paper = models::paper_rotor();
  InclusionModel rotor;
  rotor.name = "doris2008-rotor";
  rotor.inclusion.system = paper.system();
  rotor.inclusion.map = StribeckFriction(paper.friction());
  rotor.set_constant_input(Vector::Constant(1, paper.input_voltage));  // u = 2 V, as in Sec. IV-B
  rotor.x0 = paper.x0;
  rotor.t_end = 10.0;
  return rotor;
}

struct Reference {
  HybridArc arc;
  std::vector<double> times;
  std::vector<Vector> states;
};

Reference event_driven_reference(const InclusionModel& model, const std::vector<double>& times) {
  const HybridAutomaton automaton = stick_slip_automaton(model);
  Context ctx = automaton.make_context(model.x0, 0.0, model.input);
  EventDrivenOptions options;
  options.t_end = model.t_end;
  options.rtol = 1e-10;
  options.atol = 1e-12;
  options.output_times = times;
  Reference ref;
  const EventDrivenSummary summary = simulate_event_driven(automaton, ctx, options, ref.arc);
  REQUIRE(summary.ok());
  ref.times = times;
  for (double t : times) {
    bool found = false;
    for (std::size_t i = 0; i < ref.arc.size() && !found; ++i)
      if (ref.arc.time(i) == t) ref.states.emplace_back(ref.arc.state(i)), found = true;
    REQUIRE(found);
  }
  return ref;
}

HybridArc moreau_run(const InclusionModel& model, double h, double theta = 1.0) {
  const LoopTransformation lt = loop_transform(model.inclusion);
  REQUIRE(lt.monotone());
  MoreauOptions options;
  options.h = h;
  options.theta = theta;
  options.t_end = model.t_end;
  MoreauState state = make_moreau_state(lt.inclusion, model.x0, 0.0, model.input);
  HybridArc arc;
  const MoreauSummary summary = simulate_moreau(lt.inclusion, state, options, arc);
  REQUIRE(summary.ok());
  REQUIRE(summary.max_step_residual < 1e-10);
  // No chattering: wherever the run sticks, v = H x + D u is exactly 0 (the sample just before a
  // phase change carries the new step's state under the old label, so it is skipped).
  for (std::size_t i = 0; i + 1 < arc.size(); ++i) {
    if (arc.mode_names()[arc.mode(i)] != "stick" || arc.jump_index(i + 1) != arc.jump_index(i)) continue;
    double v = (model.inclusion.system.H * arc.state(i))(0);
    if (model.inclusion.system.D.size() != 0) v += (model.inclusion.system.D * model.input_at(arc.time(i)))(0);
    REQUIRE(v == 0.0);
  }
  return arc;
}

// Largest deviation from the reference over its output times (the Moreau arc has a sample at
// every step; a sample within 1e-6 h of a grid time is the state there).
double max_error(const HybridArc& arc, const Reference& ref, double h) {
  return max_state_error(arc, ref.arc, ref.times, {.time_tolerance = 1e-6 * h}).max;
}

// The largest |t_moreau - t_event| over matching events; both logs must list the same changes.
double max_transition_gap(const HybridArc& moreau, const HybridArc& reference) {
  const EventMatch m = match_events(moreau, reference);
  INFO(moreau.events().size() << " Moreau events, " << reference.events().size() << " event-driven");
  REQUIRE(m.same_sequence);
  return m.max_gap;
}

// Whether `value`, given to `digits` significant digits, is `stated` (as a document states it).
bool rounds_to(double value, double stated, int digits) {
  const double unit = std::pow(10.0, std::floor(std::log10(std::abs(stated))) - digits + 1);
  INFO(value << " stated as " << stated << " (" << digits << " significant digits)");
  return std::abs(value - stated) <= 0.5 * unit;
}

std::vector<double> grid(double t_end, int points) {
  std::vector<double> times;
  for (int k = 1; k <= points; ++k) times.push_back(t_end * k / points);
  return times;
}

}  // namespace

TEST_CASE("Moreau converges to the event-driven stick-slip solution: order 1 for theta = 1, 2 for theta = 1/2",
          "[paradigms][convergence]") {
  for (const InclusionModel& model : {belt_friction_model(), doris2008_rotor()}) {
    INFO(model.name);
    const Reference reference = event_driven_reference(model, grid(model.t_end, 8));
    const std::vector<double> steps = {2e-3, 1e-3, 5e-4, 2.5e-4};
    // Backward Euler is first order. The trapezoidal rule with the law split into its jump part
    // (implicit) and its smooth part (theta-rule, ThetaSplitMap) is second order between switches,
    // and a switch into or out of stick located to O(h) costs only O(h^2): the velocity is
    // continuous there, only its derivative jumps. Neither model reverses a slip (the [reversal]
    // test below is the case where that argument fails).
    // The figures docs/inclusions.md and README.md state, at the precision they state them (a
    // figure given to 3 digits must round to itself). The runs are deterministic: fixed steps
    // against a fixed-tolerance reference.
    const bool belt = model.name == "belt-friction";
    const double stated_order[2] = {belt ? 0.997 : 0.995, belt ? 1.86 : 2.07};     // theta = 1, 1/2
    const double stated_finest[2] = {belt ? 2.8e-3 : 5.4e-3, belt ? 1.5e-8 : 5.5e-7};  // error at h = 2.5e-4
    std::vector<double> finest;
    for (int t = 0; t < 2; ++t) {
      const double theta = t == 0 ? 1.0 : 0.5;
      std::vector<double> errors;
      for (double h : steps) errors.push_back(max_error(moreau_run(model, h, theta), reference, h));
      const ObservedOrder observed = observed_order(steps, errors);
      const double order = observed.fitted;
      // Printed on every run: these are the figures the docs report.
      WARN(model.name << ", theta = " << theta << ": errors " << errors[0] << " " << errors[1] << " " << errors[2] << " " << errors[3]
                      << ", observed order " << order);
      CHECK(rounds_to(order, stated_order[t], 3));
      CHECK(rounds_to(errors.back(), stated_finest[t], 2));
      // Pairwise orders (log2 of the ratio of successive errors): theta = 1 is first order at
      // every halving; theta = 1/2 is second order at every halving on the rotor, whose slips all
      // end in stick, but not on the belt, where they are erratic (1.5, 1.0, 3.3) and only the
      // fitted slope is near 2: the docs say so.
      for (std::size_t k = 1; k < errors.size(); ++k) {
        const double pairwise = observed.pairwise[k - 1];
        INFO("pairwise order " << pairwise << " between h = " << steps[k - 1] << " and " << steps[k]);
        if (theta == 1.0) {
          CHECK(pairwise > 0.95);
          CHECK(pairwise < 1.05);
        } else if (!belt) {
          CHECK(pairwise > 1.9);
          CHECK(pairwise < 2.3);
        }
      }
      finest.push_back(errors.back());
    }
    REQUIRE(finest[1] < 1e-2 * finest[0]);
  }
}

TEST_CASE("Both paradigms log the same stick/slip transitions, within O(h) of each other", "[paradigms][events]") {
  for (const InclusionModel& model : {belt_friction_model(), doris2008_rotor()}) {
    INFO(model.name);
    const Reference reference = event_driven_reference(model, {});
    REQUIRE(reference.arc.events().size() >= 3);
    // Every change of the event-driven run is a stick/slip change (no slip+ <-> slip- reversals here).
    for (std::size_t e = 0; e < reference.arc.events().size(); ++e)
      REQUIRE(reference.arc.event_label(e).find("stick") != std::string::npos);
    double previous_gap = 0.0;
    for (double h : {2e-3, 5e-4}) {
      const double gap = max_transition_gap(moreau_run(model, h), reference.arc);
      WARN(model.name << ", h = " << h << ": largest transition-time gap " << gap << " = " << gap / h << " h");
      // A stick phase ends when the required multiplier crosses the static bound; an O(h) state
      // error moves that crossing by O(h) divided by the multiplier's rate, hence the constant:
      // event times are first order but not within one step. docs/inclusions.md states the
      // constants (belt 11.9 and 11.5, rotor 4.8 and 5.2), to the digits it gives.
      const bool belt = model.name == "belt-friction";
      const double stated = h == 2e-3 ? (belt ? 11.9 : 4.8) : (belt ? 11.5 : 5.2);
      CHECK(rounds_to(gap / h, stated, 3 - (stated < 10.0)));
      if (previous_gap > 0.0) REQUIRE(gap < previous_gap);
      previous_gap = gap;
    }
  }
}

TEST_CASE("The stick/slip automaton has the three modes and six transitions", "[paradigms][automaton]") {
  const InclusionModel belt = belt_friction_model();
  const HybridAutomaton automaton = stick_slip_automaton(belt);
  REQUIRE(automaton.mode_names() == std::vector<std::string>{"slip+", "stick", "slip-"});
  REQUIRE(automaton.transition_count() == 6);
  const std::string dot = automaton.to_dot();
  for (const char* label : {"slip+->stick", "slip-->stick", "stick->slip+", "stick->slip-", "slip+->slip-", "slip-->slip+"})
    REQUIRE(dot.find(label) != std::string::npos);
  // Sticking is exact: in stick the relative velocity does not move.
  Vector x(2), xdot(2);
  const Vector u = belt.input_at(0.0);
  x << 0.3, u[0];
  automaton.mode(automaton.mode_id("stick")).flow(0.0, x, u, xdot);
  REQUIRE((belt.inclusion.system.H * xdot)(0) == Approx(0.0).margin(1e-15));  // dv/dt = H xdot (u is constant)
  REQUIRE(automaton.initial_mode(0.0, x, belt.input) == automaton.mode_id("stick"));
  x[0] = 1.5;  // the spring pulls harder than F_s: the mass leaves the belt backwards
  REQUIRE(automaton.initial_mode(0.0, x, belt.input) == automaton.mode_id("slip-"));
}

TEST_CASE("The stick/slip automaton builder refuses systems it cannot represent", "[paradigms][errors]") {
  const InclusionModel belt = belt_friction_model();
  // The belt's relative velocity has a feedthrough (D = -1): only a constant input is supported,
  // recognised from the signal when a run is set up.
  const HybridAutomaton belt_automaton = make_stick_slip_automaton(belt.inclusion);
  REQUIRE_THROWS_WITH(belt_automaton.make_context(belt.x0, 0.0, [](double t, VectorRef u) { u[0] = 0.2 + 0.01 * t; }),
                      Catch::Contains("D = [-1]") && Catch::Contains("time-varying input"));
  CHECK_NOTHROW(belt_automaton.make_context(belt.x0, 0.0, belt.input));
  REQUIRE_THROWS_WITH(make_stick_slip_automaton(LureInclusion{belt.inclusion.system, std::make_shared<const Saturation>(1.0, 1.0)}),
                      Catch::Contains("0 set-valued points"));
  REQUIRE_THROWS_WITH(make_stick_slip_automaton(LureInclusion{belt.inclusion.system, std::make_shared<const IntervalNormalCone>(0.0, kInfinity)}),
                      Catch::Contains("unbounded"));
  LureSystem reversed = belt.inclusion.system;
  reversed.G = -reversed.G;
  REQUIRE_THROWS_WITH(make_stick_slip_automaton(LureInclusion{reversed, belt.inclusion.map.component_ptr(0)}),
                      Catch::Contains("(H G)_00 = -1") && Catch::Contains("check the signs of G and H"));
  LureSystem two = belt.inclusion.system;
  two.G = Matrix::Identity(2, 2);
  two.H = Matrix::Identity(2, 2);
  two.D = Matrix::Zero(2, 1);
  REQUIRE_THROWS_WITH(make_stick_slip_automaton(LureInclusion{two, belt.inclusion.map.component_ptr(0)}), Catch::Contains("l = 2"));
  REQUIRE_THROWS_AS(make_stick_slip_automaton(LureInclusion{belt.inclusion.system, std::shared_ptr<const ScalarSetValuedMap>()}), ModelError);
  // An inclusion the other paradigms run: the automaton takes one component only.
  CHECK_NOTHROW(make_stick_slip_automaton(belt.inclusion));
  REQUIRE_THROWS_WITH(make_stick_slip_automaton(LureInclusion{two, DiagonalMap(std::vector<std::shared_ptr<const ScalarSetValuedMap>>{belt.inclusion.map.component_ptr(0), belt.inclusion.map.component_ptr(0)})}),
                      Catch::Contains("2 components") && Catch::Contains("ContactEventDriven"));
}

TEST_CASE("Coulomb oscillator: closed-form reversal and stick times in both paradigms", "[paradigms][closed_form]") {
  // xddot = -x - sign(xdot), xdot(0) = 0, x(0) = 4.5: each half period (pi) the amplitude drops by
  // 2, so the velocity reverses at t = pi (x = -2.5, spring force 2.5 > 1 = F_s) and sticks for
  // good at t = 2 pi (x = 0.5, spring force inside the static interval).
  Matrix A(2, 2), G(2, 1), H(1, 2);
  A << 0, 1, -1, 0;
  G << 0, 1;
  H << 0, 1;
  InclusionModel oscillator;
  oscillator.name = "coulomb-oscillator";
  oscillator.inclusion.system = LureSystem{.A = A, .B = Matrix::Zero(2, 0), .C = Matrix::Identity(2, 2), .G = G, .H = H};
  oscillator.inclusion.map = SignMap(-1.0, 1.0);
  oscillator.x0 = (Vector(2) << 4.5, 0.0).finished();
  oscillator.t_end = 8.0;
  const double pi = std::acos(-1.0);

  const Reference reference = event_driven_reference(oscillator, {oscillator.t_end});
  REQUIRE(reference.arc.mode_names()[reference.arc.mode(0)] == "slip-");
  REQUIRE(reference.arc.events().size() == 2);
  REQUIRE(reference.arc.event_label(0) == "slip-->slip+");
  REQUIRE(reference.arc.events()[0].time == Approx(pi).margin(1e-8));
  REQUIRE(reference.arc.event_label(1) == "slip+->stick");
  REQUIRE(reference.arc.events()[1].time == Approx(2 * pi).margin(1e-8));
  REQUIRE(reference.states[0][0] == Approx(0.5).margin(1e-8));

  const double h = 1e-3;
  const HybridArc moreau = moreau_run(oscillator, h);
  REQUIRE(moreau.mode_names()[moreau.mode(0)] == "slip-");
  // A reversal may show as slip- -> stick -> slip+ with a stick of one step: the step that
  // brackets the reversal ends exactly on v = 0. Drop such one-step sticks before comparing.
  std::vector<std::pair<std::string, double>> changes;
  for (std::size_t e = 0; e < moreau.events().size(); ++e) {
    const bool one_step_stick = e + 1 < moreau.events().size() && moreau.event_label(e) == "slip-->stick" &&
                                moreau.event_label(e + 1) == "stick->slip+" &&
                                moreau.events()[e + 1].time - moreau.events()[e].time <= h * (1 + 1e-9);
    if (one_step_stick) {
      changes.emplace_back("slip-->slip+", moreau.events()[e].time);
      ++e;
    } else {
      changes.emplace_back(moreau.event_label(e), moreau.events()[e].time);
    }
  }
  REQUIRE(changes.size() == 2);
  REQUIRE(changes[0].first == "slip-->slip+");
  REQUIRE(std::abs(changes[0].second - pi) <= 2 * h);
  REQUIRE(changes[1].first == "slip+->stick");
  REQUIRE(std::abs(changes[1].second - 2 * pi) <= 5 * h);
  REQUIRE(moreau.state(moreau.size() - 1)[0] == Approx(0.5).margin(10 * h));
  REQUIRE(moreau.state(moreau.size() - 1)[1] == 0.0);
}

TEST_CASE("theta = 1/2 after slip reversals: a reversal located to within a step costs O(h), so the order drops to 1",
          "[paradigms][convergence][reversal]") {
  // Forced friction at Fc = 0.4 reverses (v through 0 without sticking) again and again. The step
  // that brackets a reversal applies the friction of its end state to the whole step, so the
  // velocity is off by up to 2 Fc h (m = 1) after each reversal: first order, whatever theta.
  InclusionModel model = models::forced_friction_model({.Fc = 0.4});
  const Reference reference = event_driven_reference(model, grid(model.t_end, 8));
  long reversals = 0;
  for (std::size_t e = 0; e < reference.arc.events().size(); ++e)
    if (reference.arc.event_label(e) == "slip+->slip-" || reference.arc.event_label(e) == "slip-->slip+") ++reversals;
  INFO(reversals << " reversals in " << model.t_end << " s");
  REQUIRE(reversals >= 5);
  const std::vector<double> steps = {4e-3, 2e-3, 1e-3, 5e-4, 2.5e-4};
  std::vector<double> errors;
  for (double h : steps) errors.push_back(max_error(moreau_run(model, h, 0.5), reference, h));
  const double order = observed_order(steps, errors).fitted;
  WARN("forced friction Fc = 0.4, theta = 0.5: errors " << errors[0] << " " << errors[1] << " " << errors[2] << " " << errors[3] << " "
                                                        << errors[4] << ", observed order " << order);
  // First order, not second (measured: 1.07 over h = 4e-3 ... 2.5e-4).
  CHECK(order > 0.8);
  CHECK(order < 1.5);
  // And within the bound the argument gives: 2 Fc h per reversal, the oscillator damping rather
  // than growing what each one leaves (measured: 0.28 h to 0.38 h against 2 Fc R h >= 4 h).
  for (std::size_t k = 0; k < steps.size(); ++k) CHECK(errors[k] <= 2.0 * 0.4 * static_cast<double>(reversals) * steps[k]);
}
