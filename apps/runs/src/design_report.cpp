#include "hysim/runs/design_report.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "hysim/core/errors.hpp"
#include "hysim/experiments/paper_gains.hpp"
#include "hysim/models/fe_beam.hpp"
#include "hysim/models/paper_beam.hpp"
#include "hysim/models/paper_rotor.hpp"
#include "hysim/observers/lure_observer_design.hpp"
#include "hysim/observers/pwl_circle_design.hpp"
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

json circle_design_json(const CircleObserverDesign& d, const CircleDesignOptions& options) {
  json out = pwl_design_json(d.design, PwlDesignOptions{});
  out.erase("solver");
  out["scaling"].erase("kappa");
  out["scaling"].erase("gain_bound");
  out["method"] = "circle criterion (Hamiltonian test, Riccati equations), common gain L1 = L2";
  out["gain_weight"] = options.gain_weight;
  out["gain_weight_used"] = d.gain_weight_used;
  out["target_alpha"] = options.target_alpha;
  out["alpha_bracket"] = {{"feasible", d.search.alpha_feasible}, {"infeasible", d.search.alpha_infeasible},
                          {"infeasible_because", d.search.upper_reason}};
  out["hamiltonian_tests"] = d.search.hamiltonian_tests;
  out["riccati_residual"] = d.search.riccati_residual;
  out["synthesis_alpha"] = d.synthesis_alpha;
  out["times_s"] = {{"total", d.design.solve_time_s}, {"synthesis", d.synthesis_time_s},
                    {"certificate", d.certification_time_s}, {"re_check", d.check_time_s}};
  out["basis"] = d.basis.size() ? "eigen-basis of the error dynamics (the certificate is of the plant in z = V^-1 x)"
                                : "the plant's own coordinates";
  out["basis_condition"] = d.basis_condition;
  out["similarity_residual"] = d.similarity_residual;
  return out;
}

json circle_certificate_matrices(const PwlSystem& plant, const CircleObserverDesign& d) {
  // The matrices P certifies: the plant's, or with a basis V those of in_basis(plant, V) and V^-1 L.
  const bool in_eigen_basis = d.basis.size() > 0;
  const PwlSystem certified = in_eigen_basis ? in_basis(plant, d.basis) : plant;
  const Matrix L = d.design.L.empty() ? Matrix() : d.design.L.front();
  const Matrix gain = in_eigen_basis && L.size() ? Matrix(d.basis.partialPivLu().solve(L)) : L;
  return {{"A1", matrix_rows(certified.A[0])},
          {"A2", matrix_rows(certified.A[1])},
          {"C", matrix_rows(certified.C)},
          {"H", vector_array(certified.boundaries.front().H)},
          {"L", gain_array(gain)},
          {"V", in_eigen_basis ? matrix_rows(d.basis) : json(nullptr)},
          {"plant_coordinates",
           {{"A1", matrix_rows(plant.A[0])}, {"A2", matrix_rows(plant.A[1])}, {"C", matrix_rows(plant.C)},
            {"H", vector_array(plant.boundaries.front().H)}, {"L", gain_array(L)}}},
          {"P", matrix_rows(d.design.certificate.P)},
          {"lambda", d.design.certificate.lmis.empty() ? 0.0 : d.design.certificate.lmis.front().lambda},
          {"alpha", d.design.certificate.alpha},
          {"passed", d.design.certificate.passed},
          {"how_to_check",
           "A1, A2, C, H, L are those P certifies (with V: x = V z, A' = V^-1 A V, C' = C V, H' = V^T H, L' = V^-1 L; "
           "plant_coordinates holds the originals); with A_a - A_b = d H^T: [(A_b - L C)^T P + P (A_b - L C) + alpha P, "
           "P d + lambda H / 2; (P d + lambda H / 2)^T, -lambda] <= 0 for (a, b) = (1, 2) and (2, 1), and P > 0"}};
}

DesignOutcome design_fe_beam(const DesignRequest& request) {
  if (request.objective_given || request.mu || request.nu || request.kappa || request.gain_bound || request.verify_paper ||
      request.solver_output || request.loop_slope != "exact")
    throw ArgumentError("fe-beam: the circle-criterion design takes --modes or --full [--physical], --gain-weight, --target-alpha and --compare-sdp "
                        "(--objective, --mu, --nu, --kappa, --gain-bound, --verify-paper, --solver-output and --loop-slope "
                        "belong to beam and rotor)");
  if (request.modes && request.full) throw ArgumentError("fe-beam: --modes and --full exclude each other");
  if (request.physical && !request.full)
    throw ArgumentError("fe-beam: --physical is the full-order model in its physical coordinates; it needs --full (a reduction is modal)");
  const models::FeBeam beam = models::fe_beam();
  const int modes = request.full ? beam.dof() : request.modes.value_or(24);
  if (modes < 1 || modes > beam.dof())
    throw ArgumentError(fmt::format("fe-beam: --modes {} is outside 1..{} (the beam's degrees of freedom)", modes, beam.dof()));
  CircleDesignOptions options;
  if (request.gain_weight) options.gain_weight = *request.gain_weight;
  if (request.target_alpha) options.target_alpha = *request.target_alpha;
  if (const std::string bad = options.validate(); !bad.empty()) throw ArgumentError(bad);
  // CSDP grows as n^3.9: 190 s at 48 states, about 1e5 s and a 5 GB Schur complement at 224.
  if (request.compare_sdp && 2 * modes > 48)
    throw ArgumentError(fmt::format("fe-beam: --compare-sdp runs CSDP, which would take hours at {} states; it is limited to 48 states "
                                    "(--modes 24 or fewer)",
                                    2 * modes));
  const PwlSystem plant = PwlSystem::from(request.physical ? beam.system() : beam.modal_reduction(modes));
  const CircleObserverDesign d = design_pwl_observer_circle(plant, options);

  DesignOutcome out;
  out.json = circle_design_json(d, options);
  out.json["system"] = "fe-beam";
  out.json["modes"] = modes;
  out.json["states"] = plant.state_dim();
  out.json["model"] = request.physical        ? "the full-order model in its physical coordinates (w, theta per node; velocities)"
                      : modes == beam.dof() ? "the full-order model in its mass-normalised modal basis (all modes, no truncation)"
                                            : "modal reduction to the first free modes";
  out.feasible = d.ok();
  std::string text = fmt::format("fe-beam, {} modes ({} states{}): {}\n", modes, plant.state_dim(),
                                 request.physical        ? ", full order in physical coordinates"
                                 : modes == beam.dof() ? ", full order in its modal basis"
                                                       : "",
                                 d.brief_report());
  if (request.compare_sdp) {
    const PwlObserverDesign v = d.design.L.empty() ? PwlObserverDesign{} : verify_pwl_gains_rate(plant, d.design.L, PwlDesignOptions{});
    const double a = d.design.certificate.alpha, b = v.certificate.alpha;
    out.json["sdp_comparison"] = {{"status", std::string(to_string(v.status))},
                                  {"message", v.message},
                                  {"alpha", b},
                                  {"solve_time_s", v.solve_time_s},
                                  {"relative_difference", v.ok() && d.ok() ? (a - b) / b : 0.0},
                                  {"same_verdict", v.ok() == d.ok()}};
    text += fmt::format("CSDP, same gain: {}\n", v.brief_report());
  }
  out.text = text;
  out.certificate_matrices = circle_certificate_matrices(plant, d);
  out.certificate_matrices["system"] = "fe-beam";
  out.certificate_matrices["modes"] = modes;
  return out;
}

DesignOutcome design_observer(DesignRequest request) {
  if (request.system == "fe-beam") return design_fe_beam(request);
  if (request.system != "beam" && request.system != "rotor")
    throw ArgumentError(fmt::format("system '{}' is neither beam, rotor nor fe-beam", request.system));
  if (request.modes || request.full || request.physical || request.gain_weight || request.target_alpha || request.compare_sdp)
    throw ArgumentError(
        fmt::format("{}: --modes, --full, --physical, --gain-weight, --target-alpha and --compare-sdp belong to fe-beam", request.system));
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
