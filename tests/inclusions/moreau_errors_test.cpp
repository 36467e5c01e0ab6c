// Misuse of the Moreau stepper is refused with a message naming the culprit.
#include <catch2/catch.hpp>

#include <cmath>

#include "hysim/models/paper_rotor.hpp"
#include "hysim/core/errors.hpp"
#include "hysim/core/set_valued/loop_transformation.hpp"
#include "hysim/core/set_valued/piecewise_linear_maps.hpp"
#include "hysim/core/set_valued/stribeck_friction.hpp"
#include "hysim/models/belt_friction.hpp"
#include "hysim/models/relay.hpp"
#include "hysim/solvers/moreau.hpp"

using namespace hysim;
using namespace hysim::models;
using Catch::Contains;

TEST_CASE("Default Moreau options are valid, a summary says when it was never run", "[moreau][errors]") {
  REQUIRE(MoreauOptions{}.validate().empty());
  const MoreauSummary summary;
  REQUIRE(summary.termination == Termination::not_run);
  REQUIRE_FALSE(summary.ok());
  REQUIRE(summary.message.find("never called") != std::string::npos);
  REQUIRE(summary.brief_report().find("not_run") != std::string::npos);
  REQUIRE(summary.full_report().find("never called") != std::string::npos);
}

TEST_CASE("A non-monotone map is refused with its slope and a hint to loop-transform", "[moreau][errors]") {
  const InclusionModel belt = belt_friction_model();
  MoreauState state = make_moreau_state(belt.inclusion, belt.x0, 0.0, belt.input);
  HybridArc arc;
  REQUIRE_THROWS_AS(simulate_moreau(belt.inclusion, state, MoreauOptions{}, arc), ModelError);
  REQUIRE_THROWS_WITH(simulate_moreau(belt.inclusion, state, MoreauOptions{}, arc),
                      Contains("most negative slope -3 at v = ") && Contains("loop transformation"));

  // The paper's rotor friction with the paper's m = -0.02 is still refused.
  const auto stribeck = std::make_shared<const StribeckFriction>(models::paper_rotor().friction());
  Matrix A = Matrix::Zero(3, 3), G = Matrix::Zero(3, 1), H = Matrix::Zero(1, 3);
  A << 0, 1, -1, -0.1526, -4.6688, 0, 2.2301, 0, 0;
  G(2, 0) = 30.6748;
  H(0, 2) = 1.0;
  const LureSystem rotor{.A = A, .B = Matrix::Zero(3, 0), .C = Matrix::Zero(0, 3), .G = G, .H = H};
  LoopTransformOptions paper;
  paper.m = Vector::Constant(1, -0.02);
  const LoopTransformation lt = loop_transform(LureInclusion{rotor, DiagonalMap(stribeck)}, paper);
  MoreauState rotor_state = make_moreau_state(lt.inclusion, Vector::Zero(3));
  REQUIRE_THROWS_WITH(simulate_moreau(lt.inclusion, rotor_state, MoreauOptions{}, arc),
                      Contains("not monotone") && Contains("loop transformation"));
  // Its own loop transformation is accepted.
  const LoopTransformation exact = loop_transform(LureInclusion{rotor, DiagonalMap(stribeck)});
  MoreauState ok_state = make_moreau_state(exact.inclusion, Vector::Zero(3));
  MoreauOptions short_run;
  short_run.t_end = 0.01;
  REQUIRE(simulate_moreau(exact.inclusion, ok_state, short_run, arc).ok());
}

TEST_CASE("Wrong dimensions are refused", "[moreau][errors]") {
  const InclusionModel relay = relay_model();
  HybridArc arc;
  // A map with two components for a system with l = 1.
  REQUIRE_THROWS_WITH(make_moreau_state(LureInclusion{relay.inclusion.system, DiagonalMap::product(SignMap(), SignMap())}, relay.x0),
                      Contains("2 components") && Contains("l = 1"));
  REQUIRE_THROWS_WITH(make_moreau_state(relay.inclusion, Vector::Zero(2)), Contains("x0 has 2 entries"));
  LureSystem bad = relay.inclusion.system;
  bad.H = Matrix::Ones(1, 2);
  REQUIRE_THROWS_WITH(make_moreau_state(LureInclusion{bad, relay.inclusion.map}, relay.x0), Contains("H is 1x2"));
  MoreauState state = make_moreau_state(relay.inclusion, relay.x0);
  state.x = Vector::Zero(3);
  REQUIRE_THROWS_WITH(simulate_moreau(relay.inclusion, state, MoreauOptions{}, arc), Contains("state.x has 3 entries"));
}

TEST_CASE("Step sizes <= 0, bad theta and NaN input are refused", "[moreau][errors]") {
  const InclusionModel relay = relay_model();
  HybridArc arc;
  MoreauState state = make_moreau_state(relay.inclusion, relay.x0);
  for (double h : {0.0, -1e-3, std::nan(""), std::numeric_limits<double>::infinity()}) {
    MoreauOptions options;
    options.h = h;
    REQUIRE_THROWS_AS(simulate_moreau(relay.inclusion, state, options, arc), ArgumentError);
    REQUIRE(options.validate().find("h must be finite and > 0") != std::string::npos);
  }
  MoreauOptions options;
  options.theta = 0.3;
  options.record_every = -1;
  REQUIRE_THROWS_WITH(simulate_moreau(relay.inclusion, state, options, arc),
                      Contains("theta must be in [0.5, 1]") && Contains("record_every"));
  options = MoreauOptions{};
  options.t_end = std::nan("");
  REQUIRE_THROWS_WITH(simulate_moreau(relay.inclusion, state, options, arc), Contains("t_end"));
  options.t_end = -1.0;
  REQUIRE_THROWS_WITH(simulate_moreau(relay.inclusion, state, options, arc), Contains("before the state's time"));

  Vector nan_state = relay.x0;
  nan_state[0] = std::nan("");
  REQUIRE_THROWS_WITH(make_moreau_state(relay.inclusion, nan_state), Contains("x0[0] = nan is not finite"));
  state.x[0] = std::nan("");
  REQUIRE_THROWS_WITH(simulate_moreau(relay.inclusion, state, MoreauOptions{}, arc), Contains("not finite"));

  LureSystem nan_system = relay.inclusion.system;
  nan_system.A(0, 0) = std::nan("");
  REQUIRE_THROWS_WITH(make_moreau_state(LureInclusion{nan_system, relay.inclusion.map}, relay.x0), Contains("A(0,0) = nan is not finite"));
}

TEST_CASE("A NaN input signal stops the run with non_finite_state, not a crash", "[moreau][errors]") {
  const InclusionModel relay = relay_model();
  HybridArc arc;
  MoreauState state = make_moreau_state(relay.inclusion, relay.x0, 0.0,
                                        [](double t, VectorRef u) { u[0] = t < 0.5 ? 0.1 : std::nan(""); });
  MoreauOptions options;
  options.t_end = 1.0;
  const MoreauSummary summary = simulate_moreau(relay.inclusion, state, options, arc);
  REQUIRE(summary.termination == Termination::non_finite_state);
  REQUIRE(summary.t_final < 0.51);
}

TEST_CASE("A multiplier that does not oppose v is refused", "[moreau][errors]") {
  InclusionModel relay = relay_model();
  relay.inclusion.system.G(0, 0) = -1.0;  // xdot in +sign(x): the step problem has no unique solution
  MoreauState state = make_moreau_state(relay.inclusion, relay.x0);
  HybridArc arc;
  REQUIRE_THROWS_WITH(simulate_moreau(relay.inclusion, state, MoreauOptions{}, arc), Contains("does not oppose"));
}
