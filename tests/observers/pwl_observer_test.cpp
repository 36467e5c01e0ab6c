// The switched PWL observer (2): its exact per-mode discretisation, the N-mode automaton, the
// beam plant + observer product visiting the 4 error modes of (3), and the online (sampled)
// observer against the coupled continuous run.
#include <catch2/catch.hpp>

#include <cmath>
#include <unsupported/Eigen/MatrixFunctions>

#include "hysim/core/arc_analysis.hpp"
#include "hysim/core/errors.hpp"
#include "hysim/models/paper_beam.hpp"
#include "hysim/observers/pwl_observer_automaton.hpp"
#include "hysim/observers/sampled_pwl_observer.hpp"
#include "hysim/solvers/event_driven.hpp"
#include "../support/one_sided_oscillator.hpp"

using namespace hysim;
using Catch::Contains;

namespace {

PwlSystem one_sided_oscillator() { return PwlSystem::from(test::one_sided_oscillator()); }

// Samples of an arc at t = k h (k = 0..K): the first sample at each grid time.
std::vector<Vector> on_grid(const HybridArc& arc, double h, int K) {
  std::vector<Vector> out(static_cast<std::size_t>(K + 1));
  std::vector<bool> seen(out.size(), false);
  for (std::size_t i = 0; i < arc.size(); ++i) {
    const double k = arc.time(i) / h;
    const long r = std::lround(k);
    if (r < 0 || r > K || std::abs(k - static_cast<double>(r)) > 1e-7 || seen[static_cast<std::size_t>(r)]) continue;
    seen[static_cast<std::size_t>(r)] = true;
    out[static_cast<std::size_t>(r)] = arc.state(i);
  }
  for (std::size_t k = 0; k < seen.size(); ++k) REQUIRE(seen[k]);
  return out;
}

}  // namespace

TEST_CASE("observers: the sampled PWL observer's step is the exact ZOH discretisation (scalar closed form)",
          "[observers][pwl][sampled]") {
  // Two scalar modes, x' = a_j x + b u, y = x; the gains make a_j - l_j = -1 and -3.
  PwlSystem s{.A = {Matrix::Constant(1, 1, -0.5), Matrix::Constant(1, 1, 0.5)},
              .B = Matrix::Constant(1, 1, 2.0),
              .C = Matrix::Identity(1, 1),
              .boundaries = {{.mode_a = 0, .mode_b = 1, .H = Vector::Ones(1)}}};
  const std::vector<Matrix> gains{Matrix::Constant(1, 1, 0.5), Matrix::Constant(1, 1, 3.5)};
  const double h = 0.1;
  SampledPwlObserver observer(s, gains, h);
  for (int j = 0; j < 2; ++j) {
    const double a = j == 0 ? -1.0 : -3.0, l = gains[static_cast<std::size_t>(j)](0, 0);
    CHECK(observer.transition_matrix(j)(0, 0) == Approx(std::exp(a * h)).epsilon(1e-14));
    const double integral = (std::exp(a * h) - 1.0) / a;
    CHECK(observer.input_matrix(j)(0, 0) == Approx(integral * 2.0).epsilon(1e-13));
    CHECK(observer.input_matrix(j)(0, 1) == Approx(integral * l).epsilon(1e-13));
  }
  // Starting in mode 2 (xhat > 0) and driven down into mode 1: the mode follows the estimate.
  SampledObserverState state = observer.make_state(Vector::Constant(1, 1.0));
  CHECK(state.mode == 1);
  const Vector y = Vector::Constant(1, -2.0), u = Vector::Zero(1);
  const double expected = std::exp(-3.0 * h) * 1.0 + (std::exp(-3.0 * h) - 1.0) / -3.0 * 3.5 * -2.0;
  observer.step(state, y, u);
  CHECK(state.xhat[0] == Approx(expected).epsilon(1e-13));
  CHECK(state.t == Approx(h));
  for (int k = 0; k < 400; ++k) observer.step(state, y, u);
  CHECK(state.mode == 0);
  CHECK(state.mode_switches == 1);
  // Mode 1 with y = -2: xhat' = -0.5 xhat + 0.5 (y - xhat), at rest at xhat = 0.5 y / 1 = -1.
  CHECK(state.xhat[0] == Approx(-1.0).epsilon(1e-12));
}

TEST_CASE("observers: the paper's beam, plant and observer as one product automaton, visit the 4 error modes of (3)",
          "[observers][pwl][beam][event-driven]") {
  const models::PaperBeam beam = models::paper_beam();
  const PwlSystem plant = PwlSystem::from(beam.system());
  const HybridAutomaton coupled = couple_pwl_plant_and_observer(plant, {beam.paper_L1, beam.paper_L2}).automaton;
  REQUIRE(coupled.mode_count() == 4);
  REQUIRE(plant.mode_of(beam.x0) == 0);
  REQUIRE(plant.mode_of(beam.xhat0) == 1);
  Vector z0(12);
  z0 << beam.x0, beam.xhat0;
  Context ctx = coupled.make_context("mode1|mode2", z0);
  ctx.set_input([&beam](double t, VectorRef u) { u[0] = beam.input(t); });
  EventDrivenOptions options;
  options.t_end = 1.0;
  options.rtol = 1e-9;
  options.atol = 1e-13;
  options.output_interval = 1e-4;
  HybridArc arc;
  const EventDrivenSummary run = simulate_event_driven(coupled, ctx, options, arc);
  INFO(run.brief_report());
  REQUIRE(run.ok());

  const auto times = mode_durations(arc);
  double total = 0.0;
  for (const std::string& mode : coupled.mode_names()) {
    const double seconds = times.contains(mode) ? times.at(mode) : 0.0;
    INFO(mode << ": " << seconds << " s");
    CHECK(seconds > 0.0);  // every error mode of (3) is visited
    total += seconds;
  }
  CHECK(times.size() == coupled.mode_names().size());
  CHECK(total == Approx(1.0).epsilon(1e-12));
  const long plant_switches = component_switches(arc, 0, '|');
  const long observer_switches = component_switches(arc, 1, '|');
  // The plant does not see the observer: it switches as often as the plant run alone.
  const HybridAutomaton plant_automaton = to_hybrid_automaton(plant);
  Context alone = plant_automaton.make_context("mode1", beam.x0);
  alone.set_input([&beam](double t, VectorRef u) { u[0] = beam.input(t); });
  HybridArc plant_arc;
  REQUIRE(simulate_event_driven(plant_automaton, alone, options, plant_arc).ok());
  CHECK(plant_switches == static_cast<long>(plant_arc.events().size()));
  CHECK(plant_switches > 10);
  CHECK(observer_switches > 10);
  CHECK(plant_switches + observer_switches == static_cast<long>(arc.events().size()));
  // ... and not at the same instants as the observer (Fig. 3(d)): the first switches differ.
  double first_plant = -1.0, first_observer = -1.0;
  for (std::size_t e = 0; e < arc.events().size(); ++e) {
    const bool by_plant = arc.event_label(e).rfind("plant.", 0) == 0;
    double& first = by_plant ? first_plant : first_observer;
    if (first < 0.0) first = arc.events()[e].time;
  }
  CHECK(std::abs(first_plant - first_observer) > 1e-4);
  // The components' event labels tell which one switched.
  long labelled_plant = 0;
  for (std::size_t e = 0; e < arc.events().size(); ++e)
    if (arc.event_label(e).rfind("plant.", 0) == 0) ++labelled_plant;
  CHECK(labelled_plant == plant_switches);

  // e_o = yhat2 - y2 converges: the paper reports a settling time below 0.7 s (here: the last time
  // |e_o| exceeds 1 % of its peak).
  std::vector<double> t, e_o;
  for (std::size_t i = 0; i < arc.size(); ++i) {
    const Vector z = arc.state(i);
    t.push_back(arc.time(i));
    e_o.push_back((beam.C2 * (z.tail(6) - z.head(6)))(0, 0));
  }
  const double settled = settling_time(t, e_o, 0.01);
  INFO("settling time " << settled << " s");
  CHECK(settled < 0.7);
}

TEST_CASE("observers: a 3-mode PWL system, its observer automaton and product have 3 and 9 modes, the estimate converges",
          "[observers][pwl][n-modes]") {
  // Mode 0: x1 <= 0; mode 1: x1 > 0, x2 <= 0; mode 2: x1 > 0, x2 > 0 (continuity forces A1 = A2 here).
  const Matrix A0 = (Matrix(2, 2) << 0.0, 1.0, -4.0, -0.3).finished();
  const Matrix A1 = (Matrix(2, 2) << 0.0, 1.0, -1.0, -0.3).finished();
  const Vector e1 = Vector::Unit(2, 0), e2 = Vector::Unit(2, 1);
  PwlSystem s{.A = {A0, A1, A1},
              .B = (Matrix(2, 1) << 0.0, 1.0).finished(),
              .C = (Matrix(1, 2) << 1.0, 0.0).finished(),
              .boundaries = {{.mode_a = 0, .mode_b = 1, .H = e1}, {.mode_a = 1, .mode_b = 2, .H = e2}, {.mode_a = 0, .mode_b = 2, .H = e1}},
              .mode_names = {"left", "lower_right", "upper_right"}};
  s.validate();
  CHECK(s.mode_of((Vector(2) << -1.0, 5.0).finished()) == 0);
  CHECK(s.mode_of((Vector(2) << 1.0, -5.0).finished()) == 1);
  CHECK(s.mode_of((Vector(2) << 1.0, 5.0).finished()) == 2);
  const Matrix L = (Matrix(2, 1) << 2.0, 1.0).finished();
  const HybridAutomaton observer = pwl_observer_automaton(s, {L, L, L});
  CHECK(observer.mode_names() == std::vector<std::string>{"left", "lower_right", "upper_right"});
  const HybridAutomaton coupled = couple_pwl_plant_and_observer(s, {L, L, L}).automaton;
  CHECK(coupled.mode_count() == 9);
  Vector z0(4);
  z0 << -0.5, 0.0, 1.0, 1.0;
  Context ctx = coupled.make_context("left|upper_right", z0);
  ctx.set_input([](double t, VectorRef u) { u[0] = std::sin(2.0 * t); });
  EventDrivenOptions options;
  options.t_end = 20.0;
  options.rtol = 1e-10;
  options.atol = 1e-12;
  HybridArc arc;
  REQUIRE(simulate_event_driven(coupled, ctx, options, arc).ok());
  const Vector z = ctx.state();
  CHECK((z.head(2) - z.tail(2)).norm() < 1e-3 * (z0.head(2) - z0.tail(2)).norm());
  // The observer's mode is always the region of its estimate, at every sample.
  const auto modes = coupled.mode_names();
  for (std::size_t i = 0; i < arc.size(); ++i) {
    const auto parts = split_product_mode(modes[arc.mode(i)]);
    const int region = s.mode_of(arc.state(i).tail(2));
    if (region >= 0 && std::abs(arc.state(i)[2]) > 1e-9 && std::abs(arc.state(i)[3]) > 1e-9)
      CHECK(parts[1] == s.mode_name(region));
  }
  CHECK(component_switches(arc, 1, '|') >= 3);
}

TEST_CASE("observers: the online PWL observer fed the plant's samples tracks the coupled continuous run, with an O(h) gap",
          "[observers][pwl][sampled][agreement]") {
  const PwlSystem s = one_sided_oscillator();
  const Matrix L = (Matrix(2, 1) << 2.0, 1.0).finished();
  const HybridAutomaton coupled = couple_pwl_plant_and_observer(s, {L, L}).automaton;
  Vector z0(4);
  z0 << -0.5, 0.0, 1.0, 0.0;
  const double t_end = 10.0;
  auto u_of = [](double t) { return std::sin(1.3 * t); };
  std::vector<double> gaps;
  for (const double h : {0.02, 0.01, 0.005}) {
    const int K = static_cast<int>(std::lround(t_end / h));
    Context ctx = coupled.make_context("mode1|mode2", z0);
    ctx.set_input([&](double t, VectorRef u) { u[0] = u_of(t); });
    EventDrivenOptions options;
    options.t_end = t_end;
    options.rtol = 1e-11;
    options.atol = 1e-13;
    options.output_interval = h;
    HybridArc arc;
    REQUIRE(simulate_event_driven(coupled, ctx, options, arc).ok());
    const std::vector<Vector> z = on_grid(arc, h, K);

    SampledPwlObserver observer(s, {L, L}, h);
    SampledObserverState state = observer.make_state(z0.tail(2));
    double gap = 0.0;
    for (int k = 0; k < K; ++k) {
      const Vector y = s.C * z[static_cast<std::size_t>(k)].head(2);
      observer.step(state, y, Vector::Constant(1, u_of(k * h)));
      gap = std::max(gap, (state.xhat - z[static_cast<std::size_t>(k + 1)].tail(2)).cwiseAbs().maxCoeff());
    }
    INFO("h = " << h << ": max |xhat_online - xhat_coupled| = " << gap);
    CHECK(gap < 4.0 * h);  // the stated tolerance: |gap| <= 4 h (initial error 1.5; measured about 3.35 h)
    gaps.push_back(gap);
  }
  // First order: halving h halves the gap.
  for (std::size_t i = 1; i < gaps.size(); ++i) {
    INFO("ratio " << gaps[i - 1] / gaps[i]);
    CHECK(gaps[i - 1] / gaps[i] > 1.6);
    CHECK(gaps[i - 1] / gaps[i] < 2.5);
  }
}

TEST_CASE("observers: the online beam observer (paper's gains) against the coupled continuous run, O(h) in yhat2",
          "[observers][pwl][beam][sampled][agreement]") {
  const models::PaperBeam beam = models::paper_beam();
  const PwlSystem plant = PwlSystem::from(beam.system());
  const std::vector<Matrix> gains{beam.paper_L1, beam.paper_L2};
  const HybridAutomaton coupled = couple_pwl_plant_and_observer(plant, gains).automaton;
  Vector z0(12);
  z0 << beam.x0, beam.xhat0;
  const double t_end = 0.3;
  std::vector<double> gaps;
  double peak = 0.0;
  for (const double h : {1e-4, 5e-5}) {
    const int K = static_cast<int>(std::lround(t_end / h));
    Context ctx = coupled.make_context("mode1|mode2", z0);
    ctx.set_input([&beam](double t, VectorRef u) { u[0] = beam.input(t); });
    EventDrivenOptions options;
    options.t_end = t_end;
    options.rtol = 1e-10;
    options.atol = 1e-14;
    options.output_interval = h;
    HybridArc arc;
    REQUIRE(simulate_event_driven(coupled, ctx, options, arc).ok());
    const std::vector<Vector> z = on_grid(arc, h, K);
    SampledPwlObserver observer(plant, gains, h);
    SampledObserverState state = observer.make_state(beam.xhat0);
    double gap = 0.0;
    for (int k = 0; k < K; ++k) {
      const Vector y = plant.C * z[static_cast<std::size_t>(k)].head(6);
      observer.step(state, y, Vector::Constant(1, beam.input(k * h)));
      const Vector& zk = z[static_cast<std::size_t>(k + 1)];
      gap = std::max(gap, std::abs((beam.C2 * (state.xhat - zk.tail(6)))(0, 0)));
      peak = std::max(peak, std::abs((beam.C2 * zk.tail(6))(0, 0)));
    }
    INFO("h = " << h << ": max |yhat2_online - yhat2_coupled| = " << gap << " (peak |yhat2| " << peak << ")");
    CHECK(gap < 0.01 * peak);  // the stated tolerance: 1 % of the peak of yhat2 (measured 0.48 % at h = 1e-4)
    gaps.push_back(gap);
  }
  INFO("ratio " << gaps[0] / gaps[1]);
  CHECK(gaps[0] / gaps[1] > 1.6);
  CHECK(gaps[0] / gaps[1] < 2.5);
}
