#include "paper_experiments.hpp"

#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <numbers>
#include <ostream>

#include "hysim/core/errors.hpp"
#include "hysim/core/set_valued/loop_transformation.hpp"
#include "hysim/core/set_valued/monotonicity.hpp"
#include "hysim/core/set_valued/stribeck_friction.hpp"
#include "hysim/models/paper_beam.hpp"
#include "hysim/models/paper_rotor.hpp"
#include "hysim/observers/lure_observer_design.hpp"
#include "hysim/observers/pwl_observer_design.hpp"
#include "output_file.hpp"

namespace hysim::cli {
namespace {

using nlohmann::json;

json read_gains_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ArgumentError(fmt::format("--gains: cannot read '{}' (give paper, designed or a JSON file)", path));
  json j;
  try {
    in >> j;
  } catch (const std::exception& e) {
    throw ArgumentError(fmt::format("--gains: '{}' is not valid JSON: {}", path, e.what()));
  }
  // Accept the output of `hysim design ... --json` (gains under "gains") or the gains at top level.
  if (j.is_object() && j.contains("gains") && j["gains"].is_object()) return j["gains"];
  if (!j.is_object()) throw ArgumentError(fmt::format("--gains: '{}' must hold a JSON object", path));
  return j;
}

// A gain given as [l1, ..., ln] (one column) or as rows [[...], ...]; must be rows x cols.
Matrix gain_from_json(const json& j, const std::string& name, int rows, int cols) {
  if (!j.contains(name)) throw ArgumentError(fmt::format("--gains: the file has no gain '{}'", name));
  const json& g = j[name];
  if (!g.is_array()) throw ArgumentError(fmt::format("--gains: gain '{}' is not an array", name));
  Matrix M(rows, cols);
  const bool flat = cols == 1 && (g.empty() || !g.front().is_array());
  if (flat) {
    if (static_cast<int>(g.size()) != rows)
      throw ArgumentError(fmt::format("--gains: gain '{}' has {} entries, expected {}x{}", name, g.size(), rows, cols));
    for (int i = 0; i < rows; ++i) {
      if (!g[static_cast<std::size_t>(i)].is_number())
        throw ArgumentError(fmt::format("--gains: gain '{}' entry {} is not a number", name, i));
      M(i, 0) = g[static_cast<std::size_t>(i)].get<double>();
    }
  } else {
    if (static_cast<int>(g.size()) != rows)
      throw ArgumentError(fmt::format("--gains: gain '{}' has {} rows, expected {}x{}", name, g.size(), rows, cols));
    for (int i = 0; i < rows; ++i) {
      const json& row = g[static_cast<std::size_t>(i)];
      if (!row.is_array() || static_cast<int>(row.size()) != cols)
        throw ArgumentError(fmt::format("--gains: gain '{}' row {} does not have {} entries", name, i, cols));
      for (int c = 0; c < cols; ++c) {
        if (!row[static_cast<std::size_t>(c)].is_number())
          throw ArgumentError(fmt::format("--gains: gain '{}' entry ({}, {}) is not a number", name, i, c));
        M(i, c) = row[static_cast<std::size_t>(c)].get<double>();
      }
    }
  }
  if (!M.allFinite()) throw ArgumentError(fmt::format("--gains: gain '{}' has a non-finite entry", name));
  return M;
}

json vector_json(const Vector& v) {
  json a = json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(v[i]);
  return a;
}

json error_norms_at(const std::vector<double>& t, const std::vector<double>& ee) {
  json out = json::object();
  for (const char* label : {"1", "2", "3.7", "5", "10"}) {
    const double at = std::stod(label);
    const double last_step = t.size() > 1 ? t[t.size() - 1] - t[t.size() - 2] : 0.0;
    if (t.empty() || at > t.back() + last_step + 1e-12) continue;  // a horizon not a multiple of h ends early
    std::size_t best = 0;
    for (std::size_t i = 1; i < t.size(); ++i)
      if (std::abs(t[i] - at) < std::abs(t[best] - at)) best = i;
    out[label] = ee[best];
  }
  return out;
}

std::string mode_word(Coupling c) { return std::string(to_string(c)); }

}  // namespace

void validate(const ObserveRequest& r) {
  if (r.system != "beam" && r.system != "rotor")
    throw ArgumentError(fmt::format("unknown system '{}' (systems: beam, rotor)", r.system));
  if (r.h && (!std::isfinite(*r.h) || *r.h <= 0.0)) throw ArgumentError(fmt::format("--h must be > 0, got {}", *r.h));
  if (r.t_end && (!std::isfinite(*r.t_end) || *r.t_end <= 0.0))
    throw ArgumentError(fmt::format("--t-end must be > 0, got {}", *r.t_end));
  if (r.h && r.t_end && *r.h > *r.t_end) throw ArgumentError("--h is longer than --t-end");
}

BeamOutcome run_beam(const ObserveRequest& request) {
  validate(request);
  const models::PaperBeam beam = models::paper_beam();
  const BimodalPwlSystem system = beam.system();
  BeamOutcome o;
  o.request = request;
  o.h = request.h.value_or(1e-4);
  o.t_end = request.t_end.value_or(2.0);
  const int n = static_cast<int>(system.A1.rows()), p = static_cast<int>(system.C.rows());
  if (request.gains == "paper") {
    o.gains = {beam.paper_L1, beam.paper_L2};
  } else if (request.gains == "designed") {
    const PwlObserverDesign d = design_pwl_observer(system);
    if (!d.ok()) throw std::runtime_error("the beam's observer design failed: " + d.message);
    o.gains = d.L;
  } else {
    const json j = read_gains_file(request.gains);
    o.gains = {gain_from_json(j, "L1", n, p), gain_from_json(j, "L2", n, p)};
  }
  const PwlObserverDesign check = verify_pwl_gains(system, o.gains);
  o.gains_certified = check.ok();
  o.certificate_message = check.message;
  if (request.gains == "paper" && !check.ok())
    o.findings.push_back("the paper's gains L1, L2 fail the LMIs (4a)-(4b) of Theorem II.1 (" + check.message +
                         "): their convergence is observed, not certified");
  if (request.gains != "paper" && !check.ok())
    o.findings.push_back("the given gains fail (4a)-(4b): " + check.message);

  const double omega = 2.0 * std::numbers::pi * beam.excitation_frequency_hz;
  PwlExperiment e{.plant = PwlSystem::from(system),
                  .gains = o.gains,
                  .validation_output = beam.C2,
                  .input = [beam](double t, VectorRef u) { u[0] = beam.input(t); },
                  .input_time_scale = 1.0 / omega,
                  .x0 = beam.x0,
                  .xhat0 = beam.xhat0,
                  .t_end = o.t_end,
                  .coupling = request.coupling,
                  .h = o.h};
  o.result = run_pwl_experiment(e);
  return o;
}

RotorOutcome run_rotor(const ObserveRequest& request) {
  validate(request);
  const models::PaperRotor rotor = models::paper_rotor();
  const LureSystem system = rotor.system();
  const StribeckFriction friction(rotor.friction());
  const DiagonalMap map{friction};
  RotorOutcome o;
  o.request = request;
  o.h = request.h.value_or(1e-3);
  o.t_end = request.t_end.value_or(10.0);
  const LoopTransformation loop = loop_transform(system, map);
  const double law_slope = loop.original.at(0).most_negative_slope;
  LureDesignOptions options;
  options.loop_slope = loop.m[0];
  options.map_min_slope = law_slope;
  if (request.gains == "paper") {
    o.L = rotor.paper_L;
    o.K = rotor.paper_K;
  } else if (request.gains == "designed") {
    const LureObserverDesign d = design_lure_observer(system, options);
    if (!d.ok()) throw std::runtime_error("the rotor's observer design failed: " + d.message);
    o.L = d.L;
    o.K = d.K;
  } else {
    const json j = read_gains_file(request.gains);
    o.L = gain_from_json(j, "L", system.state_dim(), system.output_dim());
    o.K = gain_from_json(j, "K", system.multiplier_dim(), system.output_dim());
  }
  const LureObserverDesign check = verify_lure_gains(system, o.L, o.K, options);
  o.gains_certified = check.ok();
  LureExperiment e{.plant = system,
                   .map = map,
                   .L = o.L,
                   .K = o.K,
                   .input = Vector::Constant(1, rotor.input_voltage),
                   .x0 = rotor.x0,
                   .xhat0 = rotor.xhat0,
                   .t_end = o.t_end,
                   .coupling = request.coupling,
                   .h = o.h,
                   .record_every = std::max(1, static_cast<int>(std::lround(1e-3 / o.h)))};
  if (check.ok()) {
    const LureCertificate& c = check.certificate;
    e.bound = check.bound;
    o.certified_rate = check.bound.rate;
    o.prefactor = check.bound.prefactor;
    o.printed_rate = c.paper_eq12_rate;
    e.printed_bound = ExponentialBound{.prefactor = c.lambda_max_P / c.lambda_min_P, .rate = c.paper_eq12_rate,
                                       .formula = "(12) as printed: rate lambda_min(Q) / lambda_min(P)"};
    if (c.paper_eq12_rate > check.bound.rate * (1.0 + 1e-9))
      o.findings.push_back(fmt::format(
          "(12) as printed uses lambda_min(P): rate {:.6g} 1/s, faster than the certified {:.6g} 1/s "
          "(lambda_min(Q) / lambda_max(P) or better, alpha); the bound here uses the certified rate",
          c.paper_eq12_rate, check.bound.rate));
  } else {
    o.findings.push_back("the gains fail LMI (14) with the loop slope m = " + fmt::format("{:.6g}", loop.m[0]) + ": " +
                         check.message + " (no certified bound, bound_holds false)");
  }
  const MonotonicityReport paper_m = check_monotonicity(LoopTransformedMap(map.component_ptr(0), rotor.loop_slope));
  if (!paper_m.monotone)
    o.findings.push_back(fmt::format(
        "the paper's m = {:g} leaves T_fl(v) - m v non-monotone (the law's steepest slope is {:.6g} at v = {:.4g}); "
        "the observer uses m = {:.6g}",
        rotor.loop_slope, law_slope, loop.original.at(0).at, loop.m[0]));
  o.result = run_lure_experiment(e);
  if (check.ok() && !o.result.bound_holds) {
    // Said where the findings are read, not only in the table: the certificate's bound does not
    // hold for this run. It certifies the continuous observer (10); a sampled one holds (u, y)
    // between samples, which (14) does not cover.
    double first_above = -1.0;
    for (std::size_t k = 0; k < o.result.t.size() && first_above < 0.0; ++k)
      if (o.result.error_norm_sq[k] > o.result.bound[k]) first_above = o.result.t[k];
    o.findings.push_back(fmt::format(
        "e'e exceeds the certified bound (from t = {:.4g} s, largest ratio {:.3g}){}", first_above,
        o.result.max_bound_ratio,
        request.coupling == Coupling::sampled ? ": the certificate covers the continuous observer (10), not one that holds "
                                                "(u, y) between samples"
                                              : ""));
  }
  if (o.result.printed_bound_exceeded)
    o.findings.push_back(fmt::format("e'e exceeds the printed (12) at t = {:.4g} s", o.result.printed_bound_first_exceeded_at));
  return o;
}

json beam_json(const BeamOutcome& o) {
  const PwlExperimentResult& r = o.result;
  json modes = json::object();
  for (const auto& [name, seconds] : r.mode_time_s) modes[name] = seconds;
  std::vector<double> ee;
  for (std::size_t i = 0; i < r.t.size(); ++i) ee.push_back((r.x[i] - r.xhat[i]).squaredNorm());
  return {{"system", "beam"},
          {"mode", mode_word(o.request.coupling)},
          {"h", o.h},
          {"t_end", o.t_end},
          {"gains", o.request.gains},
          {"gains_certified", o.gains_certified},
          {"settling_time_s", r.settling_time_s},
          {"settling_time_definition", "last time |e_o| = |yhat2 - y2| exceeds 1 % of its peak over the run"},
          {"error_norm_sq_at", error_norms_at(r.t, ee)},
          {"mode_time_s", modes},
          {"plant_switches", r.plant_switches},
          {"observer_switches", r.observer_switches},
          {"first_plant_switch_s", r.plant_switch_times.empty() ? json(nullptr) : json(r.plant_switch_times.front())},
          {"first_observer_switch_s",
           r.observer_switch_times.empty() ? json(nullptr) : json(r.observer_switch_times.front())},
          {"final_abs_e_o", r.e_o.empty() ? 0.0 : std::abs(r.e_o.back())},
          {"wall_time_s", r.wall_time_s},
          {"solver", r.solver_report},
          {"findings", o.findings}};
}

json rotor_json(const RotorOutcome& o) {
  const LureExperimentResult& r = o.result;
  const StickSlipCycle& c = r.stick_slip;
  json cycle = {{"complete", c.complete},
                {"period_s", c.complete ? json(c.period_s) : json(nullptr)},
                {"stick_duration_s", c.complete ? json(c.stick_duration_s) : json(nullptr)},
                {"stick_entries_s", c.stick_entries},
                {"stick_exits_s", c.stick_exits}};
  json gains = {{"L", vector_json(o.L.col(0))}, {"K", vector_json(o.K.col(0))}};
  return {{"system", "rotor"},
          {"mode", mode_word(o.request.coupling)},
          {"h", o.h},
          {"t_end", o.t_end},
          {"gains", o.request.gains},
          {"gain_values", gains},
          {"gains_certified", o.gains_certified},
          {"loop_slope", r.loop_slope},
          {"error_norm_sq_at", error_norms_at(r.t, r.error_norm_sq)},
          {"bound_holds", r.bound_holds},
          {"max_error_to_bound_ratio", r.max_bound_ratio},
          {"bound", {{"prefactor", o.prefactor}, {"rate", o.certified_rate}}},
          {"printed_eq12_rate", o.printed_rate},
          {"printed_eq12_exceeded", r.printed_bound_exceeded},
          {"stick_slip", cycle},
          {"plant_switches", r.plant_switches},
          {"observer_switches", r.observer_switches},
          {"wall_time_s", r.wall_time_s},
          {"solver", r.solver_report},
          {"findings", o.findings}};
}

void write_beam_csv(const std::string& path, const BeamOutcome& o) {
  OutputFile file("--out", path);
  file.commit([&](std::ostream& out) {
    const PwlExperimentResult& r = o.result;
    out << "t,y2,yhat2,e_o,q_mid,qhat_mid,error_mode\n";
    for (std::size_t i = 0; i < r.t.size(); ++i)
      out << fmt::format("{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{}\n", r.t[i], r.y_validation[i], r.yhat_validation[i],
                         r.e_o[i], r.x[i][0], r.xhat[i][0], r.error_mode[i]);
  });
}

void write_rotor_csv(const std::string& path, const RotorOutcome& o) {
  OutputFile file("--out", path);
  file.commit([&](std::ostream& out) {
    const LureExperimentResult& r = o.result;
    const Eigen::Index n = r.x.empty() ? 0 : r.x.front().size();
    out << "t";
    for (Eigen::Index k = 1; k <= n; ++k) out << ",x" << k;
    for (Eigen::Index k = 1; k <= n; ++k) out << ",xhat" << k;
    out << ",ete,bound\n";
    for (std::size_t i = 0; i < r.t.size(); ++i) {
      out << fmt::format("{:.9g}", r.t[i]);
      for (Eigen::Index k = 0; k < n; ++k) out << fmt::format(",{:.9g}", r.x[i][k]);
      for (Eigen::Index k = 0; k < n; ++k) out << fmt::format(",{:.9g}", r.xhat[i][k]);
      out << fmt::format(",{:.9g},{:.9g}\n", r.error_norm_sq[i], r.bound[i]);
    }
  });
}

}  // namespace hysim::cli
