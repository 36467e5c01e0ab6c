// The paper's observer experiments set up and run (paper_observe.hpp).
#include "hysim/experiments/paper_observe.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "hysim/core/errors.hpp"
#include "hysim/core/set_valued/monotonicity.hpp"
#include "hysim/core/set_valued/stribeck_friction.hpp"
#include "hysim/models/paper_beam.hpp"

namespace hysim::experiments {

void ObserveRequest::validate() const {
  if (h && (!std::isfinite(*h) || *h <= 0.0)) throw ArgumentError(fmt::format("--h must be > 0, got {}", *h));
  if (t_end && (!std::isfinite(*t_end) || *t_end <= 0.0)) throw ArgumentError(fmt::format("--t-end must be > 0, got {}", *t_end));
  if (h && t_end && *h > *t_end) throw ArgumentError("--h is longer than --t-end");
}

namespace {

// The finding for a certified run whose e'e leaves its bound: from when, by how much, and why
// when the observer is sampled (the certificate covers the continuous observer `equation`, and a
// sampled one holds (u, y) between samples).
template <class Result>
std::string bound_exceeded(const Result& r, ObserverIntegration integration, const char* equation) {
  double first_above = -1.0;
  for (std::size_t k = 0; k < r.t.size() && first_above < 0.0; ++k)
    if (r.error_norm_sq[k] > r.bound[k]) first_above = r.t[k];
  return fmt::format("e'e exceeds the certified bound (from t = {:.4g} s, largest ratio {:.3g}){}", first_above, r.max_bound_ratio,
                     integration == ObserverIntegration::sampled
                         ? fmt::format(": the certificate covers the continuous observer {}, not one that holds (u, y) between samples", equation)
                         : std::string());
}

}  // namespace

BeamOutcome run_beam(const ObserveRequest& request) {
  request.validate();
  const models::PaperBeam beam = models::paper_beam();
  BeamOutcome o;
  o.request = request;
  o.h = request.h.value_or(1e-4);
  o.t_end = request.t_end.value_or(2.0);
  o.gains = load_gains(PaperSystem::beam, request.gains);
  if (request.gains == "paper" && !o.gains.certified)
    o.findings.push_back("the paper's gains L1, L2 fail the LMIs (4a)-(4b) of Theorem II.1 (" + o.gains.failure +
                         "): their convergence is observed, not certified");
  if (request.gains != "paper" && !o.gains.certified) o.findings.push_back("the given gains fail (4a)-(4b): " + o.gains.failure);

  const double omega = 2.0 * std::numbers::pi * beam.excitation_frequency_hz;
  PwlExperiment e{.plant = PwlSystem::from(beam.system()),
                  .gains = o.gains.L,
                  .validation_output = beam.C2,
                  .input = [beam](double t, VectorRef u) { u[0] = beam.input(t); },
                  .input_time_scale = 1.0 / omega,
                  .x0 = beam.x0,
                  .xhat0 = beam.xhat0,
                  .t_end = o.t_end,
                  .integration = request.integration,
                  .h = o.h};
  // Certified gains come with a bound on e'e; each sample is held to it (bound_holds), as the rotor's are.
  if (o.gains.certified) e.bound = o.gains.bound;
  o.result = run_pwl_experiment(e);
  if (o.gains.certified && !o.result.bound_holds) o.findings.push_back(bound_exceeded(o.result, request.integration, "(2)"));
  return o;
}

RotorOutcome run_rotor(const ObserveRequest& request) {
  request.validate();
  const PaperRotorObserver& model = paper_rotor_observer();
  const models::PaperRotor& rotor = model.rotor;
  RotorOutcome o;
  o.request = request;
  o.h = request.h.value_or(1e-3);
  o.t_end = request.t_end.value_or(10.0);
  o.gains = load_gains(PaperSystem::rotor, request.gains);
  const double loop_slope = model.loop.m[0];
  LureExperiment e{.plant = model.plant,
                   .L = o.gains.L.at(0),
                   .K = o.gains.K,
                   .input = Vector::Constant(1, rotor.input_voltage),
                   .x0 = rotor.x0,
                   .xhat0 = rotor.xhat0,
                   .t_end = o.t_end,
                   .integration = request.integration,
                   .h = o.h,
                   .record_every = std::max(1, static_cast<int>(std::lround(1e-3 / o.h)))};
  if (o.gains.certified) {
    const LureCertificate& c = o.gains.lure_certificate.value();
    e.bound = o.gains.bound;
    o.printed_rate = c.paper_eq12_rate;
    e.printed_bound = ExponentialBound{.prefactor = c.lambda_max_P / c.lambda_min_P, .rate = c.paper_eq12_rate,
                                       .formula = "(12) as printed: rate lambda_min(Q) / lambda_min(P)"};
    if (c.paper_eq12_rate > o.gains.bound.rate * (1.0 + 1e-9))
      o.findings.push_back(fmt::format(
          "(12) as printed uses lambda_min(P): rate {:.6g} 1/s, faster than the certified {:.6g} 1/s "
          "(lambda_min(Q) / lambda_max(P) or better, alpha); the bound here uses the certified rate",
          c.paper_eq12_rate, o.gains.bound.rate));
  } else {
    o.findings.push_back("the gains fail LMI (14) with the loop slope m = " + fmt::format("{:.6g}", loop_slope) + ": " +
                         o.gains.failure + " (no certified bound, bound_holds false)");
  }
  const MonotonicityReport paper_m = check_monotonicity(LoopTransformedMap(e.plant.map.component_ptr(0), rotor.loop_slope));
  if (!paper_m.monotone)
    o.findings.push_back(fmt::format(
        "the paper's m = {:g} leaves T_fl(v) - m v non-monotone (the law's steepest slope is {:.6g} at v = {:.4g}); "
        "the observer uses m = {:.6g}",
        rotor.loop_slope, model.loop.original.at(0).most_negative_slope, model.loop.original.at(0).at, loop_slope));
  o.result = run_lure_experiment(e);
  // Said where the findings are read, not only in the table: the certificate's bound does not
  // hold for this run.
  if (o.gains.certified && !o.result.bound_holds) o.findings.push_back(bound_exceeded(o.result, request.integration, "(10)"));
  if (o.result.printed_bound_exceeded)
    o.findings.push_back(fmt::format("e'e exceeds the printed (12) at t = {:.4g} s", o.result.printed_bound_first_exceeded_at));
  return o;
}

}  // namespace hysim::experiments
