// The diode bridge (models/complementarity_model.hpp) stepped by complementarity_stepping.hpp
// against the parallel RLC in closed form: an ideal full-wave bridge feeding R makes the tank
// see R in both half-waves, so v(t) = e^{-a t} (v0 cos(wd t) + (v'(0) + a v0) / wd sin(wd t)),
// a = 1 / (2 R C), wd^2 = 1 / (L C) - a^2, derived by hand, not by the code under test.
#include <catch2/catch.hpp>

#include <cmath>

#include "hysim/models/complementarity_model.hpp"
#include "hysim/solvers/complementarity_stepping.hpp"

using namespace hysim;

namespace {

struct ClosedForm {
  double a, wd, v0, dv0;
  explicit ClosedForm(const models::DiodeBridgeParameters& p)
      : a(1.0 / (2.0 * p.R * p.C)), wd(std::sqrt(1.0 / (p.L * p.C) - a * a)), v0(p.v0), dv0(-p.i0 / p.C - p.v0 / (p.R * p.C)) {}
  double v(double t) const { return std::exp(-a * t) * (v0 * std::cos(wd * t) + (dv0 + a * v0) / wd * std::sin(wd * t)); }
};

struct Run {
  HybridArc arc;
  ComplementaritySummary summary;
  double max_error = 0.0;  // max |v - v_exact| over the samples
};

Run run(const models::DiodeBridgeParameters& p, double h, double t_end) {
  const models::ComplementarityModel m = models::diode_bridge(p);
  ComplementarityStepOptions options;
  options.h = h;
  options.t_end = t_end;
  ComplementarityState state = make_complementarity_state(m.system, m.x0);
  Run r;
  r.summary = simulate_complementarity(m.system, state, options, r.arc);
  const ClosedForm exact(p);
  for (std::size_t i = 0; i < r.arc.size(); ++i) r.max_error = std::max(r.max_error, std::abs(r.arc.state(i)[0] - exact.v(r.arc.time(i))));
  return r;
}

}  // namespace

TEST_CASE("Diode bridge: the voltage follows the parallel RLC in closed form, to second order", "[complementarity][diode_bridge]") {
  const models::DiodeBridgeParameters p;  // L = 10 mH, C = 1 uF, R = 1 kOhm, v0 = 10 V
  const double period = 2.0 * M_PI * std::sqrt(p.L * p.C);
  const double t_end = 5.0 * period;
  const Run coarse = run(p, period / 200.0, t_end);
  const Run fine = run(p, period / 400.0, t_end);
  const Run finer = run(p, period / 800.0, t_end);
  REQUIRE(coarse.summary.ok());
  REQUIRE(fine.summary.ok());
  REQUIRE(finer.summary.ok());
  INFO("max |v - v_exact|: " << coarse.max_error << ", " << fine.max_error << ", " << finer.max_error << " V");
  // The resistor's current is theta-weighted whichever diodes conduct (the multipliers carry
  // only the difference), so the scheme is the trapezoidal rule on the RLC: second order.
  CHECK(fine.max_error < coarse.max_error / 3.5);
  CHECK(finer.max_error < fine.max_error / 3.5);
  CHECK(finer.max_error < 2e-3 * p.v0);
  CHECK(coarse.summary.step_matrix_monotone);
}

TEST_CASE("Diode bridge: D1 and D4 conduct while v > 0, D2 and D3 while v < 0, switching at each zero of v", "[complementarity][diode_bridge]") {
  const models::DiodeBridgeParameters p;
  const double period = 2.0 * M_PI * std::sqrt(p.L * p.C);
  const double h = period / 1000.0;
  const Run r = run(p, h, 4.0 * period);
  REQUIRE(r.summary.ok());
  const ClosedForm exact(p);
  // The zeros of the closed form: v = 0 where tan(wd t) = -v0 wd / (dv0 + a v0), one per half-period.
  int zeros = 0;
  for (double t = 0.0; t + h <= 4.0 * period; t += h)
    if ((exact.v(t) > 0.0) != (exact.v(t + h) > 0.0)) ++zeros;
  REQUIRE(zeros == 8);
  // Each zero is a switch of all four diodes, in one step: one event.
  CHECK(r.summary.switches == 4 * zeros);
  REQUIRE(r.arc.events().size() == static_cast<std::size_t>(zeros));
  CHECK(r.arc.event_label(0) == "D1:on->off,D2:off->on,D3:off->on,D4:on->off");
  CHECK(r.arc.event_label(1) == "D1:off->on,D2:on->off,D3:on->off,D4:off->on");
  for (std::size_t i = 0; i < r.arc.size(); ++i) {
    const double v = r.arc.state(i)[0];
    if (std::abs(v) < 1e-2 * p.v0) continue;  // within a step of a switch
    INFO("t = " << r.arc.time(i) << ", v = " << v);
    CHECK(r.arc.mode_name(i) == (v > 0.0 ? "D1+D4" : "D2+D3"));
  }
  // Each event at the step where the closed form changes sign, within one step.
  for (std::size_t e = 0; e < r.arc.events().size(); ++e) {
    const double t = r.arc.event_time(e);
    CHECK((exact.v(t - 2.0 * h) > 0.0) != (exact.v(t + h) > 0.0));
  }
}

TEST_CASE("Diode bridge: a step longer than the tank's period is run but said not to resolve it", "[complementarity][diode_bridge]") {
  const models::DiodeBridgeParameters p;
  const double period = 2.0 * M_PI * std::sqrt(p.L * p.C);
  const Run resolved = run(p, period / 100.0, period);
  CHECK(resolved.summary.warning.empty());
  const Run coarse = run(p, 1.6 * period, 10.0 * period);
  REQUIRE(coarse.summary.ok());
  CHECK_THAT(coarse.summary.warning, Catch::Contains("does not resolve") || Catch::Contains("do not resolve"));
  CHECK(coarse.summary.fastest_rate == Approx(1.0 / std::sqrt(p.L * p.C)).epsilon(1e-12));
}
