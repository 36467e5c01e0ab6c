#include "hysim/runs/design_report.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "hysim/core/errors.hpp"
#include "hysim/experiments/paper_gains.hpp"
#include "hysim/models/paper_beam.hpp"
#include "hysim/models/paper_rotor.hpp"
#include "hysim/observers/lure_observer_design.hpp"
#include "hysim/observers/pwl_observer_design.hpp"

namespace hysim::runs {
namespace {

using nlohmann::json;


json matrix_rows(const Matrix& M) {
  json rows = json::array();
  for (Eigen::Index i = 0; i < M.rows(); ++i) {
    json row = json::array();
    for (Eigen::Index j = 0; j < M.cols(); ++j) row.push_back(M(i, j));
    rows.push_back(row);
  }
  return rows;
}

// A gain with one output column is written as a flat array, like the paper prints it.
json gain_array(const Matrix& L) {
  if (L.cols() != 1) return matrix_rows(L);
  json a = json::array();
  for (Eigen::Index i = 0; i < L.rows(); ++i) a.push_back(L(i, 0));
  return a;
}

json vector_array(const Vector& v) {
  json a = json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(v[i]);
  return a;
}

json solver_json(const SdpSummary& s) {
  return {{"status", std::string(to_string(s.status))}, {"message", s.message},
          {"csdp_return_code", s.csdp_return_code}, {"variables", s.variables_given},
          {"variables_after_equalities", s.variables_used}, {"blocks", s.blocks},
          {"dual_objective", s.dual_objective}, {"primal_objective", s.primal_objective}};
}

json bound_json(const ExponentialBound& b) { return {{"prefactor", b.prefactor}, {"rate", b.rate}, {"formula", b.formula}}; }

std::string flat(const Matrix& M) {
  std::vector<std::string> parts;
  for (Eigen::Index i = 0; i < M.size(); ++i) parts.push_back(fmt::format("{:.6g}", M.reshaped()(i)));
  return fmt::format("[{}]", fmt::join(parts, " "));
}

// What every design reports, PWL or Lur'e: how it was asked, its verdict, the bound, the solver
// and the scaling it worked in.
template <class Design, class Options>
json design_frame(const Design& d, const Options& options) {
  json out;
  out["mode"] = d.verification ? "verification" : "synthesis";
  out["objective"] = d.verification ? "verify" : std::string(to_string(d.objective));
  out["status"] = std::string(to_string(d.status));
  out["message"] = d.message;
  out["feasible"] = d.ok();
  out["bound"] = bound_json(d.bound);
  out["solve_time_s"] = d.solve_time_s;
  out["solver"] = solver_json(d.solver);
  out["scaling"] = {{"T", vector_array(d.state_scaling)}, {"omega", d.time_scaling},
                    {"kappa", options.conditioning_bound}, {"gain_bound", options.gain_bound}};
  return out;
}

}  // namespace

PwlDesignOptions pwl_design_options(const DesignRequest& args) {
  PwlDesignOptions options;
  options.objective = *design_objective_from_string(args.objective);
  if (args.mu) options.mu = *args.mu;
  if (args.kappa) options.conditioning_bound = *args.kappa;
  if (args.gain_bound) options.gain_bound = *args.gain_bound;
  options.sdp.print_solver_output = args.solver_output;
  if (const std::string bad = options.validate(); !bad.empty()) throw ArgumentError(bad);
  return options;
}

json pwl_design_json(const PwlObserverDesign& d, const PwlDesignOptions& options) {
  json out = design_frame(d, options);
  json gains = json::object();
  for (std::size_t j = 0; j < d.L.size(); ++j) gains[fmt::format("L{}", j + 1)] = gain_array(d.L[j]);
  out["gains"] = gains;
  json norms = json::object();
  for (std::size_t j = 0; j < d.gain_norms.size(); ++j) norms[fmt::format("L{}", j + 1)] = d.gain_norms[j];
  out["gain_norms"] = norms;
  const PwlCertificate& c = d.certificate;
  json cert = {{"P", matrix_rows(c.P)}, {"mu", c.mu}, {"lambda_min_P", c.lambda_min_P}, {"lambda_max_P", c.lambda_max_P},
               {"alpha", c.alpha}, {"passed", c.passed}, {"failure", c.failure}};
  json max_eig = json::object(), mu_limit = json::object();
  for (std::size_t k = 0; k < c.lmis.size(); ++k) {
    cert[fmt::format("lambda{}", k + 1)] = c.lmis[k].lambda;
    max_eig[c.lmis[k].name] = c.lmis[k].max_eigenvalue;
    mu_limit[c.lmis[k].name] = c.lmis[k].mu_limit;
  }
  cert["max_eig_lmi"] = max_eig;
  cert["lmi_scale"] = json::object();
  for (const auto& b : c.lmis) cert["lmi_scale"][b.name] = b.scale;
  cert["mu_limit"] = mu_limit;
  cert["closed_loop_abscissa"] = c.closed_loop_abscissa;
  out["certificate"] = cert;
  return out;
}

json lure_design_json(const LureObserverDesign& d, const LureDesignOptions& options) {
  json out = design_frame(d, options);
  out["gains"] = json::object();
  if (d.L.size() > 0) out["gains"] = {{"L", gain_array(d.L)}, {"K", gain_array(d.K)}};
  out["gain_norms"] = {{"L", d.gain_norm_L}, {"K", d.gain_norm_K}};
  const LureCertificate& c = d.certificate;
  out["certificate"] = {{"P", matrix_rows(c.P)},
                        {"nu", c.nu},
                        {"Q", matrix_rows(c.Q)},
                        {"lambda_min_P", c.lambda_min_P},
                        {"lambda_max_P", c.lambda_max_P},
                        {"lambda_min_Q", c.lambda_min_Q},
                        {"max_eig_lmi", {{"(14)", c.max_eig_lmi}}},
                        {"lmi_scale", {{"(14)", c.lmi_scale}}},
                        {"equality_residual", c.equality_residual},
                        {"closed_loop_abscissa", c.closed_loop_abscissa},
                        {"alpha", c.alpha},
                        {"paper_eq12_rate", c.paper_eq12_rate},
                        {"passed", c.passed},
                        {"failure", c.failure}};
  return out;
}

namespace {

DesignOutcome design_beam(const DesignRequest& args) {
  const models::PaperBeam beam = models::paper_beam();
  const BimodalPwlSystem system = beam.system();
  const PwlDesignOptions options = pwl_design_options(args);
  const PwlObserverDesign d = args.verify_paper ? verify_pwl_gains(PwlSystem::from(system), {beam.paper_L1, beam.paper_L2}, options)
                                                : design_pwl_observer(PwlSystem::from(system), options);
  DesignOutcome outcome;
  {
    json& out = outcome.json;
    out = pwl_design_json(d, options);
    out["system"] = "beam";
    out["paper_gains"] = {{"L1", gain_array(beam.paper_L1)}, {"L2", gain_array(beam.paper_L2)}};
    out["problem"] = {{"A1", matrix_rows(system.A1)}, {"A2", matrix_rows(system.A2)}, {"C", matrix_rows(system.C)},
                      {"H", vector_array(system.H)}, {"B", matrix_rows(system.B)}};
  }
  {
    auto text = std::back_inserter(outcome.text);
    fmt::format_to(text, "{}\n", d.brief_report());
    for (std::size_t j = 0; j < d.L.size(); ++j) fmt::format_to(text, "  L{} = {}\n", j + 1, flat(d.L[j]));
    fmt::format_to(text, "  paper: L1 = {}\n         L2 = {}\n", flat(beam.paper_L1), flat(beam.paper_L2));
    for (const auto& b : d.certificate.lmis)
      fmt::format_to(text, "  {}: lambda = {:.6g}, max eig = {:.3g} (scale {:.3g}), mu limit = {:.6g}\n", b.name, b.lambda, b.max_eigenvalue,
                 b.scale, b.mu_limit);
    if (d.bound.rate > 0.0) fmt::format_to(text, "  bound: e'e(t) <= {:.4g} e'e(0) exp(-{:.4g} t)\n", d.bound.prefactor, d.bound.rate);
  }
  outcome.feasible = d.ok();
  return outcome;
}

DesignOutcome design_rotor(const DesignRequest& args) {
  const models::PaperRotor rotor = models::paper_rotor();
  const LureSystem system = rotor.system();
  // The friction law's own steepest descent decides the loop transformation, not the paper's
  // m = -0.02: with that m the transformed law is still not monotone, and Theorem II.2 needs it.
  LureDesignOptions options = experiments::paper_rotor_observer().design_options();
  const double law_slope = options.map_min_slope.value();
  const double m_used = args.loop_slope == "paper" ? rotor.loop_slope : options.loop_slope;
  const bool paper_m_monotone = law_slope - rotor.loop_slope >= -1e-9;
  options.objective = *design_objective_from_string(args.objective);
  options.loop_slope = m_used;
  if (args.nu) options.nu = *args.nu;
  if (args.kappa) options.conditioning_bound = *args.kappa;
  if (args.gain_bound) options.gain_bound = *args.gain_bound;
  options.sdp.print_solver_output = args.solver_output;
  if (const std::string bad = options.validate(); !bad.empty()) throw ArgumentError(bad);
  const LureObserverDesign d =
      args.verify_paper ? verify_lure_gains(system, rotor.paper_L, rotor.paper_K, options) : design_lure_observer(system, options);
  DesignOutcome outcome;
  {
    json& out = outcome.json;
    out = lure_design_json(d, options);
    out["system"] = "rotor";
    out["paper_gains"] = {{"L", gain_array(rotor.paper_L)}, {"K", gain_array(rotor.paper_K)}};
    out["problem"] = {{"A", matrix_rows(system.A)}, {"A_tilde", matrix_rows(d.A_tilde)}, {"C", matrix_rows(system.C)},
                      {"G", matrix_rows(system.G)}, {"H", matrix_rows(system.H)}, {"B", matrix_rows(system.B)}, {"m", m_used}};
    out["monotonicity"] = {{"law_most_negative_slope", law_slope},
                           {"at", experiments::paper_rotor_observer().loop.original.at(0).at},
                           {"paper_m", rotor.loop_slope},
                           {"paper_m_makes_monotone", paper_m_monotone},
                           {"m_used", m_used}};
  }
  {
    auto text = std::back_inserter(outcome.text);
    fmt::format_to(text, "friction law (18): most negative slope {:.6g} at |v| = {:.4g} rad/s; the paper's m = {} {}; m used: {:.7g}\n",
               law_slope, std::abs(experiments::paper_rotor_observer().loop.original.at(0).at), rotor.loop_slope,
               paper_m_monotone ? "makes it monotone" : "does NOT make it monotone", m_used);
    fmt::format_to(text, "{}\n", d.brief_report());
    if (d.L.size() > 0) fmt::format_to(text, "  L = {}, K = {}\n", flat(d.L), flat(d.K));
    fmt::format_to(text, "  paper: L = {}, K = {}\n", flat(rotor.paper_L), flat(rotor.paper_K));
    fmt::format_to(text, "  (14): max eig = {:.3g} (scale {:.3g}), lambda_min(Q) = {:.6g}, equality residual = {:.3g}\n", d.certificate.max_eig_lmi,
               d.certificate.lmi_scale, d.certificate.lambda_min_Q, d.certificate.equality_residual);
    if (d.bound.rate > 0.0)
      fmt::format_to(text, "  bound: e'e(t) <= {:.4g} e'e(0) exp(-{:.4g} t)   [(12) as printed would claim rate {:.4g}]\n", d.bound.prefactor,
                 d.bound.rate, d.certificate.paper_eq12_rate);
  }
  outcome.feasible = d.ok();
  return outcome;
}

}  // namespace

DesignOutcome design_observer(DesignRequest request) {
  if (request.system != "beam" && request.system != "rotor")
    throw ArgumentError(fmt::format("system '{}' is neither beam nor rotor", request.system));
  if (request.system == "beam" && request.nu) throw ArgumentError("beam: --nu belongs to the rotor; the beam's LMIs (4) use --mu");
  if (request.system == "rotor" && request.mu) throw ArgumentError("rotor: --mu belongs to the beam; the rotor's LMI (14) uses --nu");
  if (request.mu && request.nu) throw ArgumentError("--mu and --nu exclude each other");
  if (request.objective != "decay" && request.objective != "mu" && request.objective != "nu" && request.objective != "gain" &&
      request.objective != "feasible")
    throw ArgumentError(fmt::format("--objective: '{}' is not one of decay, mu, nu, gain, feasible", request.objective));
  if (request.loop_slope != "exact" && request.loop_slope != "paper")
    throw ArgumentError(fmt::format("--loop-slope: '{}' is neither exact nor paper", request.loop_slope));
  const bool fixed = request.mu || request.nu;
  if (fixed && !request.objective_given) request.objective = "gain";  // a given mu/nu is a constraint, so minimise the gain
  if (fixed && (request.objective == "decay" || request.objective == "mu" || request.objective == "nu"))
    throw ArgumentError(fmt::format("--objective {} maximises the decay, so --mu/--nu cannot fix it; use --objective gain or feasible",
                                    request.objective));
  if (request.verify_paper && request.objective_given)
    throw ArgumentError("--verify-paper checks the paper's gains (largest mu/nu); it takes no --objective");
  return request.system == "beam" ? design_beam(request) : design_rotor(request);
}

}  // namespace hysim::runs
