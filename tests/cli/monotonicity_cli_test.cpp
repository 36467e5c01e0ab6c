// `hysim monotonicity doris2008|belt [--m M] [--json]`: the most negative slope of a friction law
// and whether the loop transformation rho(v) - m v is monotone, against the laws' closed forms.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "hysim/models/paper_rotor.hpp"
#include "run_hysim.hpp"

using nlohmann::json;
using namespace hysim::test;

namespace {

// Law (18) with Table I, written out here from the paper: for v > 0
//   T(v)   = Ts + T1 tanh(w1 v / 2) + T2 tanh(w2 v / 2) + b v,
//   T'(v)  = T1 w1/2 s1 + T2 w2/2 s2 + b,                  s_i = sech^2(w_i v / 2),
//   T''(v) = -T1 w1^2/2 s1 t1 - T2 w2^2/2 s2 t2,          t_i = tanh(w_i v / 2),
//   T'''(v) = -T1 w1^3/4 s1 (1 - 3 t1^2) - T2 w2^3/4 s2 (1 - 3 t2^2),
// and T' is even, so the steepest descent is at +-v* with T''(v*) = 0.
struct Law18 {
  double T1, w1, T2, w2, b;
  static double sech2(double x) { return 1.0 / (std::cosh(x) * std::cosh(x)); }
  double d1(double v) const { return 0.5 * T1 * w1 * sech2(0.5 * w1 * v) + 0.5 * T2 * w2 * sech2(0.5 * w2 * v) + b; }
  double d2(double v) const {
    const double t1 = std::tanh(0.5 * w1 * v), t2 = std::tanh(0.5 * w2 * v);
    return -0.5 * T1 * w1 * w1 * sech2(0.5 * w1 * v) * t1 - 0.5 * T2 * w2 * w2 * sech2(0.5 * w2 * v) * t2;
  }
  double d3(double v) const {
    const double t1 = std::tanh(0.5 * w1 * v), t2 = std::tanh(0.5 * w2 * v);
    return -0.25 * T1 * w1 * w1 * w1 * sech2(0.5 * w1 * v) * (1 - 3 * t1 * t1) -
           0.25 * T2 * w2 * w2 * w2 * sech2(0.5 * w2 * v) * (1 - 3 * t2 * t2);
  }
  // The size of the terms T' adds: its rounding is a few ulps of this.
  double d1_scale(double v) const {
    return std::abs(0.5 * T1 * w1 * sech2(0.5 * w1 * v)) + std::abs(0.5 * T2 * w2 * sech2(0.5 * w2 * v)) + std::abs(b);
  }
};

Law18 law18() {
  const hysim::models::RotorParameters p = hysim::models::paper_rotor().parameters;
  return {p.T_1, p.w_1, p.T_2, p.w_2, p.b_l};
}

// v* by Newton on T'' from the README's 1.337 (T''' > 0 there: a minimum of T').
double steepest_point(const Law18& law) {
  double v = 1.337;
  for (int i = 0; i < 50; ++i) v -= law.d2(v) / law.d3(v);
  REQUIRE(std::abs(law.d2(v)) <= 1e-15);
  REQUIRE(law.d3(v) > 0.0);
  return v;
}

}  // namespace

TEST_CASE("cli: monotonicity doris2008: the steepest descent of law (18) against its closed form, with and without --m",
          "[cli][monotonicity]") {
  const Law18 law = law18();
  const double v_star = steepest_point(law);
  const double slope_star = law.d1(v_star);
  // How well a search on values of T' can place and value its minimum: T' is evaluated to within a
  // few (8) ulps of the size of its terms, e_f; two points whose T' differ by less than 2 e_f may be
  // ranked either way, and near v* T' - T'(v*) = T'''(v*) dv^2 / 2, so the point found is within
  // dv = sqrt(4 e_f / T'''(v*)) of v*, and its slope within 2 e_f of the minimum.
  const double e_f = 8.0 * eps * law.d1_scale(v_star);
  const double dv = std::sqrt(4.0 * e_f / law.d3(v_star));
  INFO("v* = " << v_star << ", T'(v*) = " << slope_star << ", dv = " << dv);

  const json j = run_json({"monotonicity", "doris2008"});
  CHECK_FALSE(j.at("monotone").get<bool>());
  const double slope = j.at("most_negative_slope").get<double>(), at = j.at("at").get<double>();
  CHECK(slope >= slope_star - e_f);
  CHECK(slope <= slope_star + 2.0 * e_f);
  CHECK(std::abs(std::abs(at) - v_star) <= dv);
  // README: -0.02086 at |v| = 1.337 rad/s (the digits shown).
  CHECK(std::abs(slope - -0.02086) <= 0.000005);
  CHECK(std::abs(std::abs(at) - 1.337) <= 0.0005);
  // The default m: just below the slope (by 1e-6 of max(1, |slope|)), so rho - m v is monotone
  // and its steepest slope is slope - m = 1e-6 at the same point.
  CHECK(j.at("m").get<double>() == slope - 1e-6);
  CHECK(j.at("transformed_monotone").get<bool>());
  // (Both searches are off by at most e_f below and 2 e_f above; the difference of two slopes.)
  CHECK(std::abs(j.at("transformed_most_negative_slope").get<double>() - 1e-6) <= 3.0 * e_f + 4 * eps * std::abs(slope));

  // --m: the paper's -0.02 leaves it non-monotone (slope - m = -0.00086 < 0); -0.021 (steeper than
  // the law) makes it monotone with slope - m = 1.39e-4; the closed form gives both.
  for (const double m : {-0.02, -0.021, -0.0208}) {
    INFO("--m " << m);
    const json t = run_json({"monotonicity", "doris2008", "--m", m == -0.02 ? "-0.02" : m == -0.021 ? "-0.021" : "-0.0208"});
    CHECK(t.at("m").get<double>() == m);
    CHECK(t.at("most_negative_slope").get<double>() == slope);  // the law's, whatever m
    CHECK(t.at("transformed_monotone").get<bool>() == (slope_star - m >= -1e-9));
    CHECK(std::abs(t.at("transformed_most_negative_slope").get<double>() - (slope_star - m)) <= 2.0 * e_f + 4 * eps * std::abs(m));
  }

  // The text output states the same numbers (9 significant digits: within 5e-9 of their size):
  // "<law> is not monotone: most negative slope S at v = V" and "with m = M: ... is monotone on
  // [-100, 100]: smallest slope S' at v = V".
  const Run text = run_hysim({"monotonicity", "doris2008"});
  REQUIRE(text.exit_code == 0);
  INFO(text.out);
  const auto after = [](const std::string& in, const std::string& marker) {
    const std::size_t p = in.find(marker);
    REQUIRE(p != std::string::npos);
    return in.substr(p + marker.size());
  };
  const std::string original = after(text.out, "is not monotone: most negative slope ");
  CHECK(std::abs(std::stod(original) - slope) <= 5e-9 * std::abs(slope));
  CHECK(std::abs(std::stod(after(original, " at v = ")) - at) <= 5e-9 * std::abs(at));
  const std::string transformed = after(text.out, "with m = ");
  CHECK(std::abs(std::stod(transformed) - j.at("m").get<double>()) <= 5e-9 * std::abs(slope));
  const std::string smallest = after(transformed, "is monotone on [-100, 100]: smallest slope ");
  CHECK(std::abs(std::stod(smallest) - j.at("transformed_most_negative_slope").get<double>()) <= 5e-9 * 1e-6);
  // T' is even: the transformed law's steepest point is +-v* too, found within dv by its own search.
  CHECK(std::abs(std::abs(std::stod(after(smallest, " at v = "))) - v_star) <= 5e-9 * v_star + dv);
}

TEST_CASE("cli: monotonicity belt: F_s sign(v)/(1 + delta |v|) falls steepest next to v = 0, slope -F_s delta", "[cli][monotonicity]") {
  // F_s = 1, delta = 3: F'(v) = -F_s delta / (1 + delta |v|)^2 on both branches, whose infimum -3
  // is approached as v -> 0 and not attained. The scan's samples crowd towards the set-valued
  // point down to 1e-12 of the branch [0, 100] (1e-10): the slope found is the closed form there.
  const double Fs = 1.0, delta = 3.0;
  const json j = run_json({"monotonicity", "belt"});
  CHECK_FALSE(j.at("monotone").get<bool>());
  const double slope = j.at("most_negative_slope").get<double>(), at = j.at("at").get<double>();
  CHECK(std::abs(at) <= 1e-10 * (1 + 4 * eps));
  CHECK(at != 0.0);
  const double closed_form = -Fs * delta / ((1 + delta * std::abs(at)) * (1 + delta * std::abs(at)));
  CHECK(std::abs(slope - closed_form) <= 8 * eps * Fs * delta);
  CHECK(slope >= -Fs * delta);
  CHECK(slope <= -Fs * delta * (1 - 2 * delta * 1e-10));  // within 2 delta 1e-10 of the infimum
  // The default m lies 1e-6 |slope| below it: monotone, with slope - m = 3e-6 at the same point.
  CHECK(j.at("m").get<double>() == slope - 1e-6 * std::abs(slope));
  CHECK(j.at("transformed_monotone").get<bool>());
  CHECK(std::abs(j.at("transformed_most_negative_slope").get<double>() - 1e-6 * std::abs(slope)) <= 16 * eps * Fs * delta);
  // --m -2.9: F' + 2.9 < 0 for |v| < (sqrt(3 / 2.9) - 1) / 3: not monotone; its most negative slope
  // is the same point's, -0.1 to the digits above.
  const json t = run_json({"monotonicity", "belt", "--m", "-2.9"});
  CHECK_FALSE(t.at("transformed_monotone").get<bool>());
  CHECK(std::abs(t.at("transformed_most_negative_slope").get<double>() - (closed_form + 2.9)) <= 16 * eps * Fs * delta);
}
