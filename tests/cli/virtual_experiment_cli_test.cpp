// docs/experiments.md's command lines, beam and rotor: `hysim experiment` (the log, its spec and
// its JSON summary), `hysim estimate` (--gains paper|designed|FILE, --out, --compare, --json) and
// `hysim sweep` (rows, the paper's point, the Pareto front and its plot), each against the same
// computation through hysim::paper_experiments (run_virtual_experiment, estimate_on_log,
// compare_beam / compare_rotor, trade_off_point), which is deterministic for a given seed: equal
// results; plus the sensors' closed forms (the input, the time grid, the encoders' resolution) and
// the CSVs' own consistency (e = estimate - validation). Short horizons (--t-end) throughout.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "cli_checks.hpp"
#include "hysim/experiments/experiment_log.hpp"
#include "hysim/experiments/paper_experiments.hpp"
#include "hysim/experiments/seeding.hpp"
#include "run_hysim.hpp"

namespace fs = std::filesystem;
using nlohmann::json;
using namespace hysim;
using namespace hysim::test;
namespace ex = hysim::experiments;

namespace {

// {:.3g}: within half a unit of the third digit, 5e-3 of the size.
bool close_3g(double printed, double value) { return std::abs(printed - value) <= 5e-3 * std::abs(value); }

struct VirtualCase {
  std::string system;
  ex::PaperSystem paper_system;
  std::vector<std::pair<std::string, double>> perturb;
  double t_end;
  std::string t_end_text;
};

const VirtualCase beam_case{"beam", ex::PaperSystem::beam, {{"K_r", 2.0}, {"k_nl", 5.0}, {"B_r", 10.0}}, 0.3, "0.3"};
const VirtualCase rotor_case{"rotor", ex::PaperSystem::rotor, {{"J_l", 5.0}, {"T_sl", 10.0}}, 3.0, "3"};

// `hysim experiment <system> --out LOG --spec-out SPEC --perturb ... --seed 7 --t-end T --json` and
// the library's run of the same options.
struct ExperimentRun {
  fs::path log, spec;
  json summary;
  ex::VirtualExperiment library;
};

ExperimentRun run_experiment(const VirtualCase& c, const fs::path& dir) {
  ExperimentRun r;
  r.log = dir / (c.system + ".csv");
  r.spec = dir / (c.system + ".json");
  std::vector<std::string> args{"experiment", c.system, "--out", r.log.string(), "--spec-out", r.spec.string()};
  for (const auto& [name, percent] : c.perturb) {
    std::ostringstream p;
    p << name << "=" << percent;
    args.push_back("--perturb");
    args.push_back(p.str());
  }
  for (const std::string a : {"--seed", "7", "--t-end"}) args.push_back(a);
  args.push_back(c.t_end_text);
  r.summary = run_json(args);
  r.library = ex::run_virtual_experiment({.system = c.paper_system, .t_end = c.t_end, .perturb = c.perturb, .seed = 7});
  return r;
}

void check_experiment(const VirtualCase& c, const ExperimentRun& r) {
  // The files are the library's log and spec, byte for byte.
  CHECK(file_text(r.log) == ex::format_experiment_log(r.library.log));
  CHECK(file_text(r.spec) == r.library.spec.to_json() + "\n");
  const json& s = r.summary;
  CHECK(s.at("virtual").get<bool>());
  CHECK(s.at("samples").get<std::size_t>() == r.library.log.samples());
  CHECK(s.at("t_end").get<double>() == c.t_end);
  CHECK(s.at("seed").get<int>() == 7);
  CHECK(s.at("rate_hz").get<double>() == r.library.options.rate_hz.value());
  CHECK(s.at("noise_std").get<double>() == r.library.options.noise_std.value());
  CHECK(s.at("resolution").get<double>() == r.library.options.resolution.value());
  REQUIRE(s.at("perturbation").size() == c.perturb.size());
  REQUIRE(r.library.perturbation.parameters.size() == c.perturb.size());
  for (std::size_t k = 0; k < c.perturb.size(); ++k) {
    const json& p = s.at("perturbation")[k];
    INFO(c.perturb[k].first);
    CHECK(p.at("name") == c.perturb[k].first);
    CHECK(p.at("bound_percent").get<double>() == c.perturb[k].second);
    CHECK(p.at("deviation_percent").get<double>() == r.library.perturbation.parameters[k].deviation_percent);
    CHECK(std::abs(p.at("deviation_percent").get<double>()) <= c.perturb[k].second);  // uniform in [-PCT, PCT]
  }
  // The sensors, against their closed forms: samples at k / rate from 0 to t_end; the beam's input
  // u0 sin(omega t); the rotor's constant 2 V and its encoder angle difference x1 on the 1e-3 rad grid.
  const CsvColumns log = read_columns(r.log);
  const std::vector<double> t = log.column("t"), u = log.column("u");
  const double rate = s.at("rate_hz").get<double>();
  CHECK(log.size() == static_cast<std::size_t>(std::lround(c.t_end * rate)) + 1);
  int off_grid = 0, wrong_input = 0;
  for (std::size_t k = 0; k < log.size(); ++k) {
    off_grid += std::abs(t[k] - static_cast<double>(k) / rate) > 4 * eps * std::max(1.0, t[k]);  // a few ulps of t
    if (c.paper_system == ex::PaperSystem::beam) {
      const models::PaperBeam beam = models::paper_beam();
      const double omega = 2.0 * std::numbers::pi * beam.excitation_frequency_hz;
      // sin of the same t to within a few ulps of its argument (omega t < 70 rad): 1e-13 u0.
      wrong_input += std::abs(u[k] - beam.excitation_amplitude_N * std::sin(omega * t[k])) > 1e-13 * beam.excitation_amplitude_N;
    } else {
      wrong_input += u[k] != models::paper_rotor().input_voltage;
    }
  }
  CHECK(off_grid == 0);
  CHECK(wrong_input == 0);
  if (c.paper_system == ex::PaperSystem::rotor) {
    // x1 = q(theta_u) - q(theta_l), q rounding to multiples of 1e-3 rad: a multiple of 1e-3 up to
    // the rounding of the two products (angles below 100 rad: 1e-13).
    int off_resolution = 0;
    for (double x1 : log.column("x1")) off_resolution += std::abs(x1 - 1e-3 * std::round(x1 / 1e-3)) > 1e-13;
    CHECK(off_resolution == 0);
    CHECK(s.at("resolution").get<double>() == 1e-3);
  }
}

}  // namespace

TEST_CASE("cli: experiment and estimate on the beam: the library's log, estimates and comparison, design JSON as --gains",
          "[cli][experiments]") {
  const fs::path dir = scratch_directory("virtual_beam");
  const ExperimentRun e = run_experiment(beam_case, dir);
  check_experiment(beam_case, e);
  const ex::LogSpec spec = ex::LogSpec::from_json_file(e.spec);
  const ex::ExperimentLog log = ex::read_experiment_log(e.log, spec);

  // hysim estimate beam --data beam.csv --spec beam.json --gains paper --out est.csv --compare
  const fs::path est = dir / "est.csv";
  const Run text = run_ok({"estimate", "beam", "--data", e.log.string(), "--spec", e.spec.string(), "--gains", "paper", "--out", est.string(),
                           "--compare"});
  const ex::ObserverGains paper = ex::paper_gains(ex::PaperSystem::beam);
  CHECK_FALSE(paper.certified);
  CHECK_THAT(text.out, Catch::Contains("NOT certified"));  // docs: the paper's beam gains run, flagged
  const ex::LogEstimate lib = ex::estimate_on_log(ex::PaperSystem::beam, log, paper);
  CHECK(file_text(est) == ex::format_estimates(lib.trace, lib.state_names, lib.validation_names));
  // The estimates CSV: e_y2 = C2 xhat - y_m2 on every row (the same sum the observer forms, to the
  // rounding of six products of sizes up to |C2| |xhat|: 1e-14 of that).
  {
    const CsvColumns csv = read_columns(est);
    const CsvColumns logged = read_columns(e.log);
    const Matrix C2 = models::paper_beam().C2;
    REQUIRE(csv.size() == logged.size());
    const std::vector<double> e_y2 = csv.column("e_y2"), y2 = logged.column("y2");
    int bad = 0;
    for (std::size_t k = 0; k < csv.size(); ++k) {
      double predicted = 0.0, size = 0.0;
      for (Eigen::Index i = 0; i < C2.cols(); ++i) {
        const double xi = std::stod(csv.rows[k][static_cast<std::size_t>(i) + 1]);
        predicted += C2(0, i) * xi;
        size += std::abs(C2(0, i) * xi);
      }
      bad += std::abs(e_y2[k] - (predicted - y2[k])) > 1e-14 * (size + std::abs(y2[k]));
    }
    CHECK(bad == 0);
  }
  // --compare: max |e_o| and max |e_m| over the second half, and their ratio, to the 3 digits printed.
  const ex::BeamComparison cmp = ex::compare_beam(log, lib, 0.5 * (log.time[0] + log.time[log.time.size() - 1]));
  CHECK(close_3g(number_after(text.out, "max |e_o| = "), cmp.max_abs_e_o));
  CHECK(close_3g(number_after(text.out, "max |e_m| = "), cmp.max_abs_e_m));
  CHECK(std::abs(number_after(text.out, "e_m / e_o = ") - cmp.ratio()) <= 0.005);  // {:.2f}

  // hysim design beam --json > gains.json && hysim estimate beam ... --gains gains.json --json
  const Run design = run_ok({"design", "beam", "--json"});
  std::ofstream(dir / "gains.json") << design.out;
  const json from_file = run_json({"estimate", "beam", "--data", e.log.string(), "--spec", e.spec.string(), "--gains", (dir / "gains.json").string()});
  const json designed = run_json({"estimate", "beam", "--data", e.log.string(), "--spec", e.spec.string(), "--gains", "designed"});
  CHECK(from_file.at("gains").at("certified").get<bool>());
  CHECK(from_file.at("comparison") == designed.at("comparison"));
  CHECK(from_file.at("final_validation_error") == designed.at("final_validation_error"));
  const ex::LogEstimate lib_designed = ex::estimate_on_log(ex::PaperSystem::beam, log, ex::designed_gains(ex::PaperSystem::beam));
  const ex::BeamComparison c2 = ex::compare_beam(log, lib_designed, from_file.at("comparison").at("steady_from").get<double>());
  CHECK(from_file.at("comparison").at("max_abs_e_o").get<double>() == c2.max_abs_e_o);
  CHECK(from_file.at("comparison").at("max_abs_e_m").get<double>() == c2.max_abs_e_m);
  const Eigen::Index last = lib_designed.trace.time.size() - 1;
  CHECK(from_file.at("final_validation_error").at("y2").get<double>() == lib_designed.trace.validation_error(0, last));
  CHECK(from_file.at("samples").get<std::size_t>() == log.samples());
  CHECK(from_file.at("sample_period").get<double>() == lib_designed.sample_period);
}

TEST_CASE("cli: experiment and estimate on the rotor: the library's log, estimates and comparison against the bound",
          "[cli][experiments]") {
  const fs::path dir = scratch_directory("virtual_rotor");
  const ExperimentRun e = run_experiment(rotor_case, dir);
  check_experiment(rotor_case, e);
  const ex::ExperimentLog log = ex::read_experiment_log(e.log, ex::LogSpec::from_json_file(e.spec));
  const ex::ObserverGains paper = ex::paper_gains(ex::PaperSystem::rotor);
  REQUIRE(paper.certified);
  const ex::LogEstimate lib = ex::estimate_on_log(ex::PaperSystem::rotor, log, paper);
  const ex::RotorComparison cmp = ex::compare_rotor(log, lib, paper);

  // hysim estimate rotor --data rotor.csv --spec rotor.json --gains paper --compare (and --json, --out)
  const fs::path est = dir / "est.csv";
  const Run text = run_ok({"estimate", "rotor", "--data", e.log.string(), "--spec", e.spec.string(), "--gains", "paper", "--compare", "--out",
                           est.string()});
  const json j = run_json({"estimate", "rotor", "--data", e.log.string(), "--spec", e.spec.string(), "--gains", "paper"});
  const json& c = j.at("comparison");
  CHECK(c.at("max_ratio_to_bound").get<double>() == cmp.max_ratio_to_bound);
  CHECK(c.at("at").get<double>() == cmp.at);
  CHECK(c.at("final_squared_error").get<double>() == cmp.final_squared_error);
  CHECK(c.at("final_bound").get<double>() == cmp.final_bound);
  CHECK(c.at("floor_last_quarter").get<double>() == cmp.floor);
  CHECK(c.at("first_above_bound").get<double>() == cmp.first_above_bound);
  CHECK(j.at("gains").at("certified").get<bool>());
  // The text states the same, at 3 digits.
  CHECK(close_3g(number_after(text.out, "max e'e / bound = "), cmp.max_ratio_to_bound));
  CHECK(close_3g(number_after(text.out, "e'e(end) = "), cmp.final_squared_error));
  CHECK(close_3g(number_after(text.out, "bound(end) = "), cmp.final_bound));
  CHECK(close_3g(number_after(text.out, "e'e floor (last quarter) "), cmp.floor));
  CHECK_THAT(text.out, Catch::Contains(cmp.first_above_bound < 0 ? "under the bound throughout" : "above the (nominal, noise-free) bound"));
  // The bound is the certificate's: prefactor e'e(0) exp(-rate t) at the log's end, e'e(0) from
  // the first sample (e = (x1 measured, x2, x3) - xhat); and the estimates CSV is the library's,
  // with e_x2 = xhat2 - x2 and e_x3 = xhat3 - x3 exactly (one subtraction of the same doubles).
  CHECK(file_text(est) == ex::format_estimates(lib.trace, lib.state_names, lib.validation_names));
  const CsvColumns csv = read_columns(est), logged = read_columns(e.log);
  REQUIRE(csv.header == std::vector<std::string>{"t", "x1", "x2", "x3", "e_x2", "e_x3"});
  const std::vector<double> xh1 = csv.column("x1"), xh2 = csv.column("x2"), xh3 = csv.column("x3"), ex2 = csv.column("e_x2"),
                            ex3 = csv.column("e_x3");
  const std::vector<double> x1 = logged.column("x1"), x2 = logged.column("x2"), x3 = logged.column("x3"), t = logged.column("t");
  int bad = 0;
  for (std::size_t k = 0; k < csv.size(); ++k) bad += ex2[k] != xh2[k] - x2[k] || ex3[k] != xh3[k] - x3[k];
  CHECK(bad == 0);
  const auto ete = [&](std::size_t k) { return (x1[k] - xh1[k]) * (x1[k] - xh1[k]) + ex2[k] * ex2[k] + ex3[k] * ex3[k]; };
  // (These recomputations use the same doubles, summed in another order: equal to a few ulps, 1e-14.)
  const std::size_t last = csv.size() - 1;
  CHECK(cmp.final_squared_error == Approx(ete(last)).epsilon(1e-14));
  CHECK(cmp.final_bound == Approx(paper.bound.prefactor * ete(0) * std::exp(-paper.bound.rate * (t[last] - t[0]))).epsilon(1e-14));
  // The floor: max e'e over the last quarter of the samples; the largest ratio e'e / bound, where
  // it is, and the first sample above the bound (-1: none).
  double floor = 0.0, max_ratio = 0.0, at = 0.0, first_above = -1.0;
  for (std::size_t k = 0; k < csv.size(); ++k) {
    if (k >= csv.size() - csv.size() / 4) floor = std::max(floor, ete(k));
    const double ratio = ete(k) / (paper.bound.prefactor * ete(0) * std::exp(-paper.bound.rate * (t[k] - t[0])));
    if (ratio > max_ratio) max_ratio = ratio, at = t[k];
    if (ratio > 1.0 && first_above < 0.0) first_above = t[k];
  }
  CHECK(cmp.floor == Approx(floor).epsilon(1e-14));
  CHECK(cmp.max_ratio_to_bound == Approx(max_ratio).epsilon(1e-14));
  CHECK(cmp.at == at);
  CHECK(cmp.first_above_bound == first_above);
}

namespace {

// A sweep's results file: "index,seed,value,certified,gain_norm,settling_s,steady_error,<settings>".
struct SweepCase {
  std::string system, parameter;
  ex::PaperSystem paper_system;
  ex::SweepParameter sweep_parameter;
  double from, to;
  int points;
  double t_end;
  std::vector<std::string> args;
};

void check_sweep(const SweepCase& c, const fs::path& out, const std::string& stdout_text) {
  const CsvColumns rows = read_columns(out);
  REQUIRE(rows.size() == static_cast<std::size_t>(c.points));
  const ex::VirtualExperimentOptions experiment = ex::VirtualExperimentOptions{.system = c.paper_system, .t_end = c.t_end}.resolved();
  const std::vector<double> value = rows.column("value"), settling = rows.column("settling_s"), steady = rows.column("steady_error");
  const std::vector<double> gain = rows.column("gain_norm");
  const std::vector<std::string> certified = rows.text_column("certified"), seed = rows.text_column("seed");
  for (int i = 0; i < c.points; ++i) {
    INFO("point " << i);
    const double v = c.points == 1 ? c.from : c.from + (c.to - c.from) * double(i) / double(c.points - 1);  // linear from..to
    CHECK(value[i] == v);
    CHECK(seed[i] == std::to_string(ex::point_seed(2008, static_cast<std::size_t>(i))));  // the default --seed 2008
    const ex::TradeOffPoint p = ex::trade_off_point(c.paper_system, c.sweep_parameter, v, ex::point_seed(2008, static_cast<std::size_t>(i)), experiment);
    CHECK(certified[i] == (p.certified ? "1" : "0"));
    CHECK(gain[i] == p.gain_norm);
    CHECK(settling[i] == p.settling_time);
    CHECK(steady[i] == p.steady_error);
    CHECK(settling[i] <= c.t_end);
  }
  // The table on stdout: each row with its Pareto mark, by the definition (certified, and no other
  // certified row at least as good in both settling time and steady error, better in one).
  std::vector<std::string> table;
  std::istringstream lines(stdout_text);
  for (std::string line; std::getline(lines, line);)
    if (!line.empty() && line.find_first_not_of(' ') != std::string::npos && (std::isdigit(static_cast<unsigned char>(line[line.find_first_not_of(' ')]))))
      table.push_back(line);
  REQUIRE(table.size() == static_cast<std::size_t>(c.points));
  for (int i = 0; i < c.points; ++i) {
    bool dominated = false;
    for (int k = 0; k < c.points; ++k)
      dominated = dominated || (k != i && certified[k] == "1" && settling[k] <= settling[i] && steady[k] <= steady[i] &&
                                (settling[k] < settling[i] || steady[k] < steady[i]));
    const bool front = certified[i] == "1" && !dominated;
    INFO(table[i]);
    CHECK((table[i].back() == '*') == front);
    std::istringstream cells(table[i]);
    double printed_value, printed_gain, printed_settling, printed_steady;
    std::string yes;
    cells >> printed_value >> yes >> printed_gain >> printed_settling >> printed_steady;
    CHECK(std::abs(printed_value - value[i]) <= 5e-5 * std::abs(value[i]));  // {:.5g}
    CHECK(yes == (certified[i] == "1" ? "yes" : "NO"));
    CHECK(std::abs(printed_gain - gain[i]) <= 5e-4 * gain[i]);  // {:.4g}
    CHECK(std::abs(printed_settling - settling[i]) <= 5e-4 * settling[i]);
    CHECK(std::abs(printed_steady - steady[i]) <= 5e-4 * steady[i]);
  }
  // The paper's gains on the same virtual experiment, with the seed of the point after the last.
  const ex::ObserverGains paper = ex::paper_gains(c.paper_system);
  const ex::TradeOffPoint p = ex::trade_off_for_gains(c.paper_system, paper, ex::point_seed(2008, static_cast<std::size_t>(c.points)), experiment);
  const std::size_t at = stdout_text.find("       paper ");
  REQUIRE(at != std::string::npos);
  std::istringstream cells(stdout_text.substr(at));
  std::string name, yes;
  double printed_gain, printed_settling, printed_steady;
  cells >> name >> yes >> printed_gain >> printed_settling >> printed_steady;
  CHECK(yes == (p.certified ? "yes" : "NO"));
  CHECK(std::abs(printed_gain - p.gain_norm) <= 5e-4 * p.gain_norm);
  CHECK(std::abs(printed_settling - p.settling_time) <= 5e-4 * p.settling_time);
  CHECK(std::abs(printed_steady - p.steady_error) <= 5e-4 * p.steady_error);
}

}  // namespace

TEST_CASE("cli: sweep beam and rotor: the library's trade-off points, the Pareto front and its plot", "[cli][sweep]") {
  const fs::path dir = scratch_directory("sweep_numbers");
  const bool gnuplot = std::system("command -v gnuplot > /dev/null 2>&1") == 0;
  // docs: hysim sweep beam --parameter mu --from 0.001 --to 0.016 --points 6 --threads 2 --out pareto.csv
  // (3 points and 0.2 s experiments here, for time), and the rotor's nu.
  const std::vector<SweepCase> cases{
      {"beam", "mu", ex::PaperSystem::beam, ex::SweepParameter::mu, 0.001, 0.016, 3, 0.2,
       {"sweep", "beam", "--parameter", "mu", "--from", "0.001", "--to", "0.016", "--points", "3", "--threads", "2", "--t-end", "0.2"}},
      {"rotor", "nu", ex::PaperSystem::rotor, ex::SweepParameter::nu, 0.05, 0.2, 2, 3.0,
       {"sweep", "rotor", "--parameter", "nu", "--from", "0.05", "--to", "0.2", "--points", "2", "--threads", "2", "--t-end", "3"}}};
  for (const SweepCase& c : cases) {
    INFO(c.system);
    const fs::path out = dir / (c.system + "_pareto.csv");
    std::vector<std::string> args = c.args;
    for (const std::string a : {"--progress", "none", "--out"}) args.push_back(a);
    args.push_back(out.string());
    const Run run = run_ok(args);
    INFO(run.out);
    check_sweep(c, out, run.out);
    // The Pareto plot: --out with .png, a PNG; without gnuplot the command says there is none.
    const fs::path png = dir / (c.system + "_pareto.png");
    if (gnuplot) {
      CHECK_THAT(run.out, Catch::Contains("Pareto plot: " + png.string()));
      CHECK(is_png(png));
    } else {
      CHECK_THAT(run.out, Catch::Contains("gnuplot not found: no Pareto plot"));
      CHECK_FALSE(fs::exists(png));
    }
  }
  // Without gnuplot on the PATH: said, and no plot (nor the plot's scratch files) left behind.
  const fs::path empty_bin = scratch_directory("sweep_numbers_no_path");
  const fs::path out = dir / "no_gnuplot.csv";
  const Run run = run_hysim({"sweep", "beam", "--parameter", "mu", "--from", "0.01", "--to", "0.01", "--points", "1", "--t-end", "0.1",
                             "--progress", "none", "--out", out.string()},
                            {}, {{"PATH", empty_bin.string()}});
  INFO(run.out << run.err);
  CHECK(run.exit_code == 0);
  CHECK_THAT(run.out, Catch::Contains("gnuplot not found: no Pareto plot"));
  CHECK_FALSE(fs::exists(dir / "no_gnuplot.png"));
  CHECK_FALSE(fs::exists(dir / "no_gnuplot.png.paper.dat"));
}
