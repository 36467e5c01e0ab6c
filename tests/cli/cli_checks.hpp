#pragma once
// What the CLI number tests share: reading the CSV files the commands write (by column name), and
// the paper's two observer experiments set up again from the library's own API (models, design
// functions, run_pwl_experiment / run_lure_experiment), so a command's figures can be compared with
// an independent run of the same experiment.
//
//   const CsvColumns csv = read_columns(dir / "beam_sampled.csv");
//   const std::vector<double>& t = csv.column("t");
//   const PwlExperimentResult lib = library_beam(ObserverIntegration::sampled, 1e-4, 0.5, paper_beam_gains());
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <numbers>
#include <string>
#include <vector>

#include "hysim/core/set_valued/diagonal_map.hpp"
#include "hysim/core/set_valued/loop_transformation.hpp"
#include "hysim/core/set_valued/stribeck_friction.hpp"
#include "hysim/experiments/csv_table.hpp"
#include "hysim/models/paper_beam.hpp"
#include "hysim/models/paper_rotor.hpp"
#include "hysim/observers/lure_observer_design.hpp"
#include "hysim/observers/observer_experiment.hpp"
#include "hysim/observers/pwl_observer_design.hpp"

namespace hysim::test {

// A CSV file as columns of numbers (and of texts, for non-numeric columns such as error_mode).
struct CsvColumns {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;

  std::size_t index(const std::string& name) const {
    for (std::size_t k = 0; k < header.size(); ++k)
      if (header[k] == name) return k;
    FAIL("the CSV has no column '" << name << "'");
    return 0;
  }
  std::vector<double> column(const std::string& name) const {
    const std::size_t k = index(name);
    std::vector<double> v;
    v.reserve(rows.size());
    for (const auto& r : rows) v.push_back(std::stod(r.at(k)));
    return v;
  }
  std::vector<std::string> text_column(const std::string& name) const {
    const std::size_t k = index(name);
    std::vector<std::string> v;
    for (const auto& r : rows) v.push_back(r.at(k));
    return v;
  }
  std::size_t size() const { return rows.size(); }
};

inline CsvColumns read_columns(const std::filesystem::path& path) {
  INFO("reading " << path);
  REQUIRE(std::filesystem::is_regular_file(path));
  const experiments::CsvTable table = experiments::read_csv_table(path);
  REQUIRE(table.records.size() >= 2);
  CsvColumns c;
  c.header = table.records[0].fields;
  for (std::size_t r = 1; r < table.records.size(); ++r) {
    INFO("line " << table.records[r].line);
    REQUIRE(table.records[r].fields.size() == c.header.size());
    c.rows.push_back(table.records[r].fields);
  }
  return c;
}

// The CSV files print numbers with 9 significant digits ({:.9g}): a printed value is within half a
// unit of its 9th digit, at most 5e-9 of its magnitude.
constexpr double printed_9g = 5e-9;

// ---- The beam (Fig. 3), as `hysim observe beam` sets it up -------------------------------------

inline std::vector<Matrix> paper_beam_gains() {
  const models::PaperBeam beam = models::paper_beam();
  return {beam.paper_L1, beam.paper_L2};
}

inline std::vector<Matrix> designed_beam_gains() {
  const PwlObserverDesign d = design_pwl_observer(PwlSystem::from(models::paper_beam().system()));
  REQUIRE(d.ok());
  return d.L;
}

inline PwlExperimentResult library_beam(ObserverIntegration integration, double h, double t_end, const std::vector<Matrix>& gains) {
  const models::PaperBeam beam = models::paper_beam();
  const double omega = 2.0 * std::numbers::pi * beam.excitation_frequency_hz;
  PwlExperiment e{.plant = PwlSystem::from(beam.system()),
                  .gains = gains,
                  .validation_output = beam.C2,
                  .input = [beam](double t, VectorRef u) { u[0] = beam.input(t); },
                  .input_time_scale = 1.0 / omega,
                  .x0 = beam.x0,
                  .xhat0 = beam.xhat0,
                  .t_end = t_end,
                  .integration = integration,
                  .h = h};
  return run_pwl_experiment(e);
}

// ---- The rotor (Fig. 6), as `hysim observe rotor` sets it up -----------------------------------

struct RotorGains {
  Matrix L, K;
  /// Where the certified bound comes from: the design that made the gains (designed gains: the
  /// design's own certificate, the one `hysim design --json` writes) or, for gains given, the
  /// verification LMI solve with L and K fixed.
  bool from_design = false;
};

inline RotorGains paper_rotor_gains() {
  const models::PaperRotor rotor = models::paper_rotor();
  return {rotor.paper_L, rotor.paper_K};
}

// The design options of the rotor: the loop transformation with the friction law's own steepest
// slope (README: the paper's m = -0.02 does not make law (18) monotone).
inline LureDesignOptions rotor_design_options() {
  const models::PaperRotor rotor = models::paper_rotor();
  return LureDesignOptions::for_inclusion(rotor.inclusion());
}

inline RotorGains designed_rotor_gains() {
  const LureObserverDesign d = design_lure_observer(models::paper_rotor().system(), rotor_design_options());
  REQUIRE(d.ok());
  return {d.L, d.K, true};
}

struct LibraryRotor {
  LureExperimentResult result;
  LureObserverDesign check;  ///< the certificate of the gains run (see RotorGains::from_design)
};

inline LibraryRotor library_rotor(ObserverIntegration integration, double h, double t_end, const RotorGains& gains) {
  const models::PaperRotor rotor = models::paper_rotor();
  LibraryRotor out;
  out.check = gains.from_design ? design_lure_observer(rotor.system(), rotor_design_options())
                                : verify_lure_gains(rotor.system(), gains.L, gains.K, rotor_design_options());
  REQUIRE(out.check.L == gains.L);
  LureExperiment e{.plant = rotor.inclusion(),
                   .L = gains.L,
                   .K = gains.K,
                   .input = Vector::Constant(1, rotor.input_voltage),
                   .x0 = rotor.x0,
                   .xhat0 = rotor.xhat0,
                   .t_end = t_end,
                   .integration = integration,
                   .h = h,
                   .record_every = std::max(1, static_cast<int>(std::lround(1e-3 / h)))};
  if (out.check.ok()) {
    const LureCertificate& c = out.check.certificate;
    e.bound = out.check.bound;
    e.printed_bound = ExponentialBound{.prefactor = c.lambda_max_P / c.lambda_min_P, .rate = c.paper_eq12_rate, .formula = "(12)"};
  }
  out.result = run_lure_experiment(e);
  return out;
}

// ---- JSON ---------------------------------------------------------------------------------------

// A JSON number or null (NaN).
inline double number_or_nan(const nlohmann::json& j) {
  return j.is_null() ? std::numeric_limits<double>::quiet_NaN() : j.get<double>();
}

inline nlohmann::json column_json(const Matrix& M) {
  nlohmann::json a = nlohmann::json::array();
  for (Eigen::Index i = 0; i < M.rows(); ++i) a.push_back(M(i, 0));
  return a;
}

// The e'e labels `hysim observe` reports (error_norm_sq_at) that lie within a run of t_end.
inline std::vector<std::string> labels_within(double t_end) {
  std::vector<std::string> labels;
  for (const char* label : {"1", "2", "3.7", "5", "10"})
    if (std::stod(label) <= t_end) labels.push_back(label);
  return labels;
}

}  // namespace hysim::test
