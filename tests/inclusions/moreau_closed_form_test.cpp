// Moreau time-stepping against closed-form solutions: finite-time convergence of a relay, the
// periodic orbit of a relay-fed double integrator, exact sticking, and coupled (l > 1) steps.
#include <catch2/catch.hpp>

#include <cmath>

#include "hysim/core/errors.hpp"
#include "hysim/core/set_valued/loop_transformation.hpp"
#include "hysim/core/set_valued/piecewise_linear_maps.hpp"
#include "hysim/core/set_valued/stick_slip_automaton.hpp"
#include "hysim/models/belt_friction.hpp"
#include "hysim/models/relay.hpp"
#include "hysim/solvers/moreau.hpp"

using namespace hysim;
using namespace hysim::models;

namespace {

struct Run {
  MoreauSummary summary;
  HybridArc arc;
  MoreauState state;
};

Run run_model(const InclusionModel& model, const LureSystem& system, const DiagonalMap& map, MoreauOptions options) {
  Run run;
  run.state = make_moreau_state(LureInclusion{system, map}, model.x0, 0.0, model.input);
  run.summary = simulate_moreau(LureInclusion{system, map}, run.state, options, run.arc);
  return run;
}

}  // namespace

TEST_CASE("xdot in -a sign(x) reaches 0 at x0/a and stays exactly there", "[moreau][relay]") {
  for (double x0 : {1.0, -0.7}) {
    const RelayParameters p{.a = 2.0, .b = 0.0, .x0 = x0};
    const InclusionModel relay = relay_model(p);
    MoreauOptions options;
    options.h = 0.01;
    options.t_end = 2.0;
    const Run run = run_model(relay, relay.inclusion.system, relay.inclusion.map, options);
    REQUIRE(run.summary.ok());
    const double arrival = std::abs(x0) / p.a;
    REQUIRE(arrival == relay_arrival_time(p));
    for (std::size_t i = 0; i < run.arc.size(); ++i) {
      const double t = run.arc.time(i), x = run.arc.state(i)[0];
      if (t <= arrival - options.h) {
        // Backward Euler is exact on the slip phase: the right-hand side is constant there.
        REQUIRE(x == Approx(x0 - std::copysign(p.a * t, x0)).margin(1e-12));
        REQUIRE(run.arc.mode_names()[run.arc.mode(i)] == (x0 > 0 ? "slip+" : "slip-"));
      } else if (t >= arrival + options.h) {
        REQUIRE(x == 0.0);
        REQUIRE(run.arc.mode_names()[run.arc.mode(i)] == "stick");
      }
    }
    REQUIRE(run.arc.events().size() == 1);  // one phase change, no chattering afterwards
    REQUIRE(run.arc.event_label(0) == (x0 > 0 ? "slip+->stick" : "slip-->stick"));
    REQUIRE(run.arc.events()[0].time >= arrival - 1e-12);
    REQUIRE(run.arc.events()[0].time <= arrival + options.h + 1e-12);
    REQUIRE(run.summary.max_step_residual < 1e-12);
    REQUIRE(run.state.lambda[0] == Approx(0.0).margin(1e-15));
  }
}

TEST_CASE("xdot in -a sign(x) + b sticks at 0 with multiplier b/a", "[moreau][relay]") {
  const RelayParameters p{.a = 2.0, .b = 0.5, .x0 = 1.0};
  const InclusionModel relay = relay_model(p);
  MoreauOptions options;
  options.h = 1e-3;
  options.t_end = relay.t_end;
  const Run run = run_model(relay, relay.inclusion.system, relay.inclusion.map, options);
  REQUIRE(run.summary.ok());
  REQUIRE(run.state.x[0] == 0.0);
  REQUIRE(run.state.lambda[0] == Approx(p.b / p.a).epsilon(1e-12));
  REQUIRE(run.arc.events().size() == 1);
  REQUIRE(std::abs(run.arc.events()[0].time - relay_arrival_time(p)) <= options.h);
}

TEST_CASE("The relay-fed double integrator keeps its closed-form periodic orbit", "[moreau][relay][periodic]") {
  // xddot in -sign(x): energy E = xdot^2/2 + |x| is conserved; from (X, 0) the orbit has period 4 sqrt(2X).
  // The multiplier is implicit, so a step that crosses x = 0 applies the new sign for the whole
  // step: |xdot| changes by at most 2h there, E by at most 2h |xdot| ~ 2h per crossing, and the
  // period 4 sqrt(2E) by 4 dE. Over 3 periods (6 crossings) that bounds the errors below.
  Matrix A(2, 2), G(2, 1), H(1, 2);
  A << 0, 1, 0, 0;
  G << 0, 1;
  H << 1, 0;
  const LureSystem system{.A = A, .B = Matrix::Zero(2, 0), .C = H, .G = G, .H = H};
  const double X = 0.5, period = 4.0 * std::sqrt(2.0 * X);
  for (double h : {2e-3, 5e-4}) {
    MoreauOptions options;
    options.h = h;
    options.theta = 0.5;  // the trapezoidal rule does not damp the orbit
    options.t_end = 3.0 * period;
    Vector x0(2);
    x0 << X, 0.0;
    MoreauState state = make_moreau_state(LureInclusion{system, SignMap()}, x0);
    HybridArc arc;
    const MoreauSummary summary = simulate_moreau(LureInclusion{system, SignMap()}, state, options, arc);
    REQUIRE(summary.ok());
    // Downward zero crossings of x, by linear interpolation between samples.
    std::vector<double> crossings;
    for (std::size_t i = 1; i < arc.size(); ++i) {
      const double a = arc.state(i - 1)[0], b = arc.state(i)[0];
      if (a > 0.0 && b <= 0.0) crossings.push_back(arc.time(i - 1) + (arc.time(i) - arc.time(i - 1)) * a / (a - b));
    }
    REQUIRE(crossings.size() == 3);
    REQUIRE(crossings[0] == Approx(period / 4).margin(4 * h));
    for (std::size_t c = 1; c < crossings.size(); ++c) REQUIRE(crossings[c] - crossings[c - 1] == Approx(period).margin(20 * h));
    for (std::size_t i = 0; i < arc.size(); ++i) {
      const double energy = 0.5 * arc.state(i)[1] * arc.state(i)[1] + std::abs(arc.state(i)[0]);
      REQUIRE(energy == Approx(X).margin(13 * h));
    }
  }
}

TEST_CASE("A stuck belt velocity is exactly the belt's, with one event per stick/slip change", "[moreau][stick]") {
  const InclusionModel belt = belt_friction_model();
  const LoopTransformation lt = loop_transform(belt.inclusion);
  MoreauOptions options;
  options.h = 1e-3;
  options.t_end = belt.t_end;
  const Run run = run_model(belt, lt.inclusion.system, lt.inclusion.map, options);
  REQUIRE(run.summary.ok());
  long stuck_samples = 0;
  for (std::size_t i = 0; i < run.arc.size(); ++i) {
    // The sample just before a phase change holds the new step's state under the old phase's label.
    const bool before_jump = i + 1 < run.arc.size() && run.arc.jump_index(i + 1) == run.arc.jump_index(i) + 1;
    if (run.arc.mode_names()[run.arc.mode(i)] == "stick" && !before_jump) {
      REQUIRE(run.arc.state(i)[1] - belt.input_at(0.0)[0] == 0.0);  // relative velocity exactly 0
      ++stuck_samples;
    }
  }
  REQUIRE(stuck_samples > 100);
  // Stick-slip: alternating stick -> slip and slip -> stick changes, each a real phase.
  REQUIRE(run.arc.events().size() >= 4);
  for (std::size_t e = 1; e < run.arc.events().size(); ++e)
    REQUIRE(run.arc.events()[e].time - run.arc.events()[e - 1].time > 50 * options.h);
}

TEST_CASE("A diagonal l = 2 map of uncoupled relays gives the two scalar runs", "[moreau][coupled]") {
  Matrix A = Matrix::Zero(2, 2), G(2, 2), H = Matrix::Identity(2, 2);
  G << 2.0, 0.0, 0.0, 3.0;
  const LureSystem pair{.A = A, .B = Matrix::Identity(2, 2), .C = H, .G = G, .H = H};
  const DiagonalMap map = DiagonalMap::product(SignMap(), SignMap());
  MoreauOptions options;
  options.h = 1e-2;
  options.t_end = 1.5;
  Vector x0(2), u(2);
  x0 << 1.0, -2.0;
  u << 0.5, 1.0;
  MoreauState state = make_moreau_state(LureInclusion{pair, map}, x0, 0.0, constant_input(u));
  HybridArc arc;
  const MoreauSummary summary = simulate_moreau(LureInclusion{pair, map}, state, options, arc);
  REQUIRE(summary.ok());
  REQUIRE(summary.newton_iterations == 0);  // a diagonal M is solved by substitution, one resolvent per relay
  REQUIRE(summary.max_step_residual < 1e-10);
  for (int i = 0; i < 2; ++i) {
    const InclusionModel scalar = relay_model({.a = G(i, i), .b = u[i], .x0 = x0[i]});
    MoreauState s = make_moreau_state(scalar.inclusion, scalar.x0, 0.0, scalar.input);
    HybridArc a;
    REQUIRE(simulate_moreau(scalar.inclusion, s, options, a).ok());
    // Both end stuck at exactly 0 (by t = 2/3 and t = 1/2), so compare the whole arcs: every
    // sample of the scalar run against the pair's sample at the same time.
    long compared = 0, moving = 0;
    std::size_t k = 0;
    for (std::size_t r = 0; r < a.size(); ++r) {
      while (k < arc.size() && arc.time(k) < a.time(r) - 1e-12) ++k;
      if (k == arc.size() || std::abs(arc.time(k) - a.time(r)) > 1e-12) continue;
      CHECK(arc.state(k)[static_cast<Eigen::Index>(i)] == Approx(a.state(r)[0]).margin(1e-12));
      ++compared;
      if (a.state(r)[0] != 0.0) ++moving;
    }
    INFO("component " << i << ": " << compared << " samples compared, " << moving << " before the stick");
    CHECK(compared >= 150);  // every step of the 1.5 s run at h = 1e-2
    CHECK(moving >= 50);     // x_i = 0 is reached after 2/3 s and 1/2 s: the samples before are not zero
    REQUIRE(state.x[i] == Approx(s.x[0]).margin(1e-12));
  }
  REQUIRE(map.phase_name(state.regions) == "stick,stick");
  REQUIRE(arc.mode_names()[arc.mode(arc.size() - 1)] == "stick,stick");
}

TEST_CASE("Coupled multipliers: the semismooth Newton step solves the inclusion", "[moreau][coupled]") {
  // Two masses on a spring, each with Coulomb friction, driven by a force on the first one.
  Matrix A(4, 4), B(4, 1), G = Matrix::Zero(4, 2), H = Matrix::Zero(2, 4);
  A << 0, 0, 1, 0,  //
      0, 0, 0, 1,   //
      -2, 2, -0.1, 0,  //
      2, -2, 0, -0.1;
  B << 0, 0, 1, 0;
  G(2, 0) = 1.0;
  G(3, 1) = 1.0;
  G(2, 1) = 0.3;  // a coupling through the multipliers, so M is not diagonal
  H(0, 2) = 1.0;
  H(1, 3) = 1.0;
  const LureInclusion inclusion{.system = {.A = A, .B = B, .C = Matrix::Identity(4, 4), .G = G, .H = H},
                                .map = DiagonalMap::product(SignMap(-0.4, 0.4), SignMap(-0.3, 0.3))};
  MoreauOptions options;
  options.h = 1e-3;
  options.t_end = 10.0;
  MoreauState state =
      make_moreau_state(inclusion, Vector::Zero(4), 0.0, [](double t, VectorRef u) { u[0] = std::sin(t); });
  HybridArc arc;
  const MoreauSummary summary = simulate_moreau(inclusion, state, options, arc);
  REQUIRE(summary.ok());
  REQUIRE(summary.max_step_residual < 1e-9);
  REQUIRE(summary.jumps >= 2);
  REQUIRE(summary.stick_steps > 0);
  REQUIRE(summary.stick_steps < summary.steps);
}

TEST_CASE("A sweeping process xdot in -1 - N_{x >= 0}(x) stops exactly on the constraint", "[moreau][normal_cone]") {
  // Complementarity: the state slides down at unit speed and stays at x = 0 from t = x0 on.
  const LureInclusion inclusion{.system = {.A = Matrix::Zero(1, 1), .B = Matrix::Ones(1, 1), .C = Matrix::Ones(1, 1),
                                           .G = Matrix::Ones(1, 1), .H = Matrix::Ones(1, 1)},
                                .map = IntervalNormalCone(0.0, kInfinity)};
  MoreauOptions options;
  options.h = 0.01;
  options.t_end = 2.0;
  MoreauState state = make_moreau_state(inclusion, Vector::Constant(1, 0.75), 0.0, constant_input(Vector::Constant(1, -1.0)));
  HybridArc arc;
  const MoreauSummary summary = simulate_moreau(inclusion, state, options, arc);
  REQUIRE(summary.ok());
  for (std::size_t i = 0; i < arc.size(); ++i) REQUIRE(arc.state(i)[0] == Approx(std::max(0.75 - arc.time(i), 0.0)).margin(1e-12));
  REQUIRE(state.x[0] == 0.0);
  REQUIRE(state.lambda[0] == Approx(-1.0));  // the constraint's reaction, in N_[0,inf)(0) = (-inf, 0]
  REQUIRE(arc.events().size() == 1);
  REQUIRE(arc.event_label(0) == "free->contact");
}

TEST_CASE("A stepper advanced in pieces gives the run in one piece", "[moreau][stepper]") {
  const InclusionModel belt = belt_friction_model();
  const LoopTransformation lt = loop_transform(belt.inclusion);
  MoreauOptions options;
  options.h = 1e-3;
  options.t_end = 12.0;
  MoreauState whole = make_moreau_state(lt.inclusion, belt.x0, 0.0, belt.input);
  HybridArc whole_arc;
  REQUIRE(simulate_moreau(lt.inclusion, whole, options, whole_arc).ok());

  MoreauStepper stepper(lt.inclusion, options);
  MoreauState pieces = make_moreau_state(lt.inclusion, belt.x0, 0.0, belt.input);
  HybridArc pieces_arc;
  long phase_changes = 0;
  for (int k = 1; k <= 12; ++k) {
    const MoreauSummary s = stepper.advance_to(static_cast<double>(k), pieces, pieces_arc);
    REQUIRE(s.ok());
    phase_changes += s.jumps;
  }
  REQUIRE(pieces.t == 12.0);
  REQUIRE((pieces.x - whole.x).norm() < 1e-9);
  REQUIRE(pieces_arc.events().size() == whole_arc.events().size());
  REQUIRE(phase_changes == static_cast<long>(whole_arc.events().size()));
  for (std::size_t e = 0; e < whole_arc.events().size(); ++e) {
    REQUIRE(pieces_arc.event_label(e) == whole_arc.event_label(e));
    REQUIRE(pieces_arc.events()[e].time == Approx(whole_arc.events()[e].time).margin(1e-9));
  }
  REQUIRE_THROWS_WITH(stepper.advance_to(11.0, pieces, pieces_arc), Catch::Contains("before the state's time"));
  REQUIRE_THROWS_WITH(MoreauStepper(belt.inclusion, options),
                      Catch::Contains("simulate_moreau: component 0 of rho is not monotone") &&
                          Catch::Contains("the Moreau scheme needs a monotone map") && Catch::Contains("loop_transform(inclusion)"));
}
