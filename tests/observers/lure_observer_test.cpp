// The Lur'e observer (10) on the paper's rotor: the plant + observer inclusion by Moreau
// time-stepping and the online (sampled) observer, both against the certified bound (12) with
// the corrected rate lambda_min(Q) / lambda_max(P); the online step against an independent Moreau
// run of the observer's inclusion, and against the coupled continuous run (O(h)).
#include <catch2/catch.hpp>

#include <cmath>

#include "hysim/core/input.hpp"
#include "hysim/core/set_valued/loop_transformation.hpp"
#include "hysim/core/set_valued/piecewise_linear_maps.hpp"
#include "hysim/core/set_valued/stick_slip_automaton.hpp"
#include "hysim/core/set_valued/stribeck_friction.hpp"
#include "hysim/models/paper_rotor.hpp"
#include "hysim/observers/lure_observer.hpp"
#include "hysim/observers/lure_observer_design.hpp"
#include "hysim/observers/sampled_lure_observer.hpp"
#include "hysim/solvers/event_driven.hpp"
#include "hysim/solvers/moreau.hpp"

using namespace hysim;

namespace {

// The rotor as a user sets it up: loop-transform the friction law (18), design (14) for it, build
// the observer (10) from the transformed pair.
struct RotorSetup {
  models::PaperRotor rotor = models::paper_rotor();
  LureInclusion plant = rotor.inclusion();
  LoopTransformation loop = loop_transform(plant);
  LureObserverDesign design;
  double rate = 0.0;  // lambda_min(Q) / lambda_max(P)

  RotorSetup() {
    design = design_lure_observer(plant.system, LureDesignOptions::for_inclusion(plant));
    rate = design.certificate.lambda_min_Q / design.certificate.lambda_max_P;
  }
  LureObserver observer() const { return LureObserver(loop.inclusion, design.L, design.K); }
  double bound(double t) const {
    const double e0 = (rotor.x0 - rotor.xhat0).squaredNorm();
    return design.certificate.lambda_max_P / design.certificate.lambda_min_P * e0 * std::exp(-rate * t);
  }
  /// The design's own bound: the same prefactor, the sharper rate alpha (Q >= alpha P).
  double alpha_bound(double t) const {
    return design.bound.squared_error_bound((rotor.x0 - rotor.xhat0).squaredNorm(), t);
  }
};

const RotorSetup& rotor_setup() {
  static const RotorSetup setup;
  return setup;
}

}  // namespace

TEST_CASE("observers: the rotor's plant + observer inclusion (l = 2) by Moreau keeps e'e under the certified bound",
          "[observers][lure][rotor][moreau]") {
  const RotorSetup& r = rotor_setup();
  INFO(r.design.brief_report());
  REQUIRE(r.design.ok());
  REQUIRE(r.rate > 0.0);
  const LurePlantAndObserver joint = plant_and_observer(r.observer());
  CHECK(joint.inclusion.system.state_dim() == 6);
  CHECK(joint.inclusion.map.dimension() == 2);
  MoreauState state = make_moreau_state(joint.inclusion, joint.stack(r.rotor.x0, r.rotor.xhat0), 0.0,
                                        constant_input(Vector::Constant(1, r.rotor.input_voltage)));
  MoreauOptions options;
  options.h = 1e-3;
  options.t_end = 10.0;
  HybridArc arc;
  const MoreauSummary run = simulate_moreau(joint.inclusion, state, options, arc);
  INFO(run.brief_report());
  REQUIRE(run.ok());
  CHECK(run.stick_steps > 0);  // the plant sticks: the set-valued part is exercised
  double worst = 0.0, at = 0.0, worst_alpha = 0.0;
  for (std::size_t i = 0; i < arc.size(); ++i) {
    const double ee = joint.error(arc.state(i)).squaredNorm();
    const double ratio = ee / r.bound(arc.time(i));
    if (ratio > worst) worst = ratio, at = arc.time(i);
    // Below 1e-24 e'e(0) the error is rounding in x - xhat, not dynamics.
    worst_alpha = std::max(worst_alpha, ee / (r.alpha_bound(arc.time(i)) + 1e-24 * 27.0));
  }
  INFO("max e'e / bound = " << worst << " at t = " << at << ", rate " << r.rate << " 1/s (alpha " << r.design.bound.rate
                            << "), prefactor " << r.design.bound.prefactor << ", e'e(10) = "
                            << joint.error(state.x).squaredNorm() << "; max e'e / alpha-bound = " << worst_alpha);
  CHECK(worst <= 1.0);
  CHECK(worst_alpha <= 1.0);
}

TEST_CASE("observers: one online step of the Lur'e observer is the Moreau step of its inclusion with (u, y) held",
          "[observers][lure][sampled]") {
  // l = 1: the rotor (substitution); l = 2: two coupled relays (semismooth Newton). Both run the
  // one step of core/set_valued/moreau_step_problem.hpp, so for l = 1 the numbers are the same to
  // the bit; for l = 2 the Newton starts from each one's own initial multiplier (the observer's
  // least-norm selection, make_moreau_state's rule), so the iterates agree to the Newton tolerance.
  struct Case {
    LureObserver observer;
    Vector xhat0, y, u;
  };
  const RotorSetup& r = rotor_setup();
  LureSystem pair;
  pair.A = (Matrix(3, 3) << -0.2, 1.0, 0.0, -1.0, -0.1, 0.5, 0.0, -0.5, -0.3).finished();
  pair.B = (Matrix(3, 1) << 0.0, 1.0, 0.0).finished();
  pair.C = (Matrix(1, 3) << 1.0, 0.0, 0.0).finished();
  pair.G = (Matrix(3, 2) << 0.0, 0.0, 1.0, 0.2, 0.2, 1.0).finished();
  pair.H = (Matrix(2, 3) << 0.0, 1.0, 0.0, 0.0, 0.0, 1.0).finished();
  const DiagonalMap relays = DiagonalMap::product(SignMap(-0.3, 0.3), SignMap(-0.5, 0.5));
  std::vector<Case> cases;
  // The lower disc's estimate spins down under friction and sticks (y = 0, u = 0).
  cases.push_back({r.observer(), (Vector(3) << 0.0, 0.0, 0.05).finished(), Vector::Zero(1), Vector::Zero(1)});
  cases.push_back({LureObserver(LureInclusion{pair, relays}, (Matrix(3, 1) << 1.0, 0.5, 0.2).finished(), Matrix::Zero(2, 1)),
                   (Vector(3) << 0.3, 0.01, -0.02).finished(), Vector::Constant(1, -0.2), Vector::Constant(1, 0.7)});
  for (Case& c : cases) {
    const double h = 1e-2;
    SampledLureObserver online(c.observer, h);
    SampledObserverState state = online.make_state(c.xhat0, c.y, c.u);
    const LureInclusion inclusion = c.observer.observer_inclusion();
    Vector uy(c.u.size() + c.y.size());
    uy << c.u, c.y;
    MoreauState reference = make_moreau_state(inclusion, c.xhat0, 0.0, constant_input(uy));
    MoreauOptions options;
    options.h = h;
    MoreauStepper stepper(inclusion, options);
    HybridArc arc;
    long stuck = 0;
    for (int k = 1; k <= 300; ++k) {
      const SampledLureStepReport report = online.step(state, c.y, c.u);
      REQUIRE(report.converged);
      REQUIRE(stepper.advance_to(k * h, reference, arc).ok());
      if (c.observer.plant().map.dimension() == 1) {
        REQUIRE(state.xhat == reference.x);
        REQUIRE(state.multiplier == reference.lambda);
      }
      REQUIRE((state.xhat - reference.x).cwiseAbs().maxCoeff() <= 1e-9 * (1.0 + reference.x.cwiseAbs().maxCoeff()));
      REQUIRE(online.phase_names()[state.mode] == c.observer.plant().map.phase_name(reference.regions));
      if (c.observer.plant().map.is_stick_phase(state.mode)) ++stuck;
    }
    INFO("case with l = " << c.observer.plant().map.dimension());
    CHECK(stuck > 0);  // the set-valued part was active
    CHECK(state.t == Approx(300 * h));
  }
}

namespace {

// The plant alone, exactly (event-driven, exact stick mode), sampled at t = k h.
std::vector<Vector> rotor_plant_samples(const RotorSetup& r, double h, int K) {
  const Vector u = Vector::Constant(1, r.rotor.input_voltage);
  const HybridAutomaton plant = make_stick_slip_automaton(r.plant);
  Context ctx = plant.make_context(r.rotor.x0, 0.0, constant_input(u));  // the mode follows from x0
  std::vector<Vector> samples{r.rotor.x0};
  EventDrivenOptions options;
  options.rtol = 1e-11;
  options.atol = 1e-13;
  HybridArc arc;
  for (int k = 1; k <= K; ++k) {
    options.t_end = k * h;
    REQUIRE(simulate_event_driven(plant, ctx, options, arc).ok());
    samples.push_back(ctx.state());
    arc.clear();
  }
  return samples;
}

}  // namespace

TEST_CASE("observers: the online rotor observer, fed the exact plant's samples, keeps e'e under the certified bound",
          "[observers][lure][rotor][sampled]") {
  const RotorSetup& r = rotor_setup();
  REQUIRE(r.design.ok());
  const double h = 1e-3, t_end = 10.0;
  const int K = static_cast<int>(std::lround(t_end / h));
  const std::vector<Vector> x = rotor_plant_samples(r, h, K);
  SampledLureObserver online(r.observer(), h);
  const Vector u = Vector::Constant(1, r.rotor.input_voltage);
  SampledObserverState state = online.make_state(r.rotor.xhat0, r.plant.system.C * x[0], u);
  double worst = 0.0, at = 0.0, residual = 0.0, worst_alpha = 0.0, first_above_alpha = -1.0;
  for (int k = 0; k < K; ++k) {
    REQUIRE(online.step(state, r.plant.system.C * x[static_cast<std::size_t>(k)], u).converged);
    const double ee = (x[static_cast<std::size_t>(k + 1)] - state.xhat).squaredNorm();
    const double ratio = ee / r.bound(state.t);
    if (ratio > worst) worst = ratio, at = state.t;
    worst_alpha = std::max(worst_alpha, ee / r.alpha_bound(state.t));
    if (first_above_alpha < 0.0 && ee > r.alpha_bound(state.t)) first_above_alpha = state.t;
    residual = ee;
  }
  INFO("max e'e / bound = " << worst << " at t = " << at << "; e'e(10) = " << residual << ", bound(10) = " << r.bound(t_end)
                            << ", observer phase switches " << state.mode_switches << "; max e'e / alpha-bound = "
                            << worst_alpha << ", alpha-bound(10) = " << r.alpha_bound(t_end)
                            << " (the hold of y leaves a floor; above the alpha-bound from t = " << first_above_alpha << ")");
  CHECK(worst <= 1.0);
}

TEST_CASE("observers: the online rotor observer tracks the coupled continuous run with an O(h) gap",
          "[observers][lure][rotor][sampled][agreement]") {
  const RotorSetup& r = rotor_setup();
  REQUIRE(r.design.ok());
  INFO("designed L = " << r.design.L.transpose() << ", K = " << r.design.K << ", fastest observer pole "
                       << (r.loop.inclusion.system.A - r.design.L * r.plant.system.C).eigenvalues().cwiseAbs().maxCoeff() << " 1/s");
  const double t_end = 2.0, h_ref = 1e-5;
  const LurePlantAndObserver joint = plant_and_observer(r.observer());
  const Vector u = Vector::Constant(1, r.rotor.input_voltage);
  // The coupled run, fine: z(t) on the grid of the coarsest h (multiples of every h below).
  const double h_grid = 4e-3;
  const int K = static_cast<int>(std::lround(t_end / h_grid));
  MoreauOptions options;
  options.h = h_ref;
  MoreauStepper stepper(joint.inclusion, options);
  MoreauState z = make_moreau_state(joint.inclusion, joint.stack(r.rotor.x0, r.rotor.xhat0), 0.0, constant_input(u));
  std::vector<Vector> reference{z.x};
  HybridArc arc;
  for (int k = 1; k <= K; ++k) {
    REQUIRE(stepper.advance_to(k * h_grid, z, arc).ok());
    reference.push_back(z.x);
    arc.clear();
  }
  // Online at h = 4e-3, 2e-3, 1e-3, fed the plant part of the same run at its own samples; the
  // plant between grid points comes from a run of the plant alone at h_ref.
  std::vector<double> gaps;
  for (const int refine : {1, 2, 4}) {
    const double h = h_grid / refine;
    MoreauStepper plant_stepper(r.loop.inclusion, options);
    MoreauState x = make_moreau_state(r.loop.inclusion, r.rotor.x0, 0.0, constant_input(u));
    SampledLureObserver online(r.observer(), h);
    SampledObserverState state = online.make_state(r.rotor.xhat0, r.plant.system.C * x.x, u);
    double gap = 0.0;
    for (int k = 0; k < K * refine; ++k) {
      const Vector y = r.plant.system.C * x.x;
      REQUIRE(online.step(state, y, u).converged);
      REQUIRE(plant_stepper.advance_to((k + 1) * h, x, arc).ok());
      arc.clear();
      if ((k + 1) % refine == 0)
        gap = std::max(gap, (state.xhat - joint.estimate(reference[static_cast<std::size_t>((k + 1) / refine)])).cwiseAbs().maxCoeff());
    }
    INFO("h = " << h << ": max |xhat_online - xhat_coupled| over the grid = " << gap);
    // The stated tolerance: |gap|_inf <= 700 h. The gap is the backward Euler error of the observer's
    // own transient, not the hold of y: L3 (y - yhat) starts near 960 rad/s^2 (L3 = -319, e1(0) = 3)
    // and the largest gap is in xhat3 around t = 0.24 s (measured about 600 h).
    CHECK(gap < 700.0 * h);
    gaps.push_back(gap);
  }
  for (std::size_t i = 1; i < gaps.size(); ++i) {
    INFO("gaps " << gaps[i - 1] << " -> " << gaps[i]);
    CHECK(gaps[i - 1] / gaps[i] > 1.6);
    CHECK(gaps[i - 1] / gaps[i] < 2.5);
  }
}
