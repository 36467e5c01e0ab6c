// MoreauOptions::law: where theta < 1 puts the set-valued law. On a law that is linear where the
// run goes (a saturation never reached: lambda = 2 v, so x'' = -x - 2 x', critically damped,
// x(t) = (1 + t) e^-t from x = 1 at rest) the split applies the theta-rule to the whole right-hand
// side, and theta = 1/2 is the trapezoidal rule, second order; the implicit law keeps lambda at
// the step end, which makes the scheme first order whatever theta. For theta = 1 the two laws are
// the same scheme, to the last bit.
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "hysim/core/set_valued/piecewise_linear_maps.hpp"
#include "hysim/solvers/moreau.hpp"

using namespace hysim;

namespace {

LureSystem damped_oscillator() {
  return LureSystem{.A = (Matrix(2, 2) << 0.0, 1.0, -1.0, 0.0).finished(),
                    .G = (Matrix(2, 1) << 0.0, 1.0).finished(),
                    .H = (Matrix(1, 2) << 0.0, 1.0).finished()};
}

Vector run_to(double t_end, double h, double theta, MoreauLaw law, MoreauSummary* summary = nullptr) {
  const LureSystem system = damped_oscillator();
  const DiagonalMap drag(Saturation(2.0, 100.0));
  MoreauOptions options;
  options.h = h;
  options.theta = theta;
  options.law = law;
  MoreauStepper stepper(LureInclusion{system, drag}, options);
  MoreauState state = make_moreau_state(LureInclusion{system, drag}, (Vector(2) << 1.0, 0.0).finished());
  HybridArc arc;
  const MoreauSummary s = stepper.advance_to(t_end, state, arc);
  REQUIRE(s.ok());
  if (summary) *summary = s;
  return state.x;
}

double observed_order(double theta, MoreauLaw law) {
  const double T = 3.0;
  const Vector exact = (Vector(2) << (1.0 + T) * std::exp(-T), -T * std::exp(-T)).finished();
  std::vector<double> errors;
  for (double h : {0.02, 0.01, 0.005}) errors.push_back((run_to(T, h, theta, law) - exact).lpNorm<Eigen::Infinity>());
  INFO("errors " << errors[0] << " " << errors[1] << " " << errors[2]);
  REQUIRE(errors[2] > 0.0);
  return std::log2(errors[1] / errors[2]);
}

}  // namespace

TEST_CASE("theta = 1/2: the split law is second order, the implicit law first order", "[inclusions][moreau][theta]") {
  const double split = observed_order(0.5, MoreauLaw::split);
  const double implicit = observed_order(0.5, MoreauLaw::implicit);
  INFO("observed orders: split " << split << ", implicit " << implicit);
  CHECK(split > 1.9);
  CHECK(split < 2.1);
  CHECK(implicit > 0.9);
  CHECK(implicit < 1.1);
}

TEST_CASE("theta = 1: both laws are the same scheme, and the report names the law only where it matters", "[inclusions][moreau][theta]") {
  MoreauSummary split, implicit;
  const Vector a = run_to(1.0, 0.01, 1.0, MoreauLaw::split, &split);
  const Vector b = run_to(1.0, 0.01, 1.0, MoreauLaw::implicit, &implicit);
  CHECK(a == b);
  CHECK(split.law_used == MoreauLaw::split);
  CHECK(implicit.law_used == MoreauLaw::implicit);
  CHECK_THAT(implicit.brief_report(), !Catch::Contains("law"));
  MoreauSummary half;
  run_to(1.0, 0.01, 0.5, MoreauLaw::implicit, &half);
  CHECK_THAT(half.brief_report(), Catch::Contains("theta = 0.5, whole law implicit"));
  CHECK_THAT(half.full_report(), Catch::Contains("0.5, implicit"));

  MoreauOptions bad;
  bad.law = static_cast<MoreauLaw>(7);
  CHECK_THAT(bad.validate(), Catch::Contains("law = 7 is not split or implicit"));
}
