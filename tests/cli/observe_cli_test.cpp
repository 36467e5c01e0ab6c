// `hysim observe beam|rotor [--mode monolithic|sampled] [--h H] [--t-end T]
// [--gains paper|designed|FILE.json] [--out DIR] [--json]`: the numbers it prints and writes.
//
// Each run is checked three ways:
//  - against the same experiment run in this process through the library's API (models, design
//    functions, run_pwl_experiment / run_lure_experiment; tests/cli/cli_checks.hpp): the command's
//    defaults (h, t_end, x0, xhat0, the input, the gains) and its wiring are what the README says.
//    Both runs are the same deterministic library code on the same inputs and the JSON prints
//    doubles so that they read back exactly, so the figures must be equal, not close;
//  - its CSV (--out) against its JSON and against the definitions: e_o = yhat2 - y2, e'e = |x - xhat|^2,
//    the bound's formula, each mode against the sign of H'x, the settling time, the switch counts,
//    the time shares, the stick phases (x3 = 0) - within the CSV's printing precision (9 digits);
//  - where the README states a figure, at the precision it is stated.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "cli_checks.hpp"
#include "run_hysim.hpp"

namespace fs = std::filesystem;
using nlohmann::json;
using namespace hysim;
using namespace hysim::test;

namespace {

// The figures of an observe JSON, without what legitimately differs between two runs of the same
// experiment (wall time, the solver report that quotes it, where the CSV went, how the gains were named).
json figures(json j) {
  for (const char* key : {"wall_time_s", "solver", "csv", "gains"}) j.erase(key);
  return j;
}

// Value of `x` nearest to time t among samples `times` (the first of equally near ones), as
// `hysim observe` picks e'e(t).
template <class Get>
double nearest(const std::vector<double>& times, double t, Get get) {
  std::size_t best = 0;
  for (std::size_t i = 1; i < times.size(); ++i)
    if (std::abs(times[i] - t) < std::abs(times[best] - t)) best = i;
  return get(best);
}

std::string plant_part(const std::string& pair) { return pair.substr(0, pair.find('|')); }
std::string observer_part(const std::string& pair) { return pair.substr(pair.find('|') + 1); }

// ---- beam ---------------------------------------------------------------------------------------

// The JSON of `observe beam` against the library's run of the same experiment: equal.
void check_beam_against_library(const json& j, const PwlExperimentResult& lib, double t_end) {
  CHECK(j.at("settling_time_s").get<double>() == lib.settling_time_s);
  CHECK(j.at("plant_switches").get<long>() == lib.plant_switches);
  CHECK(j.at("observer_switches").get<long>() == lib.observer_switches);
  REQUIRE_FALSE(lib.plant_switch_times.empty());
  REQUIRE_FALSE(lib.observer_switch_times.empty());
  CHECK(j.at("first_plant_switch_s").get<double>() == lib.plant_switch_times.front());
  CHECK(j.at("first_observer_switch_s").get<double>() == lib.observer_switch_times.front());
  CHECK(j.at("final_abs_e_o").get<double>() == std::abs(lib.e_o.back()));
  json modes = json::object();
  for (const auto& [name, seconds] : lib.mode_time_s) modes[name] = seconds;
  CHECK(j.at("mode_time_s") == modes);
  json ee = json::object();
  for (const std::string& label : labels_within(t_end))
    ee[label] = nearest(lib.t, std::stod(label), [&](std::size_t i) { return (lib.x[i] - lib.xhat[i]).squaredNorm(); });
  CHECK(j.at("error_norm_sq_at") == ee);
}

// The CSV of `observe beam --out` against the JSON of the same run and against the definitions;
// `lib` (the same run through the library) gives the plant's switch times, which the JSON does not list.
void check_beam_csv(const CsvColumns& csv, const json& j, const PwlExperimentResult& lib) {
  const bool sampled = j.at("mode") == "sampled";
  const double h = j.at("h").get<double>(), t_end = j.at("t_end").get<double>();
  REQUIRE(csv.header == std::vector<std::string>{"t", "y2", "yhat2", "e_o", "q_mid", "qhat_mid", "error_mode"});
  const std::vector<double> t = csv.column("t"), y2 = csv.column("y2"), yhat2 = csv.column("yhat2"), e_o = csv.column("e_o");
  const std::vector<double> q = csv.column("q_mid"), qhat = csv.column("qhat_mid");
  const std::vector<std::string> modes = csv.text_column("error_mode");
  const std::size_t n = csv.size();

  // Time grid. Sampled: exactly the samples k h, k = 0 .. floor(t_end / h). Monolithic (--h is the
  // output interval): the grid k h plus two rows at each event (before and after, the same time).
  const long samples = std::lround(std::floor(t_end / h + 1e-9));
  CHECK(t.front() == 0.0);
  CHECK(std::abs(t.back() - static_cast<double>(samples) * h) <= printed_9g * t_end);
  long grid_rows = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double k = std::round(t[i] / h);
    const bool on_grid = std::abs(t[i] - k * h) <= printed_9g * std::max(t[i], h);
    const bool repeated = (i > 0 && t[i] == t[i - 1]) || (i + 1 < n && t[i + 1] == t[i]);
    if (i > 0) REQUIRE(t[i] >= t[i - 1]);
    if (sampled) {
      INFO("row " << i << ": t = " << t[i]);
      CHECK(std::abs(t[i] - static_cast<double>(i) * h) <= printed_9g * std::max(t[i], h));
    } else {
      INFO("row " << i << ": t = " << t[i]);
      CHECK((on_grid || repeated));
    }
    grid_rows += on_grid && !repeated;
  }
  if (sampled) CHECK(n == static_cast<std::size_t>(samples + 1));
  if (!sampled) {
    CHECK(grid_rows >= samples);  // every output time is there (an event may fall on one)
    // Modes change only at events, each recorded as a pair of rows at its time (two events less
    // than 1e-9 s apart print the same time, so "the same printed time" is the test).
    int changes_between_grid_rows = 0;
    for (std::size_t i = 1; i < n; ++i) changes_between_grid_rows += modes[i] != modes[i - 1] && t[i] != t[i - 1];
    CHECK(changes_between_grid_rows == 0);
  }

  // e_o = yhat2 - y2 on every row: each of the three printed values is within 5e-9 of its own size.
  int e_o_bad = 0;
  for (std::size_t i = 0; i < n; ++i)
    if (std::abs(e_o[i] - (yhat2[i] - y2[i])) > printed_9g * (std::abs(e_o[i]) + std::abs(yhat2[i]) + std::abs(y2[i])) * (1 + 1e-12))
      ++e_o_bad;
  CHECK(e_o_bad == 0);

  // Each component's mode is the side of its plane H'x = q_mid: mode1 for q_mid <= 0 (spring in
  // contact), mode2 for q_mid > 0. Rows within 1e-12 m of the plane are left out: CVODE puts an
  // event where |q_mid| is below its root-finding accuracy, about 100 ulp of t times the plane's
  // speed (|dq_mid/dt| < 1 m/s here), 1e-13 m, so 1e-12 m is clearly one side.
  int plant_wrong = 0, observer_wrong = 0, plant_checked = 0, observer_checked = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (std::abs(q[i]) > 1e-12) {
      ++plant_checked;
      plant_wrong += plant_part(modes[i]) != (q[i] > 0 ? "mode2" : "mode1");
    }
    if (std::abs(qhat[i]) > 1e-12) {
      ++observer_checked;
      observer_wrong += observer_part(modes[i]) != (qhat[i] > 0 ? "mode2" : "mode1");
    }
  }
  CHECK(plant_wrong == 0);
  CHECK(observer_wrong == 0);
  CHECK(plant_checked > static_cast<int>(n) / 2);
  CHECK(observer_checked > static_cast<int>(n) / 2);

  // Settling time by its definition (README): the last t where |e_o| > 1 % of its peak. The
  // recomputation picks a CSV time, printed to 9 digits.
  double peak = 0.0;
  for (double e : e_o) peak = std::max(peak, std::abs(e));
  double settling = t.front();
  for (std::size_t i = n; i-- > 0;)
    if (std::abs(e_o[i]) > 0.01 * peak) {
      settling = t[i];
      break;
    }
  CHECK(std::abs(settling - j.at("settling_time_s").get<double>()) <= printed_9g * t_end);
  CHECK(std::abs(std::abs(e_o.back()) - j.at("final_abs_e_o").get<double>()) <= printed_9g * std::abs(e_o.back()));

  // Switches: changes of each component's mode between consecutive rows. Monolithic: every event
  // is in the CSV, so the counts are exact, and the first change is at the first switch time.
  // Sampled: the observer's switches are by definition its changes between samples (exact); the
  // plant's are its events, and its mode at t_k differs from that at t_k-1 exactly when an odd
  // number of them fell in (t_k-1, t_k].
  long plant_changes = 0, observer_changes = 0;
  double first_plant_row = -1.0, first_observer_row = -1.0;
  for (std::size_t i = 1; i < n; ++i) {
    if (plant_part(modes[i]) != plant_part(modes[i - 1])) {
      ++plant_changes;
      if (first_plant_row < 0) first_plant_row = t[i];
    }
    if (observer_part(modes[i]) != observer_part(modes[i - 1])) {
      ++observer_changes;
      if (first_observer_row < 0) first_observer_row = t[i];
    }
  }
  const double first_plant = j.at("first_plant_switch_s").get<double>(), first_observer = j.at("first_observer_switch_s").get<double>();
  CHECK(observer_changes == j.at("observer_switches").get<long>());
  CHECK(static_cast<long>(lib.plant_switch_times.size()) == j.at("plant_switches").get<long>());
  if (sampled) {
    std::map<long, int> per_interval;
    for (double ts : lib.plant_switch_times) ++per_interval[static_cast<long>(std::ceil(ts / h - 1e-9))];
    long odd = 0;
    for (const auto& [k, count] : per_interval) odd += count % 2;
    CHECK(plant_changes == odd);
    // A switch between samples t_{k-1} and t_k shows at row k; the observer's happens at a sample.
    CHECK(first_plant > first_plant_row - h - printed_9g);
    CHECK(first_plant <= first_plant_row + printed_9g);
    CHECK(std::abs(first_observer - first_observer_row) <= printed_9g * std::max(1.0, first_observer));
  } else {
    CHECK(plant_changes == j.at("plant_switches").get<long>());
    CHECK(std::abs(first_plant - first_plant_row) <= printed_9g * first_plant);
    CHECK(std::abs(first_observer - first_observer_row) <= printed_9g * first_observer);
  }

  // Time shares of each error mode "plant|observer": each row's mode holds until the next row
  // (a pair of event rows has zero length between them). Every time is printed within 5e-9 t_end,
  // and a share's sum telescopes except at each change of mode: at most 2 errors per change.
  std::map<std::string, double> shares;
  long mode_changes = 0;
  for (std::size_t i = 0; i + 1 < n; ++i) {
    shares[modes[i]] += t[i + 1] - t[i];
    mode_changes += modes[i + 1] != modes[i];
  }
  const double share_tolerance = 2.0 * printed_9g * t_end * static_cast<double>(mode_changes + 2);
  double total = 0.0;
  for (const auto& [name, seconds] : j.at("mode_time_s").items()) {
    INFO("mode " << name);
    CHECK(std::abs(shares[name] - seconds.get<double>()) <= share_tolerance);
    total += seconds.get<double>();
  }
  CHECK(shares.size() == j.at("mode_time_s").size());
  // They add up to the run: t_end, or the last sample of a sampled run, to rounding.
  CHECK(std::abs(total - static_cast<double>(samples) * h) <= 1e-9 * t_end);
}

// ---- rotor --------------------------------------------------------------------------------------

// The JSON of `observe rotor` against the library's run: equal.
void check_rotor_against_library(const json& j, const LibraryRotor& lib, const RotorGains& gains, double t_end) {
  const LureExperimentResult& r = lib.result;
  CHECK(j.at("gain_values").at("L") == column_json(gains.L));
  CHECK(j.at("gain_values").at("K") == column_json(gains.K));
  CHECK(j.at("gains_certified").get<bool>() == lib.check.ok());
  CHECK(j.at("loop_slope").get<double>() == r.loop_slope);
  CHECK(j.at("bound_holds").get<bool>() == r.bound_holds);
  CHECK(j.at("max_error_to_bound_ratio").get<double>() == r.max_bound_ratio);
  CHECK(j.at("bound").at("prefactor").get<double>() == lib.check.bound.prefactor);
  CHECK(j.at("bound").at("rate").get<double>() == lib.check.bound.rate);
  CHECK(j.at("printed_eq12_rate").get<double>() == lib.check.certificate.paper_eq12_rate);
  CHECK(j.at("printed_eq12_exceeded").get<bool>() == r.printed_bound_exceeded);
  CHECK(j.at("plant_switches").get<long>() == r.plant_switches);
  CHECK(j.at("observer_switches").get<long>() == r.observer_switches);
  const json& c = j.at("stick_slip");
  CHECK(c.at("complete").get<bool>() == r.stick_slip.complete);
  CHECK(c.at("stick_entries_s").get<std::vector<double>>() == r.stick_slip.stick_entries);
  CHECK(c.at("stick_exits_s").get<std::vector<double>>() == r.stick_slip.stick_exits);
  if (r.stick_slip.complete) {
    CHECK(c.at("period_s").get<double>() == r.stick_slip.period_s);
    CHECK(c.at("stick_duration_s").get<double>() == r.stick_slip.stick_duration_s);
  }
  json ee = json::object();
  for (const std::string& label : labels_within(t_end)) ee[label] = r.error_norm_sq_at(std::stod(label));
  CHECK(j.at("error_norm_sq_at") == ee);
}

// The CSV of `observe rotor --out` against its JSON and the definitions.
void check_rotor_csv(const CsvColumns& csv, const json& j) {
  const bool sampled = j.at("mode") == "sampled";
  const double h = j.at("h").get<double>(), t_end = j.at("t_end").get<double>();
  REQUIRE(csv.header == std::vector<std::string>{"t", "x1", "x2", "x3", "xhat1", "xhat2", "xhat3", "ete", "bound"});
  const std::vector<double> t = csv.column("t"), ete = csv.column("ete"), bound = csv.column("bound");
  std::vector<std::vector<double>> x, xhat;
  for (const char* k : {"1", "2", "3"}) {
    x.push_back(csv.column(std::string("x") + k));
    xhat.push_back(csv.column(std::string("xhat") + k));
  }
  const std::size_t n = csv.size();
  // Samples: every step (Moreau) or sample period (sampled) h, one row per 1e-3 s when h < 1e-3,
  // and (Moreau) a row at each phase change; every time is a multiple of h, increasing.
  const int every = std::max(1, static_cast<int>(std::lround(1e-3 / h)));
  const long steps = std::lround(std::floor(t_end / h + 1e-9));
  CHECK(t.front() == 0.0);
  CHECK(std::abs(t.back() - static_cast<double>(steps) * h) <= printed_9g * t_end);
  for (std::size_t i = 0; i < n; ++i) {
    INFO("row " << i << ": t = " << t[i]);
    if (i > 0) REQUIRE(t[i] > t[i - 1]);
    CHECK(std::abs(t[i] - std::round(t[i] / h) * h) <= printed_9g * std::max(t[i], h));
  }
  const std::size_t regular = static_cast<std::size_t>(steps / every) + 1 + (steps % every != 0);
  if (sampled) CHECK(n == regular);
  else CHECK(n >= regular);

  // e'e = sum_i (x_i - xhat_i)^2 on every row. With each printed value within 5e-9 of its size,
  // d_i = x_i - xhat_i is within 5e-9 (|x_i| + |xhat_i|), so d_i^2 within 2 |d_i| that (and
  // the square of it, negligible), and the printed e'e within 5e-9 of itself.
  int ete_bad = 0;
  for (std::size_t r = 0; r < n; ++r) {
    double sum = 0.0, tolerance = printed_9g * ete[r];
    for (int i = 0; i < 3; ++i) {
      const double d = x[i][r] - xhat[i][r];
      sum += d * d;
      const double dd = printed_9g * (std::abs(x[i][r]) + std::abs(xhat[i][r]));
      tolerance += 2.0 * std::abs(d) * dd + dd * dd;
    }
    ete_bad += std::abs(sum - ete[r]) > tolerance * (1 + 1e-12) + 1e-300;
  }
  CHECK(ete_bad == 0);

  // e'e(t) at the README's times: the CSV row nearest to t.
  for (const auto& [label, value] : j.at("error_norm_sq_at").items()) {
    INFO("e'e(" << label << ")");
    const double at_row = nearest(t, std::stod(label), [&](std::size_t i) { return ete[i]; });
    CHECK(std::abs(at_row - value.get<double>()) <= printed_9g * value.get<double>());
  }

  // The certified bound: prefactor e'e(0) exp(-rate t) (bound (12) with the certified rate), and
  // e'e under it on every row exactly when the JSON says it holds; the largest ratio agrees to
  // the printing of the two values it divides (1e-8), below the 1e-24 e'e(0) floor below which e'e is rounding.
  if (j.at("gains_certified").get<bool>()) {
    const double prefactor = j.at("bound").at("prefactor").get<double>(), rate = j.at("bound").at("rate").get<double>();
    const double ete0 = ete.front();
    int bound_bad = 0;
    double max_ratio = 0.0;
    bool holds = true;
    for (std::size_t r = 0; r < n; ++r) {
      const double b = prefactor * ete0 * std::exp(-rate * t[r]);
      // t printed within 5e-9 t: exp(-rate t) within rate 5e-9 t of itself.
      bound_bad += std::abs(b - bound[r]) > (printed_9g * (1.0 + rate * t[r]) + printed_9g) * b;
      const double floor = 1e-24 * ete0;
      max_ratio = std::max(max_ratio, ete[r] / (bound[r] + floor));
      holds = holds && ete[r] <= bound[r] + floor;
    }
    CHECK(bound_bad == 0);
    CHECK(holds == j.at("bound_holds").get<bool>());
    CHECK(std::abs(max_ratio - j.at("max_error_to_bound_ratio").get<double>()) <= 2.0 * printed_9g * max_ratio);
  } else {
    CHECK_FALSE(j.at("bound_holds").get<bool>());
  }

  // Stick phases of the plant: the lower disc sticks when its speed x3 is exactly 0 (the
  // set-valued law holds it there in both paradigms). Monolithic: a phase change happens at a
  // step, and every one is a row, so the times agree to printing. Sampled: the plant is
  // event-driven, so an entry (exit) lies between the last row with x3 != 0 (= 0) and the next.
  std::vector<double> entries, exits;
  for (std::size_t r = 0; r < n; ++r) {
    const bool stuck = x[2][r] == 0.0;
    const bool was = r > 0 && x[2][r - 1] == 0.0;
    if (stuck && (r == 0 || !was)) entries.push_back(t[r]);
    if (!stuck && was) exits.push_back(t[r]);
  }
  const std::vector<double> json_entries = j.at("stick_slip").at("stick_entries_s").get<std::vector<double>>();
  const std::vector<double> json_exits = j.at("stick_slip").at("stick_exits_s").get<std::vector<double>>();
  REQUIRE(entries.size() == json_entries.size());
  REQUIRE(exits.size() == json_exits.size());
  const double window = sampled ? h * every : 0.0;
  for (std::size_t k = 0; k < entries.size(); ++k) {
    INFO("stick entry " << k << ": CSV row " << entries[k] << ", JSON " << json_entries[k]);
    CHECK(json_entries[k] <= entries[k] + printed_9g * t_end);
    CHECK(json_entries[k] >= entries[k] - window - printed_9g * t_end);
  }
  for (std::size_t k = 0; k < exits.size(); ++k) {
    INFO("stick exit " << k << ": CSV row " << exits[k] << ", JSON " << json_exits[k]);
    CHECK(json_exits[k] <= exits[k] + printed_9g * t_end);
    CHECK(json_exits[k] >= exits[k] - window - printed_9g * t_end);
  }
  // The last cycle by its definition (last_stick_slip_cycle, the same for both ways): a stick
  // phase that starts the run at t = 0 was not entered and does not begin a cycle; the cycle is
  // the last two entered phases, the first of them closed.
  const json& c = j.at("stick_slip");
  std::vector<double> entered;
  for (double e : json_entries)
    if (e != t.front()) entered.push_back(e);
  CHECK(c.at("complete").get<bool>() == (entered.size() >= 2));
  if (c.at("complete").get<bool>() && entered.size() >= 2) {
    const std::size_t k = entered.size();
    const auto exit_after = std::upper_bound(json_exits.begin(), json_exits.end(), entered[k - 2]);
    REQUIRE(exit_after != json_exits.end());
    CHECK(c.at("period_s").get<double>() == entered[k - 1] - entered[k - 2]);
    CHECK(c.at("stick_duration_s").get<double>() == *exit_after - entered[k - 2]);
  } else {
    CHECK(c.at("period_s").is_null());
  }
}

}  // namespace

TEST_CASE("cli: observe beam at its defaults, both ways: the library's run, its CSV, the README's settling times", "[cli][observe]") {
  const fs::path dir = scratch_directory("observe_beam_defaults");
  for (const std::string mode : {"monolithic", "sampled"}) {
    INFO("--mode " << mode);
    const json j = run_json({"observe", "beam", "--mode", mode, "--out", dir.string()});
    // The defaults the README and --help state: the paper's 2 s, h = 1e-4, the paper's gains.
    CHECK(j.at("system") == "beam");
    CHECK(j.at("mode") == mode);
    CHECK(j.at("t_end").get<double>() == 2.0);
    CHECK(j.at("h").get<double>() == 1e-4);
    CHECK(j.at("gains") == "paper");
    CHECK_FALSE(j.at("gains_certified").get<bool>());  // README: the paper's beam gains fail (4a)-(4b)
    REQUIRE(j.at("findings").size() == 1);
    CHECK_THAT(j.at("findings")[0].get<std::string>(), Catch::Contains("fail the LMIs (4a)-(4b)"));
    const ObserverIntegration integration = mode == "sampled" ? ObserverIntegration::sampled : ObserverIntegration::monolithic;
    const PwlExperimentResult lib = library_beam(integration, 1e-4, 2.0, paper_beam_gains());
    check_beam_against_library(j, lib, 2.0);
    CHECK(j.at("csv") == (dir / ("beam_" + mode + ".csv")).string());
    check_beam_csv(read_columns(dir / ("beam_" + mode + ".csv")), j, lib);
    // README: settling time 0.64 s monolithic, 0.72 s sampled (two digits: within 0.005 s).
    CHECK(std::abs(j.at("settling_time_s").get<double>() - (mode == "sampled" ? 0.72 : 0.64)) <= 0.005);
  }
}

TEST_CASE("cli: observe beam --h --t-end, both ways: the grid, the library's run and the CSV", "[cli][observe]") {
  const fs::path dir = scratch_directory("observe_beam_h");
  struct Case {
    std::string mode;
    double h;
    std::string h_text;
  };
  for (const Case& c : {Case{"monolithic", 5e-4, "5e-4"}, Case{"sampled", 2e-4, "2e-4"}}) {
    INFO("--mode " << c.mode << " --h " << c.h_text);
    const json j = run_json({"observe", "beam", "--mode", c.mode, "--h", c.h_text, "--t-end", "0.55", "--out", dir.string()});
    CHECK(j.at("h").get<double>() == c.h);
    CHECK(j.at("t_end").get<double>() == 0.55);
    const ObserverIntegration integration = c.mode == "sampled" ? ObserverIntegration::sampled : ObserverIntegration::monolithic;
    const PwlExperimentResult lib = library_beam(integration, c.h, 0.55, paper_beam_gains());
    check_beam_against_library(j, lib, 0.55);
    check_beam_csv(read_columns(dir / ("beam_" + c.mode + ".csv")), j, lib);
  }
}

TEST_CASE("cli: observe rotor at its defaults, both ways: the library's run, its CSV, the certified bound, the README's cycle",
          "[cli][observe]") {
  const fs::path dir = scratch_directory("observe_rotor_defaults");
  // The bound the design command certifies for the paper's gains (README: alpha = 0.373 1/s).
  const json design = run_json({"design", "rotor", "--verify-paper"});
  for (const std::string mode : {"monolithic", "sampled"}) {
    INFO("--mode " << mode);
    const json j = run_json({"observe", "rotor", "--mode", mode, "--out", dir.string()});
    CHECK(j.at("system") == "rotor");
    CHECK(j.at("mode") == mode);
    CHECK(j.at("t_end").get<double>() == 10.0);  // the paper's 10 s
    CHECK(j.at("h").get<double>() == 1e-3);
    CHECK(j.at("gains") == "paper");
    CHECK(j.at("gains_certified").get<bool>());
    CHECK(j.at("bound").at("rate").get<double>() == design.at("bound").at("rate").get<double>());
    CHECK(j.at("bound").at("prefactor").get<double>() == design.at("bound").at("prefactor").get<double>());
    CHECK(j.at("loop_slope").get<double>() == design.at("problem").at("m").get<double>());
    CHECK(std::abs(j.at("bound").at("rate").get<double>() - 0.373) <= 0.0005);  // README, three digits
    const ObserverIntegration integration = mode == "sampled" ? ObserverIntegration::sampled : ObserverIntegration::monolithic;
    check_rotor_against_library(j, library_rotor(integration, 1e-3, 10.0, paper_rotor_gains()), paper_rotor_gains(), 10.0);
    CHECK(j.at("csv") == (dir / ("rotor_" + mode + ".csv")).string());
    check_rotor_csv(read_columns(dir / ("rotor_" + mode + ".csv")), j);
    // README: e'e under the certified bound, paper gains, both ways.
    CHECK(j.at("bound_holds").get<bool>());
    REQUIRE(j.at("stick_slip").at("complete").get<bool>());
    if (mode == "sampled") {
      // README: period 4.463 s with 0.779 s of stick (the exact plant; three decimals: within 5e-4 s).
      CHECK(std::abs(j.at("stick_slip").at("period_s").get<double>() - 4.463) <= 5e-4);
      CHECK(std::abs(j.at("stick_slip").at("stick_duration_s").get<double>() - 0.779) <= 5e-4);
    }
  }
}

TEST_CASE("cli: observe rotor --h --t-end, both ways: the grid, the library's run and the CSV", "[cli][observe]") {
  const fs::path dir = scratch_directory("observe_rotor_h");
  struct Case {
    std::string mode;
    double h;
    std::string h_text;
  };
  // 5e-4: Moreau records every second step (one row per 1e-3 s) plus the phase changes; 2e-3: the
  // observer samples slower than the default.
  for (const Case& c : {Case{"monolithic", 5e-4, "5e-4"}, Case{"sampled", 2e-3, "2e-3"}, Case{"sampled", 5e-4, "5e-4"}}) {
    INFO("--mode " << c.mode << " --h " << c.h_text);
    const json j = run_json({"observe", "rotor", "--mode", c.mode, "--h", c.h_text, "--t-end", "5.5", "--out", dir.string()});
    CHECK(j.at("h").get<double>() == c.h);
    CHECK(j.at("t_end").get<double>() == 5.5);
    const ObserverIntegration integration = c.mode == "sampled" ? ObserverIntegration::sampled : ObserverIntegration::monolithic;
    check_rotor_against_library(j, library_rotor(integration, c.h, 5.5, paper_rotor_gains()), paper_rotor_gains(), 5.5);
    check_rotor_csv(read_columns(dir / ("rotor_" + c.mode + ".csv")), j);
  }
}

TEST_CASE("cli: observe --gains designed and --gains FILE from hysim design --json give the same run", "[cli][observe]") {
  const fs::path dir = scratch_directory("observe_gains_designed");
  for (const std::string system : {"beam", "rotor"}) {
    INFO(system);
    const Run design = run_hysim({"design", system, "--json"});
    REQUIRE(design.exit_code == 0);
    const fs::path file = dir / (system + "_gains.json");
    std::ofstream(file) << design.out;
    const std::string t_end = system == "beam" ? "0.4" : "5.5";
    for (const std::string mode : {"monolithic", "sampled"}) {
      INFO("--mode " << mode);
      const json designed = run_json({"observe", system, "--mode", mode, "--t-end", t_end, "--gains", "designed"});
      const json from_file = run_json({"observe", system, "--mode", mode, "--t-end", t_end, "--gains", file.string()});
      CHECK(designed.at("gains") == "designed");
      CHECK(from_file.at("gains") == file.string());
      CHECK(designed.at("gains_certified").get<bool>());
      CHECK(figures(from_file) == figures(designed));
      // ... and both are the library's run with the library's design.
      const ObserverIntegration integration = mode == "sampled" ? ObserverIntegration::sampled : ObserverIntegration::monolithic;
      if (system == "beam") {
        check_beam_against_library(designed, library_beam(integration, 1e-4, 0.4, designed_beam_gains()), 0.4);
      } else {
        const RotorGains gains = designed_rotor_gains();
        check_rotor_against_library(designed, library_rotor(integration, 1e-3, 5.5, gains), gains, 5.5);
        // A certified bound that the run breaks is a finding, not only a false in the JSON.
        bool said = false;
        for (const json& f : designed.at("findings")) said = said || f.get<std::string>().starts_with("e'e exceeds the certified bound");
        CHECK(said == !designed.at("bound_holds").get<bool>());
      }
    }
  }
}

TEST_CASE("cli: observe --gains FILE with the paper's gains written by hand gives the --gains paper run", "[cli][observe]") {
  const fs::path dir = scratch_directory("observe_gains_file");
  const std::vector<Matrix> beam = paper_beam_gains();
  const RotorGains rotor = paper_rotor_gains();
  // The gains file (docs/gains-file.md) with each column both ways it may be written: a flat
  // array, and rows of one entry each.
  json rows_L1 = json::array(), rows_L2 = json::array();
  for (Eigen::Index i = 0; i < beam[0].rows(); ++i) {
    rows_L1.push_back({beam[0](i, 0)});
    rows_L2.push_back({beam[1](i, 0)});
  }
  std::ofstream(dir / "beam_flat.json") << json{{"gains", {{"L1", column_json(beam[0])}, {"L2", column_json(beam[1])}}}}.dump();
  std::ofstream(dir / "beam_rows.json") << json{{"gains", {{"L1", rows_L1}, {"L2", rows_L2}}}}.dump();
  std::ofstream(dir / "rotor_flat.json") << json{{"gains", {{"L", column_json(rotor.L)}, {"K", column_json(rotor.K)}}}}.dump();
  struct Case {
    std::string system, file, t_end;
  };
  for (const Case& c : {Case{"beam", "beam_flat.json", "0.3"}, Case{"beam", "beam_rows.json", "0.3"}, Case{"rotor", "rotor_flat.json", "3"}}) {
    INFO(c.system << " --gains " << c.file);
    const json paper = run_json({"observe", c.system, "--mode", "sampled", "--t-end", c.t_end});
    json from_file = run_json({"observe", c.system, "--mode", "sampled", "--t-end", c.t_end, "--gains", (dir / c.file).string()});
    CHECK(from_file.at("gains_certified") == paper.at("gains_certified"));
    if (c.system == "beam") {
      // The same verdict, worded for gains that are not the paper's by name.
      REQUIRE(from_file.at("findings").size() == 1);
      CHECK_THAT(from_file.at("findings")[0].get<std::string>(), Catch::Contains("the given gains fail (4a)-(4b)"));
      from_file["findings"] = paper.at("findings");
    }
    CHECK(figures(from_file) == figures(paper));
  }
}

TEST_CASE("cli: observe without --json prints the figures of the --json run", "[cli][observe]") {
  for (const std::string system : {"beam", "rotor"}) {
    INFO(system);
    const std::vector<std::string> args{"observe", system, "--mode", "sampled", "--t-end", system == "beam" ? "0.3" : "3"};
    const json j = run_json(args);
    const Run text = run_hysim(args);
    INFO(text.out << text.err);
    REQUIRE(text.exit_code == 0);
    // One line per key: "<key padded to 26> <the value as JSON>", then "finding: <text>" lines.
    json parsed = json::object();
    std::vector<std::string> findings;
    std::istringstream lines(text.out);
    for (std::string line; std::getline(lines, line);) {
      if (line.starts_with("finding: ")) {
        findings.push_back(line.substr(9));
        continue;
      }
      const std::size_t space = line.find(' ');
      REQUIRE(space != std::string::npos);
      parsed[line.substr(0, space)] = json::parse(line.substr(line.find_first_not_of(' ', space)));
    }
    parsed["findings"] = findings;
    CHECK(figures(parsed) == figures(j));
    CHECK(parsed.size() == j.size());
  }
}

TEST_CASE("cli: observe rotor both ways agrees on the stick-slip cycle: none before the second entered stick phase", "[cli][observe]") {
  // The plant starts at rest, stuck (x3 = 0): that phase was not entered, so it does not begin a
  // cycle. Stick is entered at 4.53 s and 8.99 s: a run of 6 s has one entered stick phase and no
  // cycle, a run of 10 s the cycle 4.53 s -> 8.99 s. Both ways must say so (the Moreau run used
  // to report the stretch from the initial rest to 4.53 s as a cycle of period 4.533 s).
  for (const std::string t_end : {"6", "10"}) {
    for (const std::string mode : {"monolithic", "sampled"}) {
      INFO("--t-end " << t_end << " --mode " << mode);
      const json j = run_json({"observe", "rotor", "--mode", mode, "--t-end", t_end});
      const json& c = j.at("stick_slip");
      CHECK(c.at("stick_entries_s")[0].get<double>() == 0.0);
      CHECK(c.at("complete").get<bool>() == (t_end == "10"));
      if (t_end == "10") {
        // Entries 2 and 3 (0-based 1, 2), the first exit after entry 1.
        const double entry1 = c.at("stick_entries_s")[1].get<double>(), entry2 = c.at("stick_entries_s")[2].get<double>();
        CHECK(c.at("period_s").get<double>() == entry2 - entry1);
        CHECK(c.at("stick_duration_s").get<double>() == c.at("stick_exits_s")[1].get<double>() - entry1);
      } else {
        CHECK(c.at("period_s").is_null());
        CHECK(c.at("stick_entries_s").size() == 2);
      }
    }
  }
}
