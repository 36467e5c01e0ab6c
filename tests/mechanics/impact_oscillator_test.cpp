// The impact oscillator: its period-one orbit in closed form (impact_oscillator_period_one_orbits)
// checked against the defining equations, and Moreau–Jean reaching it from rest at first order.
#include <catch2/catch.hpp>

#include <cmath>

#include "hysim/models/mechanical_model.hpp"
#include "hysim/solvers/moreau_jean.hpp"

using namespace hysim;

namespace {

// The stable branch, by value (the vector may be a temporary).
models::ImpactOscillatorOrbit stable_orbit(const std::vector<models::ImpactOscillatorOrbit>& orbits) {
  for (const auto& o : orbits)
    if (o.stable) return o;
  FAIL("no stable period-one orbit");
  return {};
}

}  // namespace

TEST_CASE("impact oscillator: the closed-form orbit satisfies its defining equations", "[impact_oscillator]") {
  for (double omega : {2.5, 1.5}) {
    const models::ImpactOscillatorParameters p{.omega = omega, .r = 0.8, .sigma = 0.0};
    const auto orbits = models::impact_oscillator_period_one_orbits(p);
    REQUIRE(orbits.size() == 2);  // the two roots +-V; only +V is physical for sigma = 0
    const models::ImpactOscillatorOrbit o = stable_orbit(orbits);
    CHECK(o.admissible);
    CHECK(o.V > 0.0);
    // The flight from the impact, x(s) = C cos s + D sin s + a cos(omega (t* + s)) with x(0) = 0,
    // x'(0) = -r V, returns after one period to x = 0 with velocity V: evaluated here directly.
    const double a = 1.0 / (1.0 - omega * omega), T = 2.0 * M_PI / omega, phi = omega * o.phase;
    const double C = -a * std::cos(phi), D = -p.r * o.V + a * omega * std::sin(phi);
    const double x_T = C * std::cos(T) + D * std::sin(T) + a * std::cos(phi + omega * T);
    const double v_T = -C * std::sin(T) + D * std::cos(T) - a * omega * std::sin(phi + omega * T);
    INFO("omega = " << omega << ": t* = " << o.phase << ", V = " << o.V);
    CHECK(std::abs(x_T) < 1e-14);
    CHECK(std::abs(v_T - o.V) < 1e-14);
    // Flight below the stop all period: sampled here independently of the admissibility search.
    double highest = -INFINITY;
    for (int k = 1; k < 4000; ++k) {
      const double s = T * k / 4000.0;
      highest = std::max(highest, C * std::cos(s) + D * std::sin(s) + a * std::cos(phi + omega * s));
    }
    CHECK(highest < 0.0);
    CHECK(o.det == Approx(p.r * p.r));
    CHECK(std::hypot(o.mult_re[0], o.mult_im[0]) < 1.0);
  }
  // The values the derivation's table gives (docs/impact_oscillator_orbit.md, checked there at 30 digits).
  CHECK(stable_orbit(models::impact_oscillator_period_one_orbits({.omega = 2.5, .r = 0.8})).V == Approx(0.645352178414).epsilon(1e-11));
  CHECK(stable_orbit(models::impact_oscillator_period_one_orbits({.omega = 1.5, .r = 0.8})).phase ==
        Approx(0.0850686357299).epsilon(1e-11));
  CHECK(models::impact_oscillator_period_one_orbits({.omega = 0.5, .r = 0.8}).empty());  // omega = 1/n: V = 0 only
}

TEST_CASE("impact oscillator: Moreau-Jean from rest on the stop reaches the orbit, at first order in h", "[impact_oscillator][moreau_jean]") {
  for (double omega : {2.5, 1.5}) {
    const models::ImpactOscillatorParameters p{.omega = omega, .r = 0.8, .sigma = 0.0};
    const models::ImpactOscillatorOrbit orbit = stable_orbit(models::impact_oscillator_period_one_orbits(p));
    const double T = 2.0 * M_PI / omega;
    for (double h : {4e-4, 2e-4}) {
      const models::MechanicalModel m = models::impact_oscillator(p);
      MoreauJeanState s = make_moreau_jean_state(m.system, m.q0, m.v0, 0.0, m.input, m.input_time_scale);
      MoreauJeanOptions options;
      options.h = h;
      options.t_end = 60 * T;  // the transient decays as 0.8 per period: 2e-6 after 60, below the O(h) errors checked
      options.record_every = 0;
      HybridArc arc;
      const MoreauJeanSummary summary = simulate_moreau_jean(m.system, s, options, arc);
      REQUIRE(summary.ok());
      INFO("omega = " << omega << ", h = " << h);
      // Held on the stop from t = 0 until the force cos(omega t) turns away from it at pi / (2 omega).
      REQUIRE(arc.events().size() >= 2);
      CHECK(arc.event_label(0) == "free->contact");
      CHECK(arc.event_label(1) == "contact->free");
      CHECK(std::abs(arc.event_time(1) - M_PI / (2.0 * omega)) <= 2.0 * h);
      // One impact per period at the end, at the orbit's phase and velocity to O(h): an impact is
      // reported at the end of its step (up to 3 h / 2 late) with the velocity the step began with.
      std::vector<std::size_t> impacts;
      for (std::size_t i = 0; i < arc.events().size(); ++i)
        if (arc.event_label(i) == "impact") impacts.push_back(i);
      REQUIRE(impacts.size() >= 10);
      for (std::size_t k = impacts.size() - 5; k < impacts.size(); ++k) {
        const std::size_t e = impacts[k];
        CHECK(arc.event_time(e) - arc.event_time(impacts[k - 1]) == Approx(T).margin(2.0 * h));
        const double phase_error = std::fmod(arc.event_time(e), T) - orbit.phase;
        const double velocity_error = arc.state_before(e)[1] - orbit.V;
        CHECK(std::abs(phase_error) <= 2.0 * h);
        CHECK(std::abs(velocity_error) <= 3.0 * h);
      }
    }
  }
}
