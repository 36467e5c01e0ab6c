// Set-valued maps: values, resolvents, monotonicity, loop transformation, phases.
#include <catch2/catch.hpp>

#include <cmath>
#include <memory>
#include <vector>

#include "hysim/models/paper_rotor.hpp"
#include "hysim/core/errors.hpp"
#include "hysim/core/set_valued/diagonal_map.hpp"
#include "hysim/core/set_valued/loop_transformation.hpp"
#include "hysim/core/set_valued/monotonicity.hpp"
#include "hysim/core/set_valued/piecewise_linear_maps.hpp"
#include "hysim/core/set_valued/stribeck_friction.hpp"
#include "hysim/core/set_valued/theta_split_map.hpp"
#include "hysim/models/belt_friction.hpp"

using namespace hysim;
using namespace hysim::models;

namespace {

// Forwards everything except the resolvent, so the generic (Newton) resolvent can be compared
// with a map's closed form.
class GenericResolventOf final : public ScalarSetValuedMap {
 public:
  explicit GenericResolventOf(std::shared_ptr<const ScalarSetValuedMap> map) : map_(std::move(map)) {}
  std::string describe() const override { return "generic(" + map_->describe() + ")"; }
  Interval value(double v) const override { return map_->value(v); }
  std::span<const double> set_valued_points() const override { return map_->set_valued_points(); }
  double branch_slope(double v) const override { return map_->branch_slope(v); }

 private:
  std::shared_ptr<const ScalarSetValuedMap> map_;
};

std::vector<std::shared_ptr<const ScalarSetValuedMap>> monotone_maps() {
  auto stribeck = std::make_shared<const StribeckFriction>(models::paper_rotor().friction());
  auto belt = std::make_shared<const DecreasingCoulombFriction>(1.0, 3.0);
  return {std::make_shared<const SignMap>(-1.0, 2.0),
          std::make_shared<const Saturation>(2.0, 1.0),
          std::make_shared<const DeadZone>(0.3, 2.0),
          std::make_shared<const IntervalNormalCone>(-1.0, 2.0),
          std::make_shared<const IntervalNormalCone>(0.0, kInfinity),
          std::make_shared<const LoopTransformedMap>(stribeck, -0.0209),
          std::make_shared<const LoopTransformedMap>(belt, -3.0)};
}

// The paper's form of law (18), with the exponentials as printed.
double stribeck_as_printed(const StribeckParameters& p, double v) {
  const double s = std::abs(v);
  const double level = p.static_level + p.T1 * (1.0 - 2.0 / (1.0 + std::exp(p.w1 * s))) +
                       p.T2 * (1.0 - 2.0 / (1.0 + std::exp(p.w2 * s)));
  return (v > 0 ? level : -level) + p.viscous * v;
}

}  // namespace

TEST_CASE("A resolvent returns v with w in v + gamma rho(v), and is non-expansive", "[set_valued][resolvent]") {
  for (const auto& map : monotone_maps()) {
    INFO(map->describe());
    for (double gamma : {0.01, 1.0, 10.0}) {
      double previous_w = 0.0, previous_v = 0.0;
      for (int i = 0; i <= 400; ++i) {
        const double w = -5.0 + 10.0 * i / 400.0;
        const double v = map->resolvent(gamma, w);
        const double lambda = (w - v) / gamma;
        INFO("gamma = " << gamma << ", w = " << w << ", v = " << v << ", lambda = " << lambda);
        REQUIRE(map->value(v).distance(lambda) <= 1e-10 * (1.0 + std::abs(lambda)));
        if (i > 0) {
          REQUIRE(v >= previous_v);
          REQUIRE(v - previous_v <= (w - previous_w) * (1.0 + 1e-12));
        }
        previous_w = w, previous_v = v;
      }
    }
  }
}

TEST_CASE("The generic resolvent agrees with the closed forms of piecewise-linear maps", "[set_valued][resolvent]") {
  const std::vector<std::shared_ptr<const ScalarSetValuedMap>> pwl = {
      std::make_shared<const SignMap>(-1.0, 2.0), std::make_shared<const Saturation>(2.0, 1.0),
      std::make_shared<const DeadZone>(0.3, 2.0)};
  for (const auto& map : pwl) {
    const GenericResolventOf generic(map);
    INFO(map->describe());
    for (double gamma : {0.1, 3.0})
      for (int i = 0; i <= 100; ++i) {
        const double w = -4.0 + 8.0 * i / 100.0;
        REQUIRE(generic.resolvent(gamma, w) == Approx(map->resolvent(gamma, w)).margin(1e-13));
      }
  }
}

TEST_CASE("A resolvent inside a vertical segment returns the set-valued point exactly", "[set_valued][resolvent]") {
  const StribeckFriction paper(models::paper_rotor().friction());
  const LoopTransformedMap transformed(std::make_shared<const StribeckFriction>(paper), -0.021);
  const double Ts = paper.parameters().static_level;
  for (double gamma : {1e-3, 0.5})
    for (double fraction : {-0.999, -0.3, 0.0, 0.7, 0.999}) {
      REQUIRE(transformed.resolvent(gamma, fraction * gamma * Ts) == 0.0);
      REQUIRE(transformed.region_name(transformed.region(transformed.resolvent(gamma, fraction * gamma * Ts))) == "stick");
    }
  REQUIRE(transformed.resolvent(0.5, 1.001 * 0.5 * Ts) > 0.0);
  REQUIRE(transformed.resolvent(0.5, -1.001 * 0.5 * Ts) < 0.0);
}

TEST_CASE("Stribeck friction evaluates law (18) with the parameters of Table I", "[set_valued][stribeck]") {
  const StribeckParameters p = models::paper_rotor().friction();
  const StribeckFriction law(p);
  REQUIRE(law.value(0.0).lower == -p.static_level);
  REQUIRE(law.value(0.0).upper == p.static_level);
  for (double v : {1e-6, 0.1, 1.0, 1.337, 3.0, 10.0, 40.0}) {
    REQUIRE(law.value(v).lower == Approx(stribeck_as_printed(p, v)).epsilon(1e-12));
    REQUIRE(law.value(-v).lower == Approx(-law.value(v).lower).epsilon(1e-14));
    // The analytic slope against a central difference of the value.
    const double dv = std::min(1e-6 * std::max(1.0, v), v / 2);  // stay on the branch
    const double difference = (law.value(v + dv).lower - law.value(v - dv).lower) / (2 * dv);
    REQUIRE(law.branch_slope(v) == Approx(difference).margin(1e-7));
  }
  // The branch joins the static interval: T(0+) = Ts (maximality of the graph).
  REQUIRE(law.value(1e-12).lower == Approx(p.static_level).epsilon(1e-9));
}

TEST_CASE("A law splits into its jump part and a continuous smooth part", "[set_valued][theta_split]") {
  const StribeckParameters p = models::paper_rotor().friction();
  const auto law = std::make_shared<const StribeckFriction>(p);
  const auto transformed = std::make_shared<const LoopTransformedMap>(law, -0.0209);
  for (const auto& rho : {std::shared_ptr<const ScalarSetValuedMap>(law), std::shared_ptr<const ScalarSetValuedMap>(transformed)}) {
    INFO(rho->describe());
    const ThetaSplitMap half(rho, 0.5), one(rho, 1.0);
    // sigma = Ts Sign(v): -Ts below 0, Ts above, the static interval at 0.
    REQUIRE(half.jump_part(-0.3).is_point());
    REQUIRE(half.jump_part(-0.3).lower == -p.static_level);
    REQUIRE(half.jump_part(2.0).lower == p.static_level);
    REQUIRE(half.jump_part(0.0).lower == -p.static_level);
    REQUIRE(half.jump_part(0.0).upper == p.static_level);
    // phi is continuous through the set-valued point (phi(0) = 0 for friction) and rho = sigma + phi.
    REQUIRE(half.smooth_part(0.0) == 0.0);
    REQUIRE(std::abs(half.smooth_part(1e-9)) < 1e-8);
    REQUIRE(std::abs(half.smooth_part(-1e-9)) < 1e-8);
    for (double v : {-5.0, -1.3, -0.01, 0.02, 0.7, 4.0}) {
      REQUIRE(half.jump_part(v).lower + half.smooth_part(v) == Approx(rho->value(v).lower).epsilon(1e-14));
      // What the step resolves: sigma + theta phi, whose slope is theta rho'.
      REQUIRE(half.value(v).lower == Approx(half.jump_part(v).lower + 0.5 * half.smooth_part(v)).epsilon(1e-14));
      REQUIRE(half.branch_slope(v) == 0.5 * rho->branch_slope(v));
      REQUIRE(one.value(v).lower == Approx(rho->value(v).lower).epsilon(1e-14));
    }
    REQUIRE(half.value(0.0).lower == -p.static_level);
    REQUIRE(half.value(0.0).upper == p.static_level);
    REQUIRE(half.region_name(half.region(0.0)) == "stick");
  }
  // The transformed law is monotone, so its split is too.
  REQUIRE(check_monotonicity(ThetaSplitMap(transformed, 0.5)).monotone);
}

TEST_CASE("The loop-transformed and split maps' resolvents agree with the generic one", "[set_valued][resolvent][theta_split]") {
  auto stribeck = std::make_shared<const StribeckFriction>(models::paper_rotor().friction());
  auto belt = std::make_shared<const DecreasingCoulombFriction>(1.0, 3.0);
  std::vector<std::shared_ptr<const ScalarSetValuedMap>> maps = {std::make_shared<const LoopTransformedMap>(stribeck, -0.0209),
                                                                 std::make_shared<const LoopTransformedMap>(belt, -3.0)};
  for (const double theta : {0.5, 0.75}) {
    maps.push_back(std::make_shared<const ThetaSplitMap>(maps[0], theta));
    maps.push_back(std::make_shared<const ThetaSplitMap>(maps[1], theta));
    maps.push_back(std::make_shared<const ThetaSplitMap>(std::make_shared<const SignMap>(-0.5, 2.0), theta));
    maps.push_back(std::make_shared<const ThetaSplitMap>(std::make_shared<const DeadZone>(0.3, 2.0), theta));
  }
  for (const auto& map : maps) {
    const GenericResolventOf generic(map);
    INFO(map->describe());
    for (double gamma : {1e-4, 0.01, 0.5, 3.0})
      for (double w = -6.0; w <= 6.0; w += 0.0731) {
        const double v = map->resolvent(gamma, w), reference = generic.resolvent(gamma, w);
        INFO("gamma " << gamma << ", w " << w);
        REQUIRE(std::abs(v - reference) <= 1e-12 * (1.0 + std::abs(reference)));
        REQUIRE(map->is_set_valued_at(v) == generic.is_set_valued_at(reference));
      }
  }
}

TEST_CASE("A relay's smooth part is zero and a single-valued map's jump part is", "[set_valued][theta_split]") {
  const ThetaSplitMap relay(std::make_shared<const SignMap>(-0.5, 2.0), 0.5);
  for (double v : {-3.0, -0.1, 0.0, 0.4, 8.0}) REQUIRE(relay.smooth_part(v) == 0.0);
  REQUIRE(relay.value(0.0).lower == -0.5);
  REQUIRE(relay.value(0.0).upper == 2.0);
  REQUIRE(relay.value(1.0).lower == 2.0);
  const ThetaSplitMap dead_zone(std::make_shared<const DeadZone>(1.0, 3.0), 0.5);
  for (double v : {-3.0, 0.5, 2.0}) {
    REQUIRE(dead_zone.jump_part(v).lower == 0.0);
    REQUIRE(dead_zone.smooth_part(v) == DeadZone(1.0, 3.0).value(v).lower);
  }
}

TEST_CASE("A normal cone has no finite jump part and is refused by the split", "[set_valued][theta_split][errors]") {
  const auto cone = std::make_shared<const IntervalNormalCone>(0.0, 1.0);
  REQUIRE_FALSE(ThetaSplitMap::splittable(*cone));
  REQUIRE_THROWS_WITH(ThetaSplitMap(cone, 0.5), Catch::Contains("unbounded set value"));
  REQUIRE_THROWS_WITH(ThetaSplitMap(std::make_shared<const SignMap>(), 1.5), Catch::Contains("theta must be in [0, 1]"));
}

TEST_CASE("The paper's friction law is not monotone and m = -0.02 does not make it so", "[set_valued][monotonicity]") {
  const auto law = std::make_shared<const StribeckFriction>(models::paper_rotor().friction());
  const MonotonicityReport report = check_monotonicity(*law);
  REQUIRE_FALSE(report.monotone);
  REQUIRE(report.message.find("slope") != std::string::npos);

  // Independent estimate: the smallest difference quotient of the value on a fine grid.
  double smallest = 0.0, where = 0.0;
  for (int i = 1; i < 200000; ++i) {
    const double v = 1e-4 * i, dv = 1e-5;
    const double quotient = (law->value(v + dv).lower - law->value(v).lower) / dv;
    if (quotient < smallest) smallest = quotient, where = v + dv / 2;
  }
  REQUIRE(report.most_negative_slope == Approx(smallest).epsilon(1e-5));
  REQUIRE(std::abs(std::abs(report.at) - where) < 1e-3);

  const MonotonicityReport with_paper_m = check_monotonicity(LoopTransformedMap(law, -0.02));
  REQUIRE_FALSE(with_paper_m.monotone);
  REQUIRE(with_paper_m.most_negative_slope == Approx(report.most_negative_slope + 0.02).epsilon(1e-6));

  REQUIRE(check_monotonicity(LoopTransformedMap(law, report.most_negative_slope - 1e-9)).monotone);
}

TEST_CASE("The belt friction law has slope -F_s delta at v -> 0", "[set_valued][monotonicity]") {
  for (double delta : {0.5, 3.0}) {
    const DecreasingCoulombFriction law(1.5, delta);
    const MonotonicityReport report = check_monotonicity(law);
    REQUIRE_FALSE(report.monotone);
    REQUIRE(report.most_negative_slope == Approx(-1.5 * delta).epsilon(1e-6));
    REQUIRE(std::abs(report.at) < 1e-6);
  }
  REQUIRE(check_monotonicity(SignMap()).monotone);
  REQUIRE(check_monotonicity(IntervalNormalCone(0.0, 1.0)).monotone);
  REQUIRE(check_monotonicity(DeadZone(0.2, 1.0)).monotone);
}

TEST_CASE("A set value that does not join its branches upwards is not monotone", "[set_valued][monotonicity]") {
  // rho(v) = -sign(v): the vertical segment runs the wrong way.
  const LoopTransformedMap reversed(std::make_shared<const SignMap>(-1.0, 1.0), 0.0);
  class NegativeSign final : public ScalarSetValuedMap {
   public:
    std::string describe() const override { return "-sign"; }
    Interval value(double v) const override { return v == 0 ? Interval{-1, 1} : Interval::point(v > 0 ? -1.0 : 1.0); }
    std::span<const double> set_valued_points() const override { return points_; }
    double branch_slope(double) const override { return 0.0; }

   private:
    std::array<double, 1> points_{0.0};
  };
  const MonotonicityReport report = check_monotonicity(NegativeSign{});
  REQUIRE_FALSE(report.monotone);
  REQUIRE(report.message.find("set-valued point") != std::string::npos);
  REQUIRE(check_monotonicity(reversed).monotone);
}

TEST_CASE("The loop transformation keeps the vector field and reports its m", "[set_valued][loop_transformation]") {
  Matrix A(2, 2), B(2, 1), G(2, 1), H(1, 2), D(1, 1);
  A << 0.3, 1.0, -2.0, -0.1;
  B << 0.5, 1.0;
  G << 0.2, 1.5;
  H << 0.4, 1.0;
  D << -0.7;
  const LureSystem system{.A = A, .B = B, .C = Matrix::Identity(2, 2), .G = G, .H = H, .D = D};
  const DiagonalMap map = DecreasingCoulombFriction(1.0, 3.0);
  const LoopTransformation lt = loop_transform(LureInclusion{system, map});
  REQUIRE(lt.monotone());
  REQUIRE(lt.m[0] <= lt.original[0].most_negative_slope);
  REQUIRE(lt.m[0] == Approx(-3.0).epsilon(1e-5));
  REQUIRE(lt.report().find("is monotone") != std::string::npos);
  for (double x0 : {-1.0, 0.3, 2.0})
    for (double u : {-0.5, 0.8}) {
      Vector x(2);
      x << x0, 0.5 - x0;
      const Vector uu = Vector::Constant(1, u);
      const double v = (H * x + D * uu)(0);
      const Vector original = A * x + B * uu - G * map.component(0).selection(v);
      const Vector transformed = lt.inclusion.system.A * x + lt.inclusion.system.B * uu - G * lt.inclusion.map.component(0).selection(v);
      REQUIRE((original - transformed).norm() < 1e-12);
    }

  LoopTransformOptions paper;
  paper.m = Vector::Constant(1, -0.02);
  const DiagonalMap stribeck = StribeckFriction(models::paper_rotor().friction());
  Matrix A3 = Matrix::Zero(3, 3), G3 = Matrix::Zero(3, 1), H3 = Matrix::Zero(1, 3);
  G3(2, 0) = 30.6748;
  H3(0, 2) = 1.0;
  const LureSystem rotorish{.A = A3, .B = Matrix::Zero(3, 0), .C = Matrix::Zero(0, 3), .G = G3, .H = H3};
  const LoopTransformation with_paper_m = loop_transform(LureInclusion{rotorish, stribeck}, paper);
  REQUIRE_FALSE(with_paper_m.monotone());
  REQUIRE(with_paper_m.inclusion.system.A(2, 2) == Approx(0.02 * 30.6748));
  REQUIRE(with_paper_m.report().find("NOT monotone") != std::string::npos);

  REQUIRE_THROWS_AS(loop_transform(LureInclusion{rotorish, DiagonalMap::product(SignMap(), SignMap())}), ModelError);
  paper.m = Vector::Constant(2, -0.02);
  REQUIRE_THROWS_AS(loop_transform(LureInclusion{rotorish, stribeck}, paper), ArgumentError);
}

TEST_CASE("A diagonal map numbers phases only while a 64-bit number counts them", "[set_valued][diagonal]") {
  // 3^40 < 2^64 < 3^41: 40 relays are numbered, 41 are refused (the number would wrap and name
  // another phase).
  const auto relays = [](int n) {
    std::vector<std::shared_ptr<const ScalarSetValuedMap>> c(static_cast<std::size_t>(n), std::make_shared<const SignMap>());
    return DiagonalMap(c);
  };
  Vector v = Vector::Constant(40, 1.0);  // every component slip+ (region 2)
  std::size_t expected = 0, stride = 1;
  for (int i = 0; i < 40; ++i, stride *= 3) expected += 2 * stride;
  CHECK(relays(40).phase(v) == expected);
  v = Vector::Constant(41, 1.0);
  CHECK_THROWS_WITH(relays(41).phase(v), Catch::Contains("more phases than a 64-bit number counts"));
}

TEST_CASE("A diagonal map names its phases and finds the phase of a point", "[set_valued][diagonal]") {
  const DiagonalMap map = DiagonalMap::product(SignMap(), Saturation(1.0, 1.0), IntervalNormalCone(0.0, 1.0));
  REQUIRE(map.dimension() == 3);
  REQUIRE(map.phase_count() == 3 * 1 * 5);
  const std::vector<std::string> names = map.phase_names();
  Vector v(3);
  v << 0.0, 0.3, 1.0;
  REQUIRE(names[map.phase(v)] == "stick,smooth,upper_contact");
  REQUIRE(map.is_stick_phase(map.phase(v)));
  v << 2.0, -7.0, 0.5;
  REQUIRE(names[map.phase(v)] == "slip+,smooth,free");
  REQUIRE_FALSE(map.is_stick_phase(map.phase(v)));

  Vector lambda(3);
  v << 0.0, 0.5, 0.0;
  map.selection(v, lambda);
  REQUIRE(lambda[0] == 0.0);
  REQUIRE(lambda[1] == 0.5);
  REQUIRE(map.distance(v, lambda) == 0.0);
  lambda[1] = 0.8;
  REQUIRE(map.distance(v, lambda) == Approx(0.3));
}

TEST_CASE("The sampled graph holds the vertical segments", "[set_valued][graph]") {
  const SignMap relay(-1.0, 2.0);
  const std::vector<GraphPoint> graph = relay.graph(-1.0, 1.0, 21);
  bool lower_end = false, upper_end = false;
  for (std::size_t i = 0; i < graph.size(); ++i) {
    if (i > 0) REQUIRE(graph[i].v >= graph[i - 1].v);
    if (graph[i].v == 0.0 && graph[i].rho == -1.0) lower_end = true;
    if (graph[i].v == 0.0 && graph[i].rho == 2.0) upper_end = true;
  }
  REQUIRE(lower_end);
  REQUIRE(upper_end);
  REQUIRE_THROWS_AS(relay.graph(1.0, -1.0, 10), ArgumentError);
}

TEST_CASE("Bad map parameters and resolvent arguments are refused by name", "[set_valued][errors]") {
  REQUIRE_THROWS_WITH(SignMap(1.0, -1.0), Catch::Contains("lower < upper"));
  REQUIRE_THROWS_AS(SignMap(std::nan(""), 1.0), ModelError);
  REQUIRE_THROWS_WITH(Saturation(-1.0, 1.0), Catch::Contains("gain"));
  REQUIRE_THROWS_WITH(DeadZone(-0.1, 1.0), Catch::Contains("half_width"));
  REQUIRE_THROWS_AS(IntervalNormalCone(1.0, 0.0), ModelError);
  StribeckParameters p = models::paper_rotor().friction();
  p.T2 = std::nan("");
  REQUIRE_THROWS_WITH(StribeckFriction(p), Catch::Contains("T2"));
  REQUIRE_THROWS_AS(DecreasingCoulombFriction(0.0, 1.0), ModelError);
  const StribeckFriction law(models::paper_rotor().friction());
  REQUIRE_THROWS_WITH(law.resolvent(0.0, 1.0), Catch::Contains("gamma"));
  REQUIRE_THROWS_WITH(law.resolvent(1.0, std::nan("")), Catch::Contains("not finite"));
  REQUIRE_THROWS_AS(SignMap().resolvent(-1.0, 0.0), ArgumentError);
  REQUIRE_THROWS_AS(DiagonalMap(std::vector<std::shared_ptr<const ScalarSetValuedMap>>{}), ModelError);
  REQUIRE_THROWS_AS(check_monotonicity(SignMap(), MonotonicityScan{.v_min = 1.0, .v_max = -1.0}), ArgumentError);
}

TEST_CASE("The resolvent derivative matches difference quotients away from kinks", "[set_valued][resolvent]") {
  for (const auto& map : monotone_maps()) {
    INFO(map->describe());
    int compared = 0;
    for (double gamma : {0.05, 2.0})
      for (int i = 0; i <= 60; ++i) {
        const double w = -3.0 + 6.0 * i / 60.0 + 0.0123;  // off the grid of kinks
        const double dw = 1e-7;
        const double a = map->resolvent(gamma, w - dw), b = map->resolvent(gamma, w + dw);
        const double quotient = (b - a) / (2 * dw);
        // Across a kink the quotient mixes both sides; the derivative is one of them.
        const bool smooth_here = map->region(a) == map->region(b);
        if (!smooth_here) continue;
        ++compared;
        INFO("gamma = " << gamma << ", w = " << w);
        REQUIRE(map->resolvent_derivative(gamma, w) == Approx(quotient).margin(1e-5));
      }
    // A map has a few kinks in [-3, 3]: a pair of points (w - dw, w + dw) straddles one at most
    // once per kink and gamma, so nearly all of the 122 points are compared.
    INFO(compared << " of 122 points compared");
    CHECK(compared >= 110);
  }
}

TEST_CASE("maps: a diagonal map names its events, and reads the contact back from a label", "[set_valued][labels]") {
  const DiagonalMap one{SignMap(-1.0, 1.0)};
  CHECK(one.event_label(0, 2, 1) == "slip+->stick");
  CHECK(one.component_of_event_label("slip+->stick") == 0);
  CHECK(one.component_of_event_label("enter_mode2") == -1);

  // Twelve contacts: labels carry the contact's index, also past one digit.
  std::vector<std::shared_ptr<const ScalarSetValuedMap>> components;
  for (int i = 0; i < 12; ++i) components.push_back(std::make_shared<SignMap>(-1.0, 1.0));
  const DiagonalMap chain(components);
  CHECK(chain.event_label(11, 1, 0) == "c11:stick->slip-");
  for (int i = 0; i < 12; ++i) CHECK(chain.component_of_event_label(chain.event_label(i, 0, 1)) == i);
  for (const char* foreign : {"c12:stick->slip-", "c:stick->slip-", "c1", "x1:stick->slip-", "", "c99999999999:stick"})
    CHECK(chain.component_of_event_label(foreign) == -1);
}

namespace {

// Forwards everything (the resolvent too, through the base class's Newton) and counts the law's
// evaluations on a branch.
class CountingMap final : public ScalarSetValuedMap {
 public:
  explicit CountingMap(std::shared_ptr<const ScalarSetValuedMap> map) : map_(std::move(map)) {}
  std::string describe() const override { return "counting(" + map_->describe() + ")"; }
  Interval value(double v) const override {
    if (!map_->is_set_valued_at(v)) ++evaluations;
    return map_->value(v);
  }
  std::span<const double> set_valued_points() const override { return map_->set_valued_points(); }
  double branch_slope(double v) const override { return map_->branch_slope(v); }
  BranchValue branch_value_and_slope(double v) const override {
    ++evaluations;
    return map_->branch_value_and_slope(v);
  }
  mutable int evaluations = 0;

 private:
  std::shared_ptr<const ScalarSetValuedMap> map_;
};

}  // namespace

TEST_CASE("branch_value_and_slope is value() exactly and branch_slope() to rounding", "[set_valued][resolvent]") {
  auto stribeck = std::make_shared<const StribeckFriction>(models::paper_rotor().friction());
  std::vector<std::shared_ptr<const ScalarSetValuedMap>> maps = monotone_maps();
  maps.push_back(stribeck);
  maps.push_back(std::make_shared<const ThetaSplitMap>(std::make_shared<const LoopTransformedMap>(stribeck, -0.0209), 0.5));
  for (const auto& map : maps) {
    INFO(map->describe());
    for (double v = -7.3; v <= 7.3; v += 0.0137) {
      if (map->is_set_valued_at(v) || map->value(v).is_empty()) continue;
      const BranchValue both = map->branch_value_and_slope(v);
      REQUIRE(both.value == map->value(v).lower);
      REQUIRE(both.slope == Approx(map->branch_slope(v)).epsilon(1e-14).margin(1e-15));
    }
  }
}

TEST_CASE("The generic resolvent evaluates the law once per Newton iterate, three times at a time step's gamma",
          "[set_valued][resolvent]") {
  // The rotor's loop-transformed Stribeck law at M = h H W G for h = 1e-4 (about 3e-3) and a
  // larger gamma; w on either branch. Three evaluations: the Newton step from w, then two iterates
  // (the second confirms convergence to the last bits).
  const CountingMap law(std::make_shared<const LoopTransformedMap>(std::make_shared<const StribeckFriction>(
                                                                        models::paper_rotor().friction()),
                                                                    -0.0208624));
  const GenericResolventOf reference(std::make_shared<const LoopTransformedMap>(
      std::make_shared<const StribeckFriction>(models::paper_rotor().friction()), -0.0208624));
  for (double gamma : {3.07e-3, 3.07e-2}) {
    for (double w : {-5.0, -1.3, -0.01, 0.02, 0.7, 1.34, 4.5}) {
      law.evaluations = 0;
      const double v = law.resolvent(gamma, w);
      INFO("gamma = " << gamma << ", w = " << w << ": " << law.evaluations << " evaluations");
      REQUIRE(law.evaluations <= (gamma < 1e-2 ? 3 : 4));
      REQUIRE(v + gamma * law.value(v).lower == Approx(w).epsilon(1e-15));
      REQUIRE(v == Approx(reference.resolvent(gamma, w)).epsilon(4e-16));
    }
  }
}

TEST_CASE("resolvent_point is the resolvent with rho there: value() on a point, to rounding on a branch", "[set_valued][resolvent]") {
  // The Moreau substitution checks its multiplier against this value instead of evaluating the law again.
  auto stribeck = std::make_shared<const StribeckFriction>(models::paper_rotor().friction());
  std::vector<std::shared_ptr<const ScalarSetValuedMap>> maps = monotone_maps();
  maps.push_back(std::make_shared<const GenericResolventOf>(std::make_shared<const LoopTransformedMap>(stribeck, -0.0209)));
  maps.push_back(std::make_shared<const ThetaSplitMap>(std::make_shared<const LoopTransformedMap>(stribeck, -0.0209), 0.5));
  maps.push_back(std::make_shared<const ThetaSplitMap>(std::make_shared<const SignMap>(-1.0, 2.0), 0.5));
  for (const auto& map : maps) {
    for (double gamma : {3.07e-3, 0.5}) {
      for (double w = -6.1; w <= 6.1; w += 0.0173) {
        INFO(map->describe() << ", gamma = " << gamma << ", w = " << w);
        const ResolventPoint point = map->resolvent_point(gamma, w);
        REQUIRE(point.v == map->resolvent(gamma, w));
        const Interval expected = map->value(point.v);
        if (map->is_set_valued_at(point.v)) {
          REQUIRE(point.value.lower == expected.lower);
          REQUIRE(point.value.upper == expected.upper);
        } else {  // a Newton root: the law carried over the last step, value() to rounding
          REQUIRE(point.value.lower == Approx(expected.lower).epsilon(1e-15).margin(1e-16));
          REQUIRE(point.value.upper == Approx(expected.upper).epsilon(1e-15).margin(1e-16));
        }
        REQUIRE(point.value.contains((w - point.v) / gamma, 1e-12 * (1.0 + std::abs(w) / gamma)));
      }
    }
  }
}
