// The paper's experiments through the experiment API (observer_experiment.hpp), as a user runs
// them: the beam's settling time and error modes (Sec. III, Fig. 3), the rotor's stick-slip limit
// cycle and the certified bound on e'e (Sec. IV, Fig. 6), the sampled observer against the
// monolithic run, and bad wiring refused.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <utility>

#include "hysim/core/errors.hpp"
#include "hysim/core/set_valued/loop_transformation.hpp"
#include "hysim/core/set_valued/stribeck_friction.hpp"
#include "hysim/core/arc_analysis.hpp"
#include "hysim/core/input.hpp"
#include "hysim/models/belt_friction.hpp"
#include "hysim/models/friction_chain.hpp"
#include "hysim/models/paper_beam.hpp"
#include "hysim/models/paper_rotor.hpp"
#include "hysim/observers/lure_observer_design.hpp"
#include "hysim/observers/observer_experiment.hpp"
#include "hysim/observers/pwl_observer_design.hpp"
#include "hysim/solvers/moreau.hpp"
#include "hysim/solvers/pwl_exact.hpp"

using namespace hysim;
using Catch::Contains;

namespace {

PwlExperiment beam_experiment(ObserverIntegration integration, double t_end, double h) {
  const models::PaperBeam beam = models::paper_beam();
  return PwlExperiment{.plant = PwlSystem::from(beam.system()),
                       .gains = {beam.paper_L1, beam.paper_L2},
                       .validation_output = beam.C2,
                       .input = [beam](double t, VectorRef u) { u[0] = beam.input(t); },
                       .input_time_scale = 1.0 / (2.0 * std::numbers::pi * beam.excitation_frequency_hz),
                       .x0 = beam.x0,
                       .xhat0 = beam.xhat0,
                       .t_end = t_end,
                       .integration = integration,
                       .h = h};
}

struct RotorExperiment {
  models::PaperRotor rotor = models::paper_rotor();
  LureInclusion plant = rotor.inclusion();
  LureObserverDesign design;
  RotorExperiment() { design = design_lure_observer(plant.system, LureDesignOptions::for_inclusion(plant)); }
  LureExperiment experiment(ObserverIntegration integration, double h, double t_end = 10.0) const {
    return LureExperiment{.plant = plant, .L = design.L, .K = design.K,
                          .input = Vector::Constant(1, rotor.input_voltage), .x0 = rotor.x0, .xhat0 = rotor.xhat0,
                          .t_end = t_end, .integration = integration, .h = h, .bound = design.bound};
  }
};

const RotorExperiment& rotor_experiment_setup() {
  static const RotorExperiment r;
  return r;
}

// The settling time as README.md and the report define it, computed here from the samples: the
// last sample time at which |e_o| = |yhat2 - y2| exceeds 1 % of its peak over the run.
double settling_time_by_definition(const PwlExperimentResult& r) {
  double peak = 0.0;
  for (double e : r.e_o) peak = std::max(peak, std::abs(e));
  double last = 0.0;
  for (std::size_t i = 0; i < r.e_o.size(); ++i)
    if (std::abs(r.e_o[i]) > 0.01 * peak) last = r.t[i];
  return last;
}

// How far the sample that decides the settling time is from the 1 % threshold (relative): the
// last sample above it and the first one after it. A margin far above the run's integration
// accuracy (rtol 1e-9) means the settling time is the same grid point in every build.
std::pair<double, double> threshold_margins(const PwlExperimentResult& r) {
  double peak = 0.0;
  for (double e : r.e_o) peak = std::max(peak, std::abs(e));
  std::size_t last = 0;
  for (std::size_t i = 0; i < r.e_o.size(); ++i)
    if (std::abs(r.e_o[i]) > 0.01 * peak) last = i;
  REQUIRE(last + 1 < r.e_o.size());
  return {std::abs(r.e_o[last]) / (0.01 * peak) - 1.0, 1.0 - std::abs(r.e_o[last + 1]) / (0.01 * peak)};
}

}  // namespace

TEST_CASE("experiment: the beam with the paper's gains settles at 0.64 s monolithic, 0.72 s sampled, and visits the 4 error modes of (3)",
          "[observers][experiment][beam]") {
  const PwlExperimentResult r = run_pwl_experiment(beam_experiment(ObserverIntegration::monolithic, 2.0, 1e-4));
  INFO(r.solver_report);
  // Settling time: the last time |e_o| = |yhat2 - y2| exceeds 1 % of its peak over the run, the
  // definition README.md and the report state, recomputed here from the samples.
  INFO("settling time " << r.settling_time_s << " s");
  CHECK(r.settling_time_s == settling_time_by_definition(r));
  // README: "beam settling time 0.64 s monolithic" (the paper: < 0.7 s). Two digits: it must round
  // to 0.64, i.e. lie in [0.635, 0.645). It is a sample time of the arc, whose samples are at most
  // the output interval h = 1e-4 apart (the grid, plus event samples in between), so the
  // continuous last exceedance lies in [t_s, t_s + h): all of it must round to 0.64, hence the
  // upper limit 0.645 - h.
  CHECK(r.settling_time_s < 0.7);
  CHECK(r.settling_time_s >= 0.635);
  CHECK(r.settling_time_s < 0.645 - 1e-4);
  // The deciding samples are clear of the threshold by far more than the integration error
  // (rtol 1e-9): measured 0.47 % above and 0.22 % below.
  const auto [above, below] = threshold_margins(r);
  INFO("deciding samples: " << above << " above, " << below << " below the threshold (relative)");
  CHECK(above > 1e-6);
  CHECK(below > 1e-6);
  REQUIRE(r.mode_time_s.size() == 4);
  double total = 0.0;
  for (const auto& [mode, seconds] : r.mode_time_s) {
    INFO(mode);
    CHECK(seconds > 0.0);
    total += seconds;
  }
  CHECK(total == Approx(2.0).epsilon(1e-12));
  CHECK(r.plant_switches == static_cast<long>(r.plant_switch_times.size()));
  CHECK(r.plant_switches > 10);
  CHECK(r.observer_switches > 10);
  // Plant and observer do not switch at the same instants while the error is large (Fig. 3(d)),
  // and switch together once it has vanished (the same steady state).
  const auto closest_plant_switch = [&](double t) {
    double d = 1.0;
    for (double tp : r.plant_switch_times) d = std::min(d, std::abs(tp - t));
    return d;
  };
  long apart_early = 0, early = 0;
  for (double to : r.observer_switch_times) {
    if (to > 0.1) break;
    ++early;
    if (closest_plant_switch(to) > 1e-4) ++apart_early;
  }
  INFO(apart_early << " of the " << early << " observer switches before 0.1 s are > 0.1 ms from any plant switch; last one "
                   << closest_plant_switch(r.observer_switch_times.back()) << " s from one");
  CHECK(early > 2);
  CHECK(apart_early == early);
  CHECK(closest_plant_switch(r.observer_switch_times.back()) < 1e-6);
  CHECK(std::abs(r.e_o.back()) < 1e-6 * std::abs(r.y_validation.front() - r.yhat_validation.front()) + 1e-9);

  // README: "0.72 s sampled at h = 1e-4": the observer stepped every h (its estimate exists only
  // on the grid, so the settling time is a grid point, exactly): must round to 0.72, [0.715, 0.725).
  const PwlExperimentResult sampled = run_pwl_experiment(beam_experiment(ObserverIntegration::sampled, 2.0, 1e-4));
  INFO("sampled: settling time " << sampled.settling_time_s << " s");
  CHECK(sampled.settling_time_s == settling_time_by_definition(sampled));
  CHECK(sampled.settling_time_s >= 0.715);
  CHECK(sampled.settling_time_s < 0.725);
  // The deciding samples: measured 0.12 % above and 1.5 % below the threshold.
  const auto [sampled_above, sampled_below] = threshold_margins(sampled);
  INFO("deciding samples: " << sampled_above << " above, " << sampled_below << " below the threshold (relative)");
  CHECK(sampled_above > 1e-6);
  CHECK(sampled_below > 1e-6);
}

TEST_CASE("experiment: the PWL run is held to a certified bound as the Lur'e run is, and the check can fail",
          "[observers][experiment][beam][bound]") {
  const models::PaperBeam beam = models::paper_beam();
  const PwlObserverDesign design = design_pwl_observer(PwlSystem::from(beam.system()));
  REQUIRE(design.ok());
  PwlExperiment e = beam_experiment(ObserverIntegration::monolithic, 0.5, 1e-4);
  e.gains = design.L;
  e.bound = design.bound;
  const PwlExperimentResult r = run_pwl_experiment(e);
  REQUIRE(r.error_norm_sq.size() == r.t.size());
  REQUIRE(r.bound.size() == r.t.size());
  INFO("max e'e / bound = " << r.max_bound_ratio);
  CHECK(r.bound_holds);
  CHECK(r.max_bound_ratio > 0.0);
  CHECK(r.max_bound_ratio <= 1.0);
  CHECK(r.error_norm_sq.front() == Approx((beam.x0 - beam.xhat0).squaredNorm()));
  // A bound claiming a hundred times the certified rate is violated, and the run says so.
  PwlExperiment tampered = e;
  tampered.bound.rate *= 100.0;
  const PwlExperimentResult t = run_pwl_experiment(tampered);
  CHECK_FALSE(t.bound_holds);
  CHECK(t.max_bound_ratio > 1.0);
  // No bound given: nothing is claimed.
  PwlExperiment none = e;
  none.bound = {};
  const PwlExperimentResult n = run_pwl_experiment(none);
  CHECK_FALSE(n.bound_holds);
  CHECK(std::isnan(n.bound.front()));
}

TEST_CASE("experiment: the beam at rest starts in mode2 and its plant switches when the exact PWL solver says, none near t = 0",
          "[observers][experiment][beam][initial_mode]") {
  // x(0) = 0 is on the plane; u'(0) > 0 moves the beam into H^T x > 0 (mode2). Choosing the mode
  // from the region alone (H^T x0 <= 0: mode1) made both couplings switch to mode2 a few
  // microseconds in: one switch too many. The exact solver (matrix exponentials, its own initial
  // rule) is the independent count.
  const models::PaperBeam beam = models::paper_beam();
  ExactPwlOptions exact_options;
  exact_options.t_end = 2.0;
  HybridArc exact;
  REQUIRE(simulate_pwl_exact(PwlSystem::from(beam.system()),
                             {.amplitude = beam.excitation_amplitude_N,
                              .angular_frequency = 2.0 * std::numbers::pi * beam.excitation_frequency_hz},
                             0.0, beam.x0, exact_options, exact)
              .ok());
  REQUIRE(exact.mode_names()[exact.mode(0)] == "mode2");
  for (const ObserverIntegration integration : {ObserverIntegration::monolithic, ObserverIntegration::sampled}) {
    INFO(to_string(integration));
    const PwlExperimentResult r = run_pwl_experiment(beam_experiment(integration, 2.0, 1e-4));
    REQUIRE(r.plant_switch_times.size() == exact.events().size());
    CHECK(r.error_mode.front().starts_with("mode2|"));
    // The first switch is the beam coming back down, not a jump at the start.
    CHECK(r.plant_switch_times.front() > 0.25 / beam.excitation_frequency_hz);
    // Event times agree to the integration tolerance: rtol = 1e-9 puts a crossing's state off by
    // about 1e-9 of its size, i.e. its time off by about 1e-9 s at the beam's crossing speeds
    // (measured: 1.7e-9 s monolithic, 3.1e-9 s sampled); 1e-8 s allows the slower crossings.
    double worst = 0.0;
    for (std::size_t e = 0; e < exact.events().size(); ++e)
      worst = std::max(worst, std::abs(r.plant_switch_times[e] - exact.events()[e].time));
    INFO("largest plant switch-time difference " << worst << " s over " << exact.events().size() << " switches");
    CHECK(worst < 1e-8);
  }
}

TEST_CASE("experiment: the sampled beam observer converges to the monolithic run as O(h)", "[observers][experiment][beam][sampled]") {
  // Both record on the grid t_k = k h; the gap in yhat2 is the hold of (u, y) and a mode switch
  // taking effect at the next sample: halving h halves it.
  double gap[2];
  const double hs[2] = {2e-4, 1e-4};
  for (int i = 0; i < 2; ++i) {
    const PwlExperimentResult mono = run_pwl_experiment(beam_experiment(ObserverIntegration::monolithic, 0.3, hs[i]));
    const PwlExperimentResult samp = run_pwl_experiment(beam_experiment(ObserverIntegration::sampled, 0.3, hs[i]));
    REQUIRE(samp.t.size() == static_cast<std::size_t>(std::lround(0.3 / hs[i])) + 1);
    // The monolithic arc also holds the event samples: match by time.
    std::size_t j = 0;
    double worst = 0.0, peak = 0.0;
    for (std::size_t k = 0; k < samp.t.size(); ++k) {
      while (j < mono.t.size() && mono.t[j] < samp.t[k] - 1e-9) ++j;
      REQUIRE(j < mono.t.size());
      REQUIRE(mono.t[j] == Approx(samp.t[k]).margin(1e-9));
      worst = std::max(worst, std::abs(samp.yhat_validation[k] - mono.yhat_validation[j]));
      peak = std::max(peak, std::abs(mono.yhat_validation[j]));
    }
    gap[i] = worst / peak;
    CHECK(samp.plant_switches == mono.plant_switches);  // the plant is the same, event-driven
  }
  INFO("relative gap in yhat2: " << gap[0] << " (h = 2e-4), " << gap[1] << " (h = 1e-4)");
  CHECK(gap[1] < 1e-2);
  CHECK(gap[0] / gap[1] == Approx(2.0).margin(0.5));
}

TEST_CASE("experiment: the rotor plant's stick-slip cycle agrees between the event-driven plant and a fine Moreau run",
          "[observers][experiment][rotor]") {
  const RotorExperiment& r = rotor_experiment_setup();
  REQUIRE(r.design.ok());
  // The sampled run's plant is the exact stick/slip automaton (event-driven); the monolithic run's
  // plant is the Moreau scheme at step h, whose event times are known to O(h).
  const LureExperimentResult exact = run_lure_experiment(r.experiment(ObserverIntegration::sampled, 1e-3));
  const double h = 1e-4;
  const LureExperimentResult moreau = run_lure_experiment(r.experiment(ObserverIntegration::monolithic, h));
  REQUIRE(exact.stick_slip.complete);
  REQUIRE(moreau.stick_slip.complete);
  INFO("event-driven: period " << exact.stick_slip.period_s << " s, stick " << exact.stick_slip.stick_duration_s
                               << " s; Moreau h = 1e-4: " << moreau.stick_slip.period_s << ", "
                               << moreau.stick_slip.stick_duration_s);
  CHECK(exact.stick_slip.stick_entries.size() == moreau.stick_slip.stick_entries.size());
  CHECK(exact.stick_slip.period_s == Approx(moreau.stick_slip.period_s).margin(10 * h));
  CHECK(exact.stick_slip.stick_duration_s == Approx(moreau.stick_slip.stick_duration_s).margin(10 * h));
  CHECK(exact.stick_slip.stick_duration_s > 0.1);
  CHECK(exact.plant_switches == moreau.plant_switches);
}

TEST_CASE("experiment: the paper's rotor gains both ways at h = 1e-3, the README's runs: stick-slip 4.463 s with 0.779 s of stick, e'e under the bound",
          "[observers][experiment][rotor][bound]") {
  const RotorExperiment& r = rotor_experiment_setup();
  const LureDesignOptions options = LureDesignOptions::for_inclusion(r.plant);
  const LureObserverDesign paper = verify_lure_gains(r.plant.system, r.rotor.paper_L, r.rotor.paper_K, options);
  INFO(paper.brief_report());
  REQUIRE(paper.ok());
  const auto experiment = [&](ObserverIntegration integration) {
    return LureExperiment{.plant = r.plant, .L = r.rotor.paper_L, .K = r.rotor.paper_K,
                          .input = Vector::Constant(1, r.rotor.input_voltage), .x0 = r.rotor.x0, .xhat0 = r.rotor.xhat0,
                          .t_end = 10.0, .integration = integration, .h = 1e-3, .bound = paper.bound};
  };
  const LureExperimentResult sampled = run_lure_experiment(experiment(ObserverIntegration::sampled));
  const LureExperimentResult monolithic = run_lure_experiment(experiment(ObserverIntegration::monolithic));
  REQUIRE(sampled.stick_slip.complete);
  REQUIRE(monolithic.stick_slip.complete);
  INFO("exact plant: period " << sampled.stick_slip.period_s << " s, stick " << sampled.stick_slip.stick_duration_s
                              << " s; Moreau h = 1e-3: " << monolithic.stick_slip.period_s << ", " << monolithic.stick_slip.stick_duration_s);
  // README: "rotor stick-slip period 4.463 s with 0.779 s of stick", the last complete cycle of the
  // exact plant (the sampled run's stick/slip automaton, event-driven at rtol 1e-10: its stick
  // entries and exits are located to ~1e-9 s). Four and three digits: [4.4625, 4.4635) and
  // [0.7785, 0.7795); the values (4.46256, 0.77884) are 5.7e-5 and 3.4e-4 inside, far more than
  // the event times' error. The plant does not see the observer, so the gains do not change it.
  CHECK(sampled.stick_slip.period_s >= 4.4625);
  CHECK(sampled.stick_slip.period_s < 4.4635);
  CHECK(sampled.stick_slip.stick_duration_s >= 0.7785);
  CHECK(sampled.stick_slip.stick_duration_s < 0.7795);
  // README: the monolithic run's Moreau plant changes phase on its 1 ms steps, so its cycle is made
  // of step times: 4.460 s and 0.775 s, held to the same four-digit intervals [4.4595, 4.4605) and
  // [0.7745, 0.7755); within 3 h and 4 h of the exact plant (first order in h).
  CHECK(monolithic.stick_slip.period_s >= 4.4595);
  CHECK(monolithic.stick_slip.period_s < 4.4605);
  CHECK(monolithic.stick_slip.stick_duration_s >= 0.7745);
  CHECK(monolithic.stick_slip.stick_duration_s < 0.7755);
  // README: "the time-stepper applies m = -0.020862" (five digits: [-0.0208625, -0.0208615)): the
  // loop slope both runs' observers (and the monolithic run's Moreau plant) are transformed with.
  for (const LureExperimentResult* run : {&sampled, &monolithic}) {
    CHECK(run->loop_slope >= -0.0208625);
    CHECK(run->loop_slope < -0.0208615);
  }
  // README: "e'e under the certified bound (paper gains, both ways)": at every recorded sample of
  // both runs, and against a live error (the largest ratio is far from 0: measured 0.20 both ways).
  for (const LureExperimentResult* run : {&sampled, &monolithic}) {
    INFO("max e'e / bound " << run->max_bound_ratio);
    CHECK(run->bound_holds);
    CHECK(run->max_bound_ratio <= 1.0);
    CHECK(run->max_bound_ratio > 1e-2);
  }
}

TEST_CASE("experiment: e'e stays under the certified bound for the designed rotor gains (monolithic)",
          "[observers][experiment][rotor][bound]") {
  const RotorExperiment& r = rotor_experiment_setup();
  REQUIRE(r.design.ok());
  for (double h : {1e-3, 1e-4}) {
    const LureExperimentResult run = run_lure_experiment(r.experiment(ObserverIntegration::monolithic, h));
    INFO("h = " << h << ": max e'e / bound " << run.max_bound_ratio);
    CHECK(run.bound_holds);
    CHECK(run.max_bound_ratio <= 1.0);
    CHECK(run.max_bound_ratio > 1e-3);  // the bound is checked against a live error, not zero
  }
}

TEST_CASE("experiment: the sampled rotor observer keeps the bound until its O(h^2) hold floor, which scales with h",
          "[observers][experiment][rotor][bound][sampled]") {
  // The certified bound is for the continuous observer. A digital one reads y held over each
  // sample, which leaves a floor in e'e: the designed gains' fast bound (rate ~6 1/s) falls under
  // it, so the bound does NOT hold over 10 s; the floor shrinks as h^2.
  const RotorExperiment& r = rotor_experiment_setup();
  const LureExperimentResult coarse = run_lure_experiment(r.experiment(ObserverIntegration::sampled, 1e-3));
  const LureExperimentResult fine = run_lure_experiment(r.experiment(ObserverIntegration::sampled, 1e-4));
  INFO("e'e(10): " << coarse.error_norm_sq_at(10.0) << " (h = 1e-3), " << fine.error_norm_sq_at(10.0) << " (h = 1e-4)");
  CHECK_FALSE(coarse.bound_holds);
  CHECK(coarse.error_norm_sq_at(10.0) / fine.error_norm_sq_at(10.0) == Approx(100.0).epsilon(0.5));
  // Before the floor, the bound holds: over the first second e'e is far above the floor.
  const LureExperimentResult early = run_lure_experiment(r.experiment(ObserverIntegration::sampled, 1e-4, 0.5));
  CHECK(early.bound_holds);
}

TEST_CASE("experiment: the sampled Lur'e experiment runs the belt (feedthrough D not 0) and agrees with the monolithic run",
          "[observers][experiment][belt][sampled]") {
  const models::InclusionModel belt = models::belt_friction_model();
  REQUIRE(belt.inclusion.system.D.lpNorm<Eigen::Infinity>() != 0.0);  // v = xdot - v_dr: u enters the map's argument
  const LoopTransformation loop = loop_transform(belt.inclusion);
  const LureDesignOptions options = LureDesignOptions::for_inclusion(belt.inclusion);
  // Modest gains, checked by (14) rather than synthesised: the belt has m = 1, so G = H^T and with
  // K = 0 the equality G^T P = H - K C holds for P = I; the loop slope m ~ -3 (the law's steepest
  // descent) gives A~ - L = [[-5, 1], [-1, -m - 8]] for L = diag(5, 8), whose symmetric part is
  // about -5 I: certified with alpha ~ 10 1/s (V = e'e, so |e| decays at alpha / 2 ~ 5 1/s).
  const Matrix L = (Matrix(2, 2) << 5.0, 0.0, 0.0, 8.0).finished();
  const double L_norm = 8.0;  // L is diagonal: its norm is its largest entry
  const LureObserverDesign design = verify_lure_gains(belt.inclusion.system, L, Matrix::Zero(1, 2), options);
  INFO(design.brief_report());
  REQUIRE(design.ok());
  const double alpha = design.certificate.alpha;

  const double hs[2] = {1e-3, 5e-4};
  double plant_gap[2];
  for (int i = 0; i < 2; ++i) {
    const double h = hs[i];
    const auto experiment = [&](ObserverIntegration integration) {
      return LureExperiment{.plant = belt.inclusion, .L = L, .K = Matrix::Zero(1, 2), .input = belt.input_at(0.0),
                            .x0 = belt.x0, .xhat0 = (Vector(2) << 0.5, -0.3).finished(), .t_end = belt.t_end, .integration = integration,
                            .h = h, .bound = design.bound};
    };
    const LureExperimentResult sampled = run_lure_experiment(experiment(ObserverIntegration::sampled));
    const LureExperimentResult monolithic = run_lure_experiment(experiment(ObserverIntegration::monolithic));
    INFO("h = " << h << "\nsampled: " << sampled.solver_report << "\nmonolithic: " << monolithic.solver_report);
    // The same stick-slip history: two stick phases in 20 s, four plant switches.
    REQUIRE(sampled.stick_slip.complete);
    REQUIRE(monolithic.stick_slip.complete);
    CHECK(sampled.stick_slip.stick_entries.size() == monolithic.stick_slip.stick_entries.size());
    CHECK(sampled.plant_switches == monolithic.plant_switches);

    // The plants on the common grid t_k = k h (the monolithic arc also holds phase-change samples).
    std::size_t j = 0;
    double gap = 0.0, max_rate = 0.0;
    for (std::size_t k = 0; k < sampled.t.size(); ++k) {
      while (j < monolithic.t.size() && monolithic.t[j] < sampled.t[k] - 1e-9) ++j;
      REQUIRE(j < monolithic.t.size());
      REQUIRE(monolithic.t[j] == Approx(sampled.t[k]).margin(1e-9));
      gap = std::max(gap, (sampled.x[k] - monolithic.x[j]).lpNorm<Eigen::Infinity>());
      if (k > 0) max_rate = std::max(max_rate, (sampled.x[k] - sampled.x[k - 1]).norm() / h);  // max |zdot| of the exact plant
    }
    plant_gap[i] = gap;
    // The tolerance: the sampled plant is exact (event-driven), the monolithic one backward-Euler
    // Moreau, first order. Its error over the 4.3 s slip phase, (h/2) times the integral of |z''|
    // (|z''| is about 1 there), is about 2.2 h at the second stick entry. In stick both move at
    // v_dr = 0.2 m/s to the exit at x = F_s / k, so the exit moves by 1 / v_dr = 5 times that in
    // time (11 h), and after it the two orbits run shifted by that time: a state gap of up to
    // max|z'| (1.55, measured on the exact plant) x 11 h, about 17 h. Measured: 11.4 h.
    INFO("plant gap " << gap << " = " << gap / h << " h");
    CHECK(gap <= 20.0 * h);

    // The observers. Monolithic: backward Euler keeps the certified decrease of V, so the bound holds.
    CHECK(monolithic.bound_holds);
    // Sampled: y is held over each sample, an input error of at most h max|ydot| (C = I) through L,
    // against which |e| contracts at alpha / 2: once the initial error has decayed (e^-5t, 1e-33 of
    // e(0) after 15 s), |e| stays below the floor 2 |L| h max|zdot| / alpha (about 2.5 h).
    const double floor = 2.0 * L_norm * h * max_rate / alpha;
    double late = 0.0;
    for (std::size_t k = 0; k < sampled.t.size(); ++k)
      if (sampled.t[k] >= 0.75 * belt.t_end) late = std::max(late, std::sqrt(sampled.error_norm_sq[k]));
    INFO("sampled |e| over the last quarter " << late << ", floor " << floor);
    CHECK(late <= floor);
    CHECK(late > 0.0);
  }
  // First order: halving h halves the plants' gap (the leading term C h, constant C from above).
  INFO("plant gaps " << plant_gap[0] << " (h = 1e-3), " << plant_gap[1] << " (h = 5e-4)");
  CHECK(plant_gap[0] / plant_gap[1] > 1.6);
  CHECK(plant_gap[0] / plant_gap[1] < 2.5);
}

TEST_CASE("experiment: a plant with two contacts counts its own and its observer's switches apart (monolithic)",
          "[observers][experiment][lure]") {
  // Two masses with Coulomb friction under a constant force on the first (l = 2). With L = 0 and
  // K = 0 the observer is the plant's copy run from xhat0, so each count must equal the events
  // of the plant alone run from x0 and from xhat0: the joint run's contacts 0, 1 are the plant's,
  // 2, 3 the observer's (labels "c0:" .. "c3:").
  models::InclusionModel chain = models::friction_chain_model({.N = 2});
  chain.inclusion.system.C = Matrix::Zero(1, 4);
  chain.inclusion.system.C(0, 0) = 1.0;  // y = q_0 (the model has no output of its own)
  const Vector u = Vector::Constant(1, 1.5);
  Vector xhat0 = chain.x0;
  xhat0[0] = 0.4;
  const double t_end = 6.0, h = 1e-3;
  LureExperiment e{.plant = chain.inclusion, .L = Matrix::Zero(4, chain.inclusion.system.output_dim()),
                   .K = Matrix::Zero(2, chain.inclusion.system.output_dim()), .input = u, .x0 = chain.x0, .xhat0 = xhat0,
                   .t_end = t_end, .integration = ObserverIntegration::monolithic, .h = h};
  const LureExperimentResult r = run_lure_experiment(e);
  const auto events_alone = [&](const Vector& x0) {
    MoreauOptions options;
    options.t_end = t_end;
    options.h = h;
    MoreauState state = make_moreau_state(chain.inclusion, x0, 0.0, constant_input(u));
    HybridArc arc;
    REQUIRE(simulate_moreau(chain.inclusion, state, options, arc).ok());
    // Both contacts change phase, so a count by the first contact's label alone would be short.
    for (const char* contact : {"c0:", "c1:"}) REQUIRE(count_events(arc, contact) > 0);
    return static_cast<long>(arc.events().size());
  };
  const long plant = events_alone(chain.x0), observer = events_alone(xhat0);
  INFO("plant alone " << plant << ", observer alone " << observer);
  CHECK(r.plant_switches == plant);
  CHECK(r.observer_switches == observer);
}

TEST_CASE("experiment: bad wiring is refused before anything runs", "[observers][experiment][errors]") {
  PwlExperiment beam = beam_experiment(ObserverIntegration::monolithic, 0.1, 1e-4);
  SECTION("gain of the wrong shape") {
    beam.gains[1] = Matrix::Zero(5, 1);
    CHECK_THROWS_AS(run_pwl_experiment(beam), ModelError);
  }
  SECTION("one gain missing") {
    beam.gains.pop_back();
    CHECK_THROWS_AS(run_pwl_experiment(beam), ModelError);
  }
  SECTION("x0 of the wrong size") {
    beam.x0 = Vector::Zero(4);
    CHECK_THROWS_WITH(run_pwl_experiment(beam), Contains("x0 has 4 entries"));
  }
  SECTION("validation output of the wrong shape") {
    beam.validation_output = Matrix::Zero(1, 3);
    CHECK_THROWS_WITH(run_pwl_experiment(beam), Contains("validation output is 1x3"));
  }
  SECTION("no input for a plant with one") {
    beam.input = {};
    CHECK_THROWS_WITH(run_pwl_experiment(beam), Contains("no input signal"));
  }
  SECTION("bad sample period") {
    beam.h = -1.0;
    CHECK_THROWS_AS(run_pwl_experiment(beam), ArgumentError);
    beam.h = std::nan("");
    CHECK_THROWS_AS(run_pwl_experiment(beam), ArgumentError);
  }
  const RotorExperiment& r = rotor_experiment_setup();
  LureExperiment rotor = r.experiment(ObserverIntegration::sampled, 1e-3, 0.1);
  SECTION("rotor: K of the wrong shape") {
    rotor.K = Matrix::Zero(2, 1);
    CHECK_THROWS_AS(run_lure_experiment(rotor), ModelError);
  }
  SECTION("rotor: map of the wrong dimension") {
    rotor.plant.map = DiagonalMap::product(StribeckFriction(r.rotor.friction()), StribeckFriction(r.rotor.friction()));
    CHECK_THROWS_WITH(run_lure_experiment(rotor), Contains("the map has 2 components"));
  }
  SECTION("rotor: input of the wrong size") {
    rotor.input = Vector::Zero(2);
    CHECK_THROWS_WITH(run_lure_experiment(rotor), Contains("the input has 2 entries"));
  }
}

TEST_CASE("experiment: the paper's set-ups as hysim reproduce and README.md state them", "[observers][experiment][paper]") {
  // The report's headings state them as "35 Hz, u0 = 50 N" (Fig. 3) and "u = 2 V, xhat(0) = [3 3 3]"
  // (Fig. 6); the paper's own text, not the model code, is the reference: Fig. 3's caption
  // (omega / 2 pi = 35 Hz, u0 = 50 N), Sec. III (x0 = 0, xhat0 = [1e-3 0 0 0 0 0]), Sec. IV-B
  // (u = 2 V, x(0) = 0, xhat(0) = [3 3 3]).
  const models::PaperBeam beam = models::paper_beam();
  CHECK(beam.excitation_frequency_hz == 35.0);
  CHECK(beam.excitation_amplitude_N == 50.0);
  CHECK(beam.x0 == Vector::Zero(6));
  CHECK(beam.xhat0 == (Vector(6) << 1e-3, 0, 0, 0, 0, 0).finished());
  const models::PaperRotor rotor = models::paper_rotor();
  CHECK(rotor.input_voltage == 2.0);
  CHECK(rotor.x0 == Vector::Zero(3));
  CHECK(rotor.xhat0 == Vector::Constant(3, 3.0));
  CHECK(rotor.loop_slope == -0.02);  // the m the paper prints, which the findings test and refuse
}
