// `hysim reproduce [--out DIR] [--t-end-scale S]`, run once on a short horizon: every file the
// README lists is written, the report's numbers are those of the corresponding `hysim observe`,
// `hysim experiment` and `hysim estimate` runs for the same horizons (each of which has its own
// tests against the library: observe_cli_test, virtual_experiment_cli_test), the report states
// the findings the README lists, at the README's precision, and plots are PNGs when gnuplot is
// there and are said to be missing when it is not.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "cli_checks.hpp"
#include "run_hysim.hpp"

namespace fs = std::filesystem;
using nlohmann::json;
using namespace hysim::test;

namespace {

// The scale of the test's run: beam 2 s -> 1.25 s, rotor 10 s -> 6.25 s (past the rotor's first
// entered stick phase at 4.53 s, and ending at a time that is not one of the paper's), the virtual
// experiments 1 s -> 0.625 s and 10 s -> 6.25 s. A
// binary fraction, so that every horizon the command computes (2 S, 10 S, ...) prints exactly and
// the observe runs below get the same horizons from their --t-end.
constexpr double scale = 0.625;
const std::string scale_text = "0.625";
const double beam_t_end = 2.0 * scale, rotor_t_end = 10.0 * scale;

std::string fmt_g(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

// The cells of the markdown table row whose first cell is `first` (trimmed).
std::vector<std::string> table_row(const std::string& report, const std::string& first) {
  std::istringstream lines(report);
  for (std::string line; std::getline(lines, line);) {
    if (!line.starts_with("| ")) continue;
    std::vector<std::string> cells;
    std::size_t at = 1;
    while (at < line.size()) {
      const std::size_t next = line.find('|', at);
      if (next == std::string::npos) break;
      std::string cell = line.substr(at, next - at);
      cell.erase(0, cell.find_first_not_of(' '));
      cell.erase(cell.find_last_not_of(' ') + 1);
      cells.push_back(cell);
      at = next + 1;
    }
    if (!cells.empty() && cells[0] == first) return cells;
  }
  FAIL("the report has no table row '" << first << "'");
  return {};
}

// A figure printed with 4 significant digits ({:.4g}) is within half a unit of its 4th digit: at
// most 5e-4 of its size. "n/a" stands for a number that is not finite.
void check_4g(const std::string& cell, double value) {
  INFO("report: '" << cell << "', run: " << value);
  if (!std::isfinite(value)) {
    CHECK(cell == "n/a");
    return;
  }
  std::size_t used = 0;
  const double printed = std::stod(cell, &used);
  CHECK(used > 0);
  CHECK(std::abs(printed - value) <= 5e-4 * std::abs(value));
}

// The same for {:.3g} (5e-3 of its size), as the report prints ratios.
void check_3g(const std::string& text, double value) {
  INFO("report: '" << text << "', run: " << value);
  const double printed = std::stod(text);
  CHECK(std::abs(printed - value) <= 5e-3 * std::abs(value));
}

bool gnuplot_installed() { return std::system("command -v gnuplot > /dev/null 2>&1") == 0; }

const std::vector<std::string>& csv_files() {
  static const std::vector<std::string> files = {
      "beam_monolithic.csv",      "beam_sampled.csv",          "beam_designed_monolithic.csv", "rotor_monolithic.csv",
      "rotor_sampled.csv",        "rotor_designed_monolithic.csv", "rotor_designed_sampled.csv", "rotor_residual_vs_h.csv",
      "virtual_beam_log.csv",     "virtual_beam_e_o.csv",      "virtual_rotor_log.csv",        "virtual_rotor_ete.csv"};
  return files;
}

// README: out/fig3{a,b,c,d}_*.png, out/fig6{a,c}_*.png, out/rotor_residual_vs_h.png (and the two
// plots of the virtual experiments).
const std::vector<std::string>& png_files() {
  static const std::vector<std::string> files = {"fig3a_beam_y2.png",      "fig3b_beam_error.png",  "fig3c_beam_zoom.png",
                                                 "fig3d_beam_qmid.png",    "fig6a_rotor_states.png", "fig6c_rotor_error.png",
                                                 "rotor_residual_vs_h.png", "fig3f_virtual_beam_error.png",
                                                 "fig6d_virtual_rotor_error.png"};
  return files;
}

}  // namespace

TEST_CASE("cli: reproduce --t-end-scale: every file, the numbers of the observe, experiment and estimate runs, the findings",
          "[cli][reproduce]") {
  const fs::path dir = scratch_directory("reproduce_short");
  const Run run = run_hysim({"reproduce", "--out", dir.string(), "--t-end-scale", scale_text});
  INFO("stderr:\n" << run.err);
  REQUIRE_FALSE(run.timed_out);
  REQUIRE(run.exit_code == 0);
  CHECK_THAT(run.err, Catch::Contains("--t-end-scale 0.625: every horizon x 0.625 (beam 1.25 s, rotor 6.25 s)"));
  REQUIRE(fs::is_regular_file(dir / "report.md"));
  const std::string report = file_text(dir / "report.md");
  CHECK(run.out == report);  // the report is also printed
  CHECK_THAT(report, Catch::Contains("Quick run (`--t-end-scale 0.625`)"));
  CHECK_THAT(report, Catch::Contains("over the run (1.25 s)"));

  // One run of the command, checked in blocks (SECTIONs would run it once per section).
  {  // files
    for (const std::string& f : csv_files()) {
      INFO(f);
      CHECK(fs::is_regular_file(dir / f));
      CHECK(read_columns(dir / f).size() >= 2);
    }
    if (gnuplot_installed()) {
      for (const std::string& p : png_files()) {
        INFO(p);
        CHECK(is_png(dir / p));
        CHECK_THAT(report, Catch::Contains("![" + p + "](" + p + ")"));
      }
    } else {
      CHECK_THAT(run.err, Catch::Contains("gnuplot not found: no plots"));
      CHECK_THAT(report, Catch::Contains("gnuplot was not found: no plots."));
    }
  }

  {  // beam: the report's table is the three observe runs
    const std::string t = fmt_g(beam_t_end);
    const json mono = run_json({"observe", "beam", "--t-end", t});
    const json sampled = run_json({"observe", "beam", "--mode", "sampled", "--t-end", t});
    const json designed = run_json({"observe", "beam", "--gains", "designed", "--t-end", t});
    const std::vector<const json*> runs{&mono, &sampled, &designed};
    const auto row = [&](const std::string& name) {
      std::vector<std::string> cells = table_row(report, name);
      REQUIRE(cells.size() == 5);  // figure, paper, monolithic, sampled, designed
      return cells;
    };
    const std::vector<std::string> settling = row("settling time of e_o [s]"), final_e = row("abs(e_o) at 1.25 s [m]");
    const std::vector<std::string> plant = row("plant switches"), observer = row("observer switches");
    const std::vector<std::string> first = row("first plant / observer switch [s]"), certified = row("(4a)-(4b) certified");
    for (std::size_t k = 0; k < runs.size(); ++k) {
      const json& j = *runs[k];
      INFO("column " << k + 2);
      check_4g(settling[k + 2], j.at("settling_time_s").get<double>());
      check_4g(final_e[k + 2], j.at("final_abs_e_o").get<double>());
      CHECK(plant[k + 2] == std::to_string(j.at("plant_switches").get<long>()));
      CHECK(observer[k + 2] == std::to_string(j.at("observer_switches").get<long>()));
      const std::size_t slash = first[k + 2].find(" / ");
      REQUIRE(slash != std::string::npos);
      check_4g(first[k + 2].substr(0, slash), j.at("first_plant_switch_s").get<double>());
      check_4g(first[k + 2].substr(slash + 3), j.at("first_observer_switch_s").get<double>());
      CHECK(certified[k + 2] == (j.at("gains_certified").get<bool>() ? "yes" : "no"));
    }
    // The time shares, "mode1|mode1 0.7364 s (36.8 %), ...", of the monolithic and the sampled run.
    for (const auto& [label, j] : {std::pair<std::string, const json*>{"(plant|observer), monolithic: ", &mono}, {"\nSampled: ", &sampled}}) {
      const std::size_t at = report.find(label);
      REQUIRE(at != std::string::npos);
      const std::string line = report.substr(at + label.size(), report.find('\n', at + 1) - at - label.size());
      CHECK(j->at("mode_time_s").size() == static_cast<std::size_t>(std::count(line.begin(), line.end(), '|')));
      for (const auto& [mode, seconds] : j->at("mode_time_s").items()) {
        INFO(label << mode << " in: " << line);
        const std::size_t m = line.find(mode + " ");
        REQUIRE(m != std::string::npos);
        const std::string share = line.substr(m + mode.size() + 1);
        CHECK(std::abs(std::stod(share) - seconds.get<double>()) <= 5e-5);  // {:.4f}: half a unit of the 4th decimal
        CHECK(std::abs(number_after(share, "(") - 100.0 * seconds.get<double>() / beam_t_end) <= 0.05);  // {:.1f} %
      }
    }
  }

  {  // rotor: the report's table is the four observe runs, the residual study their CSVs and two observe runs
    const std::string t = fmt_g(rotor_t_end);
    const fs::path runs_dir = scratch_directory("reproduce_short_rotor_runs");
    const json pm = run_json({"observe", "rotor", "--t-end", t});
    const json ps = run_json({"observe", "rotor", "--mode", "sampled", "--t-end", t});
    const json dm = run_json({"observe", "rotor", "--gains", "designed", "--t-end", t});
    const json ds = run_json({"observe", "rotor", "--gains", "designed", "--mode", "sampled", "--t-end", t});
    const std::vector<const json*> runs{&pm, &ps, &dm, &ds};
    const auto row = [&](const std::string& name) {
      std::vector<std::string> cells = table_row(report, name);
      REQUIRE(cells.size() == 6);  // figure, paper, four runs
      return cells;
    };
    // e'e at the paper's times within the horizon, and at its end: 1, 2, 3.7, 5 and 6.25 s.
    for (const std::string& time : {std::string("1"), std::string("2"), std::string("3.7"), std::string("5")}) {
      const std::vector<std::string> cells = row("e'e(" + time + " s)");
      for (std::size_t k = 0; k < runs.size(); ++k) check_4g(cells[k + 2], runs[k]->at("error_norm_sq_at").at(time).get<double>());
    }
    CHECK_THAT(report, !Catch::Contains("| e'e(10 s) |"));
    {
      // e'e(6.25 s) is not one of observe's labels: the last row of each run's CSV.
      const std::vector<std::string> cells = row("e'e(6.25 s)");
      const std::vector<std::string> files{"rotor_monolithic.csv", "rotor_sampled.csv", "rotor_designed_monolithic.csv",
                                           "rotor_designed_sampled.csv"};
      for (std::size_t k = 0; k < files.size(); ++k) {
        const CsvColumns csv = read_columns(dir / files[k]);
        CHECK(std::abs(csv.column("t").back() - rotor_t_end) <= printed_9g * rotor_t_end);
        check_4g(cells[k + 2], csv.column("ete").back());
      }
    }
    const std::vector<std::string> holds = row("e'e under the certified bound"), exceeded = row("printed (12) exceeded");
    const std::vector<std::string> rates = row("certified rate / printed rate [1/s]");
    const std::vector<std::string> period = row("stick-slip period (last cycle) [s]"), stick = row("stick duration (last cycle) [s]");
    const std::vector<std::string> switches = row("plant / observer phase switches");
    for (std::size_t k = 0; k < runs.size(); ++k) {
      const json& j = *runs[k];
      INFO("column " << k + 2);
      CHECK(holds[k + 2].starts_with(j.at("bound_holds").get<bool>() ? "yes (max ratio " : "no (max ratio "));
      check_3g(holds[k + 2].substr(holds[k + 2].find("ratio ") + 6), j.at("max_error_to_bound_ratio").get<double>());
      CHECK(exceeded[k + 2].starts_with(j.at("printed_eq12_exceeded").get<bool>() ? "yes, from " : "no"));
      const std::size_t slash = rates[k + 2].find(" / ");
      check_4g(rates[k + 2].substr(0, slash), j.at("bound").at("rate").get<double>());
      check_4g(rates[k + 2].substr(slash + 3), j.at("printed_eq12_rate").get<double>());
      // 6.25 s hold one entered stick phase (4.53 s; the initial rest does not count): no cycle yet.
      CHECK_FALSE(j.at("stick_slip").at("complete").get<bool>());
      CHECK(period[k + 2] == "none");
      CHECK(stick[k + 2] == "none");
      CHECK(switches[k + 2] == std::to_string(j.at("plant_switches").get<long>()) + " / " +
                                   std::to_string(j.at("observer_switches").get<long>()));
    }
    // README: e'e under the certified bound with the paper's gains, both ways.
    CHECK(holds[2].starts_with("yes"));
    CHECK(holds[3].starts_with("yes"));

    // The residual study: e'e(T) and e'e(0.37 T) per h, T = 6.25 s. Its h = 1e-3 row is the default
    // runs above (their CSVs); its h = 1e-2 row is two observe runs with --h 1e-2.
    const CsvColumns residual = read_columns(dir / "rotor_residual_vs_h.csv");
    REQUIRE(residual.header == std::vector<std::string>{"h", "ete6.25_monolithic", "ete6.25_sampled", "ete2.3125_monolithic", "ete2.3125_sampled"});
    REQUIRE(residual.column("h") == std::vector<double>{1e-2, 3e-3, 1e-3, 3e-4, 1e-4});
    const auto ete_at = [](const CsvColumns& csv, double time) {
      const std::vector<double> tt = csv.column("t"), ee = csv.column("ete");
      std::size_t best = 0;
      for (std::size_t i = 1; i < tt.size(); ++i)
        if (std::abs(tt[i] - time) < std::abs(tt[best] - time)) best = i;
      return ee[best];
    };
    const double early = 3.7 * scale;
    // The residual CSV prints 6 digits (5e-6 of the size), the run CSVs 9 (5e-9).
    const auto close_6g = [](double printed, double value) { return std::abs(printed - value) <= (5e-6 + 5e-9) * std::abs(value); };
    const CsvColumns m3 = read_columns(dir / "rotor_monolithic.csv"), s3 = read_columns(dir / "rotor_sampled.csv");
    CHECK(close_6g(residual.column("ete6.25_monolithic")[2], ete_at(m3, rotor_t_end)));
    CHECK(close_6g(residual.column("ete6.25_sampled")[2], ete_at(s3, rotor_t_end)));
    CHECK(close_6g(residual.column("ete2.3125_monolithic")[2], ete_at(m3, early)));
    CHECK(close_6g(residual.column("ete2.3125_sampled")[2], ete_at(s3, early)));
    for (const std::string mode : {"monolithic", "sampled"}) {
      (void)run_json({"observe", "rotor", "--mode", mode, "--h", "1e-2", "--t-end", t, "--out", runs_dir.string()});
      const CsvColumns c = read_columns(runs_dir / ("rotor_" + mode + ".csv"));
      CHECK(close_6g(residual.column("ete6.25_" + mode)[0], ete_at(c, rotor_t_end)));
      CHECK(close_6g(residual.column("ete2.3125_" + mode)[0], ete_at(c, early)));
    }
    // The table in the report is the CSV, at 4 digits.
    for (std::size_t r = 0; r < residual.size(); ++r) {
      const std::vector<std::string> cells = table_row(report, residual.rows[r][0]);
      REQUIRE(cells.size() == 5);
      for (std::size_t c = 1; c < 5; ++c) check_4g(cells[c], residual.column(residual.header[c])[r]);
    }
  }

  {  // virtual experiments: the logs and comparisons of hysim experiment and hysim estimate
    const fs::path work = scratch_directory("reproduce_short_virtual");
    const std::string beam_log = (work / "beam.csv").string(), rotor_log = (work / "rotor.csv").string();
    (void)run_json({"experiment", "beam", "--out", beam_log, "--spec-out", (work / "beam.json").string(), "--perturb", "K_r=2", "--perturb",
                    "k_nl=5", "--perturb", "B_r=10", "--seed", "7", "--t-end", fmt_g(1.0 * scale)});
    (void)run_json({"experiment", "rotor", "--out", rotor_log, "--spec-out", (work / "rotor.json").string(), "--perturb", "J_l=5", "--perturb",
                    "T_sl=10", "--seed", "7", "--t-end", fmt_g(10.0 * scale)});
    // The same virtual experiments: the same logs, byte for byte.
    CHECK(file_text(dir / "virtual_beam_log.csv") == file_text(beam_log));
    CHECK(file_text(dir / "virtual_rotor_log.csv") == file_text(rotor_log));
    for (const std::string gains : {"paper", "designed"}) {
      INFO("beam, " << gains << " gains");
      const json e = run_json({"estimate", "beam", "--data", beam_log, "--spec", (work / "beam.json").string(), "--gains", gains});
      const json& c = e.at("comparison");
      CHECK(c.at("steady_from").get<double>() == 0.5 * scale);
      const std::vector<std::string> cells = table_row(report, gains == "paper" ? "paper (not certified)" : "designed");
      REQUIRE(cells.size() == 5);
      check_4g(cells[1], c.at("max_abs_e_o").get<double>());
      check_4g(cells[2], c.at("max_abs_e_m").get<double>());
      check_3g(cells[3], c.at("ratio_e_m_over_e_o").get<double>());
    }
    const json e = run_json({"estimate", "rotor", "--data", rotor_log, "--spec", (work / "rotor.json").string(), "--gains", "paper"});
    const json& c = e.at("comparison");
    check_4g(table_row(report, "e'e at the end")[1], c.at("final_squared_error").get<double>());
    check_4g(table_row(report, "floor (max e'e, last quarter)")[1], c.at("floor_last_quarter").get<double>());
    const std::string largest = table_row(report, "largest e'e / bound")[1];
    check_3g(largest, c.at("max_ratio_to_bound").get<double>());
    check_3g(largest.substr(largest.find(" at ") + 4), c.at("at").get<double>());
    const std::string first_above = table_row(report, "first time above the bound")[1];
    if (c.at("first_above_bound").get<double>() < 0) CHECK(first_above == "never");
    else check_3g(first_above, c.at("first_above_bound").get<double>());
  }

  {  // findings: those the README lists, at its precision
    // The paper's beam gains fail (4a)-(4b): best margin mu = -1.9e-4 (two digits).
    const double mu = number_after(report, "the LMIs hold only with mu = ");
    CHECK(std::abs(mu - -1.9e-4) <= 0.05e-4);
    // (12) as printed: rate 3.36 1/s against the certified 0.373 1/s (paper gains).
    const std::string rotor_paper = report.substr(report.find("- rotor (paper gains): (12) as printed"));
    CHECK(std::abs(number_after(rotor_paper, "rate ") - 3.36) <= 0.005);
    CHECK(std::abs(number_after(rotor_paper, "faster than the certified ") - 0.373) <= 0.0005);
    // m = -0.02 leaves law (18) non-monotone: steepest slope -0.02086 at |v| = 1.337.
    const std::string slope = report.substr(report.find("the law's steepest slope is "));
    CHECK(std::abs(number_after(slope, "the law's steepest slope is ") - -0.02086) <= 0.000005);
    CHECK(std::abs(std::abs(number_after(slope, " at v = ")) - 1.337) <= 0.0005);
    CHECK_THAT(report, Catch::Contains("the paper's m = -0.02 leaves T_fl(v) - m v non-monotone"));
  }
}

TEST_CASE("cli: reproduce without gnuplot says so on stderr and in the report, and still writes the CSVs", "[cli][reproduce]") {
  const fs::path dir = scratch_directory("reproduce_no_gnuplot");
  // No gnuplot on this PATH (the shell that looks for it is /bin/sh, found without PATH).
  const fs::path empty_bin = scratch_directory("reproduce_no_gnuplot_path");
  const Run run = run_hysim({"reproduce", "--out", dir.string(), "--t-end-scale", "0.01"}, {}, {{"PATH", empty_bin.string()}});
  INFO("stderr:\n" << run.err);
  REQUIRE(run.exit_code == 0);
  CHECK_THAT(run.err, Catch::Contains("gnuplot not found: no plots"));
  const std::string report = file_text(dir / "report.md");
  CHECK_THAT(report, Catch::Contains("gnuplot was not found: no plots."));
  for (const std::string& f : csv_files()) {
    INFO(f);
    CHECK(fs::is_regular_file(dir / f));
  }
  for (const std::string& p : png_files()) {
    INFO(p);
    CHECK_FALSE(fs::exists(dir / p));
  }
}

TEST_CASE("cli: reproduce --t-end-scale outside (0.001 to 1) is refused, naming the option", "[cli][reproduce]") {
  for (const std::string bad : {"0", "1.5", "-1", "1e-4", "nan", "0.5x"}) {
    INFO("--t-end-scale " << bad);
    const fs::path dir = scratch_directory("reproduce_bad_scale");
    const Run run = run_hysim({"reproduce", "--out", dir.string(), "--t-end-scale", bad});
    CHECK(run.exit_code == 2);
    CHECK_THAT(run.err, Catch::Contains("--t-end-scale"));
    CHECK(directory_entries(dir).empty());
  }
}
