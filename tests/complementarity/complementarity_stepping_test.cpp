// Complementarity time-stepping (complementarity_stepping.hpp) on the half-wave rectifier against
// its solution assembled here from the closed form of each phase, and the refusals: bad systems,
// states and options, a step whose LCP has no solution, and the allocation statement.
#include <catch2/catch.hpp>

#include <cmath>

#include "../support/allocation_counter.hpp"
#include "hysim/core/errors.hpp"
#include "hysim/models/complementarity_model.hpp"
#include "hysim/solvers/complementarity_stepping.hpp"

using namespace hysim;

namespace {

// The rectifier's output voltage by phases, each solved in closed form: off, v' = -v / (R C);
// on, v' = -k v + c sin(w t) with k = (1 / Rs + 1 / R) / C, c = V / (Rs C), whose solution is
// v_p(t) + (v(t_s) - v_p(t_s)) e^{-k (t - t_s)}, v_p = c (k sin(w t) - w cos(w t)) / (w^2 + k^2).
// The diode switches on where u rises through v and off where its current (u - v) / Rs falls
// through 0: both where u - v changes sign, located by bisection on the closed form.
class RectifierByPhases {
 public:
  explicit RectifierByPhases(const models::HalfWaveRectifierParameters& p)
      : V(p.amplitude), w(2.0 * M_PI * p.frequency), tau(p.R * p.C), k((1.0 / p.Rs + 1.0 / p.R) / p.C), c(p.amplitude / (p.Rs * p.C)),
        t_s(0.0), v_s(p.v0), on(false) {}

  // v at increasing times t.
  double v(double t) {
    for (;;) {
      // The next sign change of u - v in the current phase, by scanning on from where the last
      // call stopped (no change before scanned) and bisection.
      const double dt = 1e-5 / (w / (2.0 * M_PI));
      double a = std::max(t_s, scanned);
      bool switched = false;
      while (a < t) {
        const double b = std::min(a + dt, t);
        if (sign_change(a, b)) {
          double lo = a, hi = b;
          for (int i = 0; i < 100; ++i) {
            const double mid = 0.5 * (lo + hi);
            (sign_change(lo, mid) ? hi : lo) = mid;
          }
          v_s = phase(hi);
          t_s = hi;
          on = !on;
          switched = true;
          break;
        }
        a = b;
      }
      if (!switched) {
        scanned = t;
        return phase(t);
      }
    }
  }

 private:
  double u(double t) const { return V * std::sin(w * t); }
  double particular(double t) const { return c * (k * std::sin(w * t) - w * std::cos(w * t)) / (w * w + k * k); }
  double phase(double t) const {
    return on ? particular(t) + (v_s - particular(t_s)) * std::exp(-k * (t - t_s)) : v_s * std::exp(-(t - t_s) / tau);
  }
  // Whether the current phase ends in (a, b]: off ends where u - v becomes positive, on where it
  // becomes negative (just after the phase starts u - v is 0 moving the right way).
  bool sign_change(double a, double b) const {
    const double gap = u(b) - phase(b);
    (void)a;
    return on ? gap < 0.0 && b > t_s + 1e-12 : gap > 0.0 && b > t_s + 1e-12;
  }

  double V, w, tau, k, c;
  double t_s, v_s;
  bool on;
  double scanned = 0.0;
};

double max_error(const models::HalfWaveRectifierParameters& p, double h, ComplementaritySummary* summary = nullptr) {
  const models::ComplementarityModel m = models::half_wave_rectifier(p);
  ComplementarityStepOptions options;
  options.h = h;
  options.t_end = m.t_end;
  ComplementarityState state = make_complementarity_state(m.system, m.x0, 0.0, m.input, m.input_time_scale);
  HybridArc arc;
  const ComplementaritySummary s = simulate_complementarity(m.system, state, options, arc);
  if (summary) *summary = s;
  RectifierByPhases exact(p);
  double e = 0.0;
  for (std::size_t i = 0; i < arc.size(); ++i) e = std::max(e, std::abs(arc.state(i)[0] - exact.v(arc.time(i))));
  return e;
}

}  // namespace

TEST_CASE("Half-wave rectifier: the output voltage converges to the solution by phases, first order", "[complementarity][rectifier]") {
  const models::HalfWaveRectifierParameters p;  // 10 V, 50 Hz, Rs = 10 Ohm, R = 1 kOhm, C = 100 uF
  const double period = 1.0 / p.frequency;
  ComplementaritySummary summary;
  const double coarse = max_error(p, period / 500.0, &summary);
  const double fine = max_error(p, period / 2000.0);
  INFO("max |v - v_exact|: " << coarse << " V at h = T/500, " << fine << " V at h = T/2000");
  REQUIRE(summary.ok());
  // One switch on and one off per period once charged (10 periods; the first conduction starts at t = 0+).
  CHECK(summary.switches >= 19);
  CHECK(summary.switches <= 21);
  CHECK(fine < coarse / 3.0);  // at least first order: a quarter of the step, under a third of the error
  CHECK(fine < 1e-2);          // V
}

TEST_CASE("Complementarity stepping: bad systems, states and options are refused with the reason", "[complementarity]") {
  models::ComplementarityModel m = models::half_wave_rectifier();
  LinearComplementaritySystem bad = m.system;
  bad.C = Matrix::Zero(2, 1);
  CHECK_THROWS_WITH(bad.validate(), Catch::Contains("C is 2 x 1, expected 1 x 1"));
  bad = m.system;
  bad.D(0, 0) = std::nan("");
  CHECK_THROWS_WITH(bad.validate(), Catch::Contains("D has a non-finite entry"));
  bad = m.system;
  bad.pairs = {{"D+", true}};
  CHECK_THROWS_WITH(bad.validate(), Catch::Contains("contains '+' or ':'"));
  bad = m.system;
  bad.E = Matrix::Zero(1, 2);
  CHECK_THROWS_WITH(bad.validate(), Catch::Contains("E has 2 input columns and F 1"));
  CHECK_THROWS_AS(make_complementarity_state(m.system, Vector::Zero(2)), ArgumentError);
  CHECK_THROWS_AS(make_complementarity_state(m.system, Vector::Constant(1, std::nan(""))), ArgumentError);
  ComplementarityStepOptions options;
  options.h = -1.0;
  options.theta = 0.2;
  CHECK_THROWS_WITH(ComplementarityStepper(m.system, options), Catch::Contains("h must be") && Catch::Contains("theta must be"));
  // A step longer than the input's time scale.
  options = {};
  options.h = 0.01;
  ComplementarityState state = make_complementarity_state(m.system, m.x0, 0.0, m.input, m.input_time_scale);
  HybridArc arc;
  CHECK_THROWS_WITH(simulate_complementarity(m.system, state, options, arc), Catch::Contains("longer than the input's declared time scale"));
}

TEST_CASE("Complementarity stepping: far-apart time scales are stepped, a singular I - h theta A is refused", "[complementarity]") {
  // L = 1e-300 H: entries of I - h theta A 1e290 apart, yet inverted to working precision; the
  // bridge still oscillates with its period (its 16 zeros in 8 periods, each a switch of all four
  // diodes). A rank test on the entries called this matrix singular.
  const models::ComplementarityModel fast = models::diode_bridge({.L = 1e-300});
  ComplementarityStepOptions options;
  options.h = fast.h;
  options.t_end = fast.t_end;
  ComplementarityState state = make_complementarity_state(fast.system, fast.x0);
  HybridArc arc;
  const ComplementaritySummary summary = simulate_complementarity(fast.system, state, options, arc);
  REQUIRE(summary.ok());
  CHECK(summary.switches == 4 * 16);  // 16 zeros of v in 8 periods
  // A = 1 / (h theta): I - h theta A = 0.
  LinearComplementaritySystem singular;
  singular.A = Matrix::Identity(1, 1) / (0.5 * 0.1);
  singular.B = Matrix::Identity(1, 1);
  singular.C = Matrix::Identity(1, 1);
  singular.D = Matrix::Identity(1, 1);
  options = {};
  options.h = 0.1;
  CHECK_THROWS_WITH(ComplementarityStepper(singular, options), Catch::Contains("cannot be inverted to working precision"));
}

TEST_CASE("Complementarity stepping: a step whose LCP has no solution ends the run, naming the step", "[complementarity]") {
  // x' = -1, w = x - lambda: once x < 0 no lambda >= 0 makes w >= 0 (D = -1 is not monotone).
  LinearComplementaritySystem s;
  s.A = Matrix::Zero(1, 1);
  s.B = Matrix::Zero(1, 1);
  s.C = Matrix::Identity(1, 1);
  s.D = Matrix::Constant(1, 1, -1.0);
  s.e0 = Vector::Constant(1, -1.0);
  s.pairs = {{"valve", true}};
  ComplementarityStepOptions options;
  options.h = 0.1;
  options.t_end = 1.0;
  ComplementarityState state = make_complementarity_state(s, Vector::Constant(1, 0.25));
  HybridArc arc;
  const ComplementaritySummary summary = simulate_complementarity(s, state, options, arc);
  CHECK(summary.termination == Termination::solver_failure);
  CHECK(summary.steps == 2);  // x = 0.15, 0.05; the third step would end at -0.05
  CHECK_THAT(summary.message, Catch::Contains("step 3") && Catch::Contains("ray") && Catch::Contains("not monotone"));
  CHECK(state.x[0] == Approx(0.05));
  CHECK_FALSE(summary.step_matrix_monotone);
  // And a start where the relation has no solution at all is refused.
  CHECK_THROWS_WITH(make_complementarity_state(s, Vector::Constant(1, -1.0)), Catch::Contains("not a state the system can be in"));
}

TEST_CASE("Complementarity stepping: runs allocate the same whatever their length", "[complementarity][allocation]") {
  HYSIM_SKIP_UNLESS_COUNTING_ALLOCATIONS();
  const models::ComplementarityModel m = models::diode_bridge();
  const auto allocations = [&](double t_end) {
    ComplementarityStepOptions options;
    options.h = 1.0 / 1048576.0;  // t_end / h exact
    options.record_every = 0;
    ComplementarityStepper stepper(m.system, options);
    ComplementarityState state = make_complementarity_state(m.system, m.x0);
    HybridArc arc({}, m.system.state_dim());  // of the system's dimension, so the reservation is kept
    arc.reserve(4000, 1000);
    stepper.advance_to(0.0, state, arc);
    const long before = test::heap_allocations();
    stepper.advance_to(t_end, state, arc);
    return test::heap_allocations() - before;
  };
  // Both runs visit both conducting modes; the longer one switches about 400 times.
  CHECK(allocations(1.0 / 256.0) == allocations(1.0 / 32.0));
}
