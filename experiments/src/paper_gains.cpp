// The paper's observer gains and the one gains-file reader (paper_gains.hpp).
#include "hysim/experiments/paper_gains.hpp"

#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "hysim/core/errors.hpp"
#include "hysim/core/set_valued/stribeck_friction.hpp"
#include "hysim/models/paper_beam.hpp"
#include "hysim/observers/pwl_observer_design.hpp"

namespace hysim::experiments {
namespace {

using nlohmann::json;

const json& key(const json& j, const std::string& name, const std::string& source) {
  if (!j.is_object() || !j.contains(name))
    throw ArgumentError(fmt::format("{}: no \"{}\" (is it `hysim design ... --json` output?)", source, name));
  return j.at(name);
}

double number(const json& j, const std::string& name, const std::string& source) {
  const json& v = key(j, name, source);
  if (!v.is_number()) throw ArgumentError(fmt::format("{}: \"{}\" is not a number", source, name));
  return v.get<double>();
}

// A gain column of `rows` entries: a flat array or rows of one entry each.
Matrix gain_column(const json& gains, const std::string& name, Eigen::Index rows, const std::string& source) {
  if (!gains.contains(name)) throw ArgumentError(fmt::format("{}: the file has no gain '{}'", source, name));
  const json& g = gains.at(name);
  if (!g.is_array()) throw ArgumentError(fmt::format("{}: gain '{}' is not an array", source, name));
  if (static_cast<Eigen::Index>(g.size()) != rows)
    throw ArgumentError(fmt::format("{}: gain '{}' has {} entries, expected {}x1", source, name, g.size(), rows));
  Matrix m(rows, 1);
  for (std::size_t i = 0; i < g.size(); ++i) {
    const json& v = g[i].is_array() && g[i].size() == 1 ? g[i][0] : g[i];
    if (!v.is_number()) throw ArgumentError(fmt::format("{}: gain '{}' entry {} is not a number", source, name, i));
    m(static_cast<Eigen::Index>(i), 0) = v.get<double>();
  }
  if (!m.allFinite()) throw ArgumentError(fmt::format("{}: gain '{}' has a non-finite entry", source, name));
  return m;
}

Matrix square_matrix(const json& j, const std::string& what, Eigen::Index n, const std::string& source) {
  if (!j.is_array() || static_cast<Eigen::Index>(j.size()) != n)
    throw ArgumentError(fmt::format("{}: {} is not {}x{}", source, what, n, n));
  Matrix m(n, n);
  for (std::size_t r = 0; r < j.size(); ++r) {
    if (!j[r].is_array() || static_cast<Eigen::Index>(j[r].size()) != n)
      throw ArgumentError(fmt::format("{}: {} is not {}x{}", source, what, n, n));
    for (std::size_t c = 0; c < j[r].size(); ++c) {
      if (!j[r][c].is_number()) throw ArgumentError(fmt::format("{}: {}[{}][{}] is not a number", source, what, r, c));
      m(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) = j[r][c].get<double>();
    }
  }
  return m;
}

ObserverGains beam_gains_from_json(const json& j, const json& gains, const std::string& source) {
  const models::PaperBeam beam = models::paper_beam();
  const Eigen::Index n = beam.system().A1.rows();
  std::vector<Matrix> L{gain_column(gains, "L1", n, source), gain_column(gains, "L2", n, source)};
  if (!j.contains("certificate")) return observer_gains(verify_pwl_gains(PwlSystem::from(beam.system()), L), source);
  const json& cert = j.at("certificate");
  const Matrix P = square_matrix(key(cert, "P", source), "certificate.P", n, source);
  const std::vector<double> lambdas{number(cert, "lambda1", source), number(cert, "lambda2", source)};
  const PwlCertificate c = check_pwl_certificate(PwlSystem::from(beam.system()), L, P, lambdas, number(cert, "mu", source));
  ObserverGains g;
  g.source = source;
  g.certificate_given = true;
  g.L = std::move(L);
  g.certified = c.passed;
  g.parameter = c.mu;
  g.bound = pwl_error_bound(c);
  g.failure = c.passed ? "" : c.failure;
  g.certificate = c.passed ? fmt::format("certificate re-checked from the model: mu = {:.4g}, alpha = {:.4g} 1/s", c.mu, c.alpha)
                           : "certificate FAILS the re-check: " + c.failure;
  return g;
}

ObserverGains rotor_gains_from_json(const json& j, const json& gains, const std::string& source) {
  const PaperRotorObserver& r = paper_rotor_observer();
  const Matrix L = gain_column(gains, "L", r.plant.state_dim(), source);
  const Matrix K = gain_column(gains, "K", r.plant.multiplier_dim(), source);
  if (!j.contains("certificate"))
    return observer_gains(verify_lure_gains(r.plant.system, L, K, r.design_options()), source);
  const json& cert = j.at("certificate");
  const Matrix P = square_matrix(key(cert, "P", source), "certificate.P", r.plant.state_dim(), source);
  const double m = j.contains("problem") ? number(j.at("problem"), "m", source) : r.loop.m[0];
  const LureCertificate c = check_lure_certificate(r.plant.system, m, L, K, P, number(cert, "nu", source));
  ObserverGains g;
  g.source = source;
  g.certificate_given = true;
  g.L = {L};
  g.K = K;
  g.certified = c.passed;
  g.parameter = c.nu;
  g.bound = lure_error_bound(c);
  g.failure = c.passed ? "" : c.failure;
  g.certificate = c.passed ? fmt::format("certificate re-checked from the model: nu = {:.4g}, alpha = {:.4g} 1/s", c.nu, c.alpha)
                           : "certificate FAILS the re-check: " + c.failure;
  if (c.passed && std::abs(m - r.loop.m[0]) > 1e-9 * std::max(1.0, std::abs(m))) {
    g.certified = false;
    g.failure = fmt::format("the certificate holds for m = {}, but the observer uses the friction law's exact slope m = {}", m,
                            r.loop.m[0]);
    g.certificate = "certificate FAILS the re-check: " + g.failure;
  }
  if (g.certified) g.lure_certificate = c;
  return g;
}

}  // namespace

ObserverGains observer_gains(const PwlObserverDesign& d, std::string source) {
  ObserverGains g;
  g.source = std::move(source);
  g.L = d.L;
  g.certified = d.ok() && d.certificate.passed;
  g.failure = g.certified ? "" : d.message.empty() ? d.certificate.failure : d.message;
  g.certificate = g.certified ? fmt::format("certified: mu = {:.4g}, alpha = {:.4g} 1/s", d.certificate.mu, d.certificate.alpha)
                              : fmt::format("NOT certified: {} {}", to_string(d.status), g.failure);
  g.bound = d.bound;
  g.parameter = d.certificate.mu;
  return g;
}

ObserverGains observer_gains(const LureObserverDesign& d, std::string source) {
  ObserverGains g;
  g.source = std::move(source);
  if (d.L.size() > 0) g.L = {d.L};
  g.K = d.K;
  g.certified = d.ok() && d.certificate.passed;
  g.failure = g.certified ? "" : d.message.empty() ? d.certificate.failure : d.message;
  g.certificate = g.certified ? fmt::format("certified: nu = {:.4g}, alpha = {:.4g} 1/s", d.certificate.nu, d.certificate.alpha)
                              : fmt::format("NOT certified: {} {}", to_string(d.status), g.failure);
  g.bound = d.bound;
  g.parameter = d.certificate.nu;
  if (g.certified) g.lure_certificate = d.certificate;
  return g;
}

PaperSystem paper_system_from_string(std::string_view text) {
  if (text == "beam") return PaperSystem::beam;
  if (text == "rotor") return PaperSystem::rotor;
  throw ArgumentError(fmt::format("unknown system '{}' (systems: beam, rotor)", text));
}

std::string_view to_string(PaperSystem system) { return system == PaperSystem::beam ? "beam" : "rotor"; }

LureDesignOptions PaperRotorObserver::design_options() const {
  return LureDesignOptions::for_inclusion(plant);
}

const PaperRotorObserver& paper_rotor_observer() {
  static const PaperRotorObserver observer = [] {
    const models::PaperRotor rotor = models::paper_rotor();
    const LureInclusion plant = rotor.inclusion();
    return PaperRotorObserver{rotor, plant, loop_transform(plant)};
  }();
  return observer;
}

ObserverGains paper_gains(PaperSystem system) {
  if (system == PaperSystem::beam) {
    const models::PaperBeam beam = models::paper_beam();
    return observer_gains(verify_pwl_gains(PwlSystem::from(beam.system()), {beam.paper_L1, beam.paper_L2}), "paper");
  }
  const PaperRotorObserver& r = paper_rotor_observer();
  return observer_gains(verify_lure_gains(r.plant.system, r.rotor.paper_L, r.rotor.paper_K, r.design_options()), "paper");
}

ObserverGains designed_gains(PaperSystem system, double parameter) {
  if (system == PaperSystem::beam) {
    PwlDesignOptions o;
    if (parameter > 0.0) o.objective = DesignObjective::min_gain, o.mu = parameter;
    return observer_gains(design_pwl_observer(PwlSystem::from(models::paper_beam().system()), o), "designed");
  }
  LureDesignOptions o = paper_rotor_observer().design_options();
  if (parameter > 0.0) o.objective = DesignObjective::min_gain, o.nu = parameter;
  return observer_gains(design_lure_observer(paper_rotor_observer().plant.system, o), "designed");
}

ObserverGains gains_from_json(PaperSystem system, const std::string& json_text, const std::string& source) {
  json j;
  try {
    j = json::parse(json_text);
  } catch (const json::parse_error& e) {
    throw ArgumentError(fmt::format("{}: not JSON ({})", source, e.what()));
  }
  if (!j.is_object()) throw ArgumentError(fmt::format("{}: a gains file holds a JSON object", source));
  if (j.contains("system")) {
    const json& sys = j.at("system");
    if (!sys.is_string() || sys.get<std::string>() != to_string(system))
      throw ArgumentError(fmt::format("{}: gains for system {}, not {}", source, sys.dump(), to_string(system)));
  }
  const char* example = system == PaperSystem::beam ? R"({"gains": {"L1": [6 numbers], "L2": [6 numbers]}})"
                                                    : R"({"gains": {"L": [3 numbers], "K": [1 number]}})";
  if (!j.contains("gains"))
    throw ArgumentError(fmt::format("{}: no \"gains\"; a gains file holds them as {} (docs/gains-file.md)", source, example));
  const json& gains = j.at("gains");
  if (!gains.is_object() || gains.empty())
    throw ArgumentError(fmt::format("{}: holds no gains (the design's status: {})", source, j.value("status", std::string("?"))));
  return system == PaperSystem::beam ? beam_gains_from_json(j, gains, source) : rotor_gains_from_json(j, gains, source);
}

ObserverGains load_gains(PaperSystem system, const std::string& which) {
  if (which == "paper") return paper_gains(system);
  if (which == "designed") return designed_gains(system);
  std::ifstream in(which);
  if (!in) throw ArgumentError(fmt::format("--gains: cannot read '{}' (give paper, designed or a gains file)", which));
  std::stringstream text;
  text << in.rdbuf();
  ObserverGains g = gains_from_json(system, text.str(), which);
  if (g.certificate_given && !g.certified)
    throw ArgumentError(fmt::format("--gains {}: {}; refusing gains whose certificate is false", which, g.certificate));
  return g;
}

}  // namespace hysim::experiments
