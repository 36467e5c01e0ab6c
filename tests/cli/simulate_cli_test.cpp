// `hysim simulate` with the options the README and docs/inclusions.md show, its numbers against
// closed forms and the library's runs:
//   bouncing-ball --t-end 5 --rtol 1e-10 [--atol A] [--method bdf|adams] [--max-jumps N]
//     [--max-steps N] [--output-interval DT] [--out arc.csv] [--events-out events.csv] [--json]
//   belt-friction --solver moreau [--h H] [--theta T] [--t-end T] [--json]
//   belt-friction --solver event [--rtol R] [--atol A] [--method bdf|adams] [--out belt.csv]
// (--param / --x0 and the text summary: cli_bad_input_test.)
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cli_checks.hpp"
#include "hysim/core/set_valued/loop_transformation.hpp"
#include "hysim/models/belt_friction.hpp"
#include "hysim/models/bouncing_ball.hpp"
#include "hysim/models/inclusion_model.hpp"
#include "hysim/solvers/event_driven.hpp"
#include "hysim/solvers/moreau.hpp"
#include "run_hysim.hpp"

namespace fs = std::filesystem;
using nlohmann::json;
using namespace hysim;
using namespace hysim::test;

namespace {

Run run_checked(const std::vector<std::string>& args, int code = 0) {
  const Run run = run_hysim(args);
  INFO(show(args) << "\nstdout: " << run.out << "\nstderr: " << run.err);
  REQUIRE_FALSE(run.timed_out);
  REQUIRE(run.exit_code == code);
  return run;
}

// Bouncing ball from rest at h0 = 1 m (g = 9.81, e = 0.8), closed forms: impact k at t_k (the
// library's bouncing_ball_impact_time, t1 (1 + 2 (e + ... + e^(k-1))), t1 = sqrt(2 h0 / g)),
// rebound speed v_k = e^k g t1, and between impacts k and k+1 a parabola.
struct Ball {
  models::BouncingBallParameters p;
  double t1 = std::sqrt(2.0 / p.gravity);
  double impact(int k) const { return models::bouncing_ball_impact_time(p, 1.0, k); }
  double rebound(int k) const { return std::pow(p.restitution, k) * p.gravity * t1; }
  // The state after j impacts at time t.
  std::pair<double, double> state(int j, double t) const {
    if (j == 0) return {1.0 - 0.5 * p.gravity * t * t, -p.gravity * t};
    const double s = t - impact(j), v = rebound(j);
    return {v * s - 0.5 * p.gravity * s * s, v - p.gravity * s};
  }
};

// How far the event-driven run may be from the closed forms over the first 20 impacts, with
// rtol = 1e-10 on heights up to 1 m: CVODE keeps each flight's height error to about rtol x 1 m
// (atol 1e-14 is far below), which moves an impact by that over the impact speed, at least
// e^20 g t1 = 0.051 m/s for the first 20: 2e-9 s each; the flight times add, so 20 x 2e-9 = 4e-8 s.
// (The rows' heights: that time error times speeds of at most g t1 = 4.43 m/s, plus rtol x 1 m.)
constexpr int checked_impacts = 20;
constexpr double impact_time_tolerance = 4e-8;

void check_ball_run(const json& j, const fs::path& arc_csv, const fs::path& events_csv, double output_interval, long max_jumps) {
  const Ball ball;
  const json& events = j.at("events");
  REQUIRE(events.size() >= static_cast<std::size_t>(std::min<long>(max_jumps, checked_impacts)));
  CHECK(j.at("jumps").get<std::size_t>() == events.size());
  // Impacts, then (once the accumulation is completed) the move to persistent contact at t_inf.
  std::size_t impacts = events.size();
  if (!events.empty() && events.back().at("guard") == "free->contact") {
    impacts = events.size() - 1;
    CHECK(events.back().at("x_plus").at("h").get<double>() == 0.0);
    CHECK(events.back().at("x_plus").at("v").get<double>() == 0.0);
    CHECK(events.back().at("to") == "contact");
  }
  for (std::size_t k = 0; k < impacts; ++k) {
    const json& e = events[k];
    INFO("impact " << k + 1 << " at " << e.at("t").get<double>());
    CHECK(e.at("guard") == "impact");
    CHECK(e.at("j").get<std::size_t>() == k);
    // The reset: h+ = 0, v+ = -e v- (one product: exact to an ulp).
    CHECK(e.at("x_plus").at("h").get<double>() == 0.0);
    const double v_minus = e.at("x_minus").at("v").get<double>(), v_plus = e.at("x_plus").at("v").get<double>();
    CHECK(std::abs(v_plus + ball.p.restitution * v_minus) <= eps * std::abs(v_plus));
    if (k < static_cast<std::size_t>(checked_impacts)) {
      CHECK(std::abs(e.at("t").get<double>() - ball.impact(static_cast<int>(k) + 1)) <= impact_time_tolerance);
      CHECK(std::abs(v_plus - ball.rebound(static_cast<int>(k) + 1)) <= ball.p.gravity * impact_time_tolerance + 1e-9);
    }
  }
  // The events CSV is the JSON's events (both print doubles exactly: equal).
  const CsvColumns ev = read_columns(events_csv);
  REQUIRE(ev.header == std::vector<std::string>{"t", "j", "from", "to", "guard", "h_minus", "v_minus", "h_plus", "v_plus"});
  REQUIRE(ev.size() == events.size());
  for (std::size_t k = 0; k < ev.size(); ++k) {
    CHECK(std::stod(ev.rows[k][0]) == events[k].at("t").get<double>());
    CHECK(std::stod(ev.rows[k][6]) == events[k].at("x_minus").at("v").get<double>());
    CHECK(std::stod(ev.rows[k][8]) == events[k].at("x_plus").at("v").get<double>());
  }
  // The arc: rows at k DT and a pair at each impact (before and after, the same t, j and j + 1);
  // each row on its parabola.
  const CsvColumns arc = read_columns(arc_csv);
  REQUIRE(arc.header == std::vector<std::string>{"t", "j", "mode", "h", "v"});
  const std::vector<double> t = arc.column("t"), h = arc.column("h"), v = arc.column("v"), jj = arc.column("j");
  const double last_checked = events.size() >= static_cast<std::size_t>(checked_impacts) ? ball.impact(checked_impacts) : 1e300;
  long grid = 0, pairs = 0, off = 0, checked = 0;
  for (std::size_t i = 0; i < arc.size(); ++i) {
    const bool pair = (i + 1 < arc.size() && t[i + 1] == t[i]) || (i > 0 && t[i - 1] == t[i]);
    const double k = std::round(t[i] / output_interval);
    if (!pair) {
      ++grid;
      off += t[i] != k * output_interval && i + 1 != arc.size();  // the last row is the stop time
    } else {
      ++pairs;
    }
    if (t[i] <= last_checked) {
      ++checked;
      const auto [h_exact, v_exact] = ball.state(static_cast<int>(jj[i]), t[i]);
      INFO("row " << i << ": t = " << t[i] << ", j = " << jj[i]);
      CHECK(std::abs(h[i] - h_exact) <= 4.43 * impact_time_tolerance + 1e-10);
      CHECK(std::abs(v[i] - v_exact) <= ball.p.gravity * impact_time_tolerance + 1e-9);
    }
  }
  CHECK(off == 0);
  CHECK(pairs == 2 * static_cast<long>(events.size()));
  // Every grid time has its row, except inside a completed accumulation, whose bounces were not
  // simulated (no samples between the last impact and t_inf).
  double skipped = 0.0;
  if (j.contains("accumulations"))
    for (const json& z : j.at("accumulations")) skipped += z.at("t_inf").get<double>() - z.at("t_last_impact").get<double>();
  CHECK(grid >= static_cast<long>(std::floor(j.at("t_final").get<double>() / output_interval) - std::ceil(skipped / output_interval)));
  for (std::size_t i = 0; i < arc.size(); ++i)
    if (j.contains("accumulations"))
      for (const json& z : j.at("accumulations"))
        CHECK_FALSE((t[i] > z.at("t_last_impact").get<double>() && t[i] < z.at("t_inf").get<double>()));
  // Every grid row up to the 20th impact (or the end) was compared.
  CHECK(checked >= static_cast<long>(std::floor(std::min(j.at("t_final").get<double>(), last_checked) / output_interval)));
}

}  // namespace

TEST_CASE("cli: simulate bouncing-ball --t-end 5 --rtol 1e-10 --atol --method bdf and adams, --output-interval, --out, --events-out",
          "[cli][simulate]") {
  const fs::path dir = scratch_directory("simulate_ball");
  const Ball ball;
  for (const std::string method : {"bdf", "adams"}) {
    INFO("--method " << method);
    const fs::path arc = dir / (method + "_arc.csv"), events = dir / (method + "_events.csv");
    const Run run = run_checked({"simulate", "bouncing-ball", "--t-end", "5", "--rtol", "1e-10", "--atol", "1e-14", "--method", method,
                                 "--output-interval", "0.01", "--out", arc.string(), "--events-out", events.string(), "--json"});
    const json j = json::parse(run.out);
    CHECK(j.at("method") == method);
    CHECK(j.at("rtol").get<double>() == 1e-10);
    CHECK(j.at("atol").get<double>() == 1e-14);
    // README: the impacts accumulate at t_inf = 4.0637 s (4 decimals), t_inf = t1 (1 + 2 e / (1 - e));
    // the run completes the accumulation there (to 1e-9 at these tolerances) and reaches --t-end.
    CHECK(j.at("status") == "reached_end_time");
    CHECK(j.at("t_final").get<double>() == 5.0);
    const double t_inf = models::bouncing_ball_zeno_time(ball.p, 1.0);
    CHECK(std::abs(t_inf - 4.0637) <= 5e-5);
    REQUIRE(j.at("accumulations").size() == 1);
    CHECK(std::abs(j.at("accumulations")[0].at("t_inf").get<double>() - t_inf) <= 1e-9);
    CHECK(j.at("accumulations")[0].at("contact") == "floor");
    CHECK(j.at("final_state").at("h").get<double>() == 0.0);
    CHECK(j.at("final_state").at("v").get<double>() == 0.0);
    check_ball_run(j, arc, events, 0.01, 1000);
  }
}

TEST_CASE("cli: simulate bouncing-ball --max-jumps stops at that impact, --max-steps fails with exactly that many steps",
          "[cli][simulate]") {
  const fs::path dir = scratch_directory("simulate_ball_limits");
  const Ball ball;
  const fs::path arc = dir / "arc.csv", events = dir / "events.csv";
  const json j = json::parse(run_checked({"simulate", "bouncing-ball", "--t-end", "5", "--rtol", "1e-10", "--max-jumps", "7", "--output-interval",
                                          "0.05", "--out", arc.string(), "--events-out", events.string(), "--json"})
                                 .out);
  CHECK(j.at("status") == "jump_limit");
  REQUIRE(j.at("events").size() == 7);
  // The run ends at the 7th impact, with its rebound as the final state.
  CHECK(j.at("t_final").get<double>() == j.at("events")[6].at("t").get<double>());
  CHECK(std::abs(j.at("t_final").get<double>() - ball.impact(7)) <= impact_time_tolerance);
  CHECK(j.at("final_state").at("v").get<double>() == j.at("events")[6].at("x_plus").at("v").get<double>());
  CHECK(j.at("final_state").at("h").get<double>() == 0.0);
  check_ball_run(j, arc, events, 0.05, 7);

  const fs::path dir2 = scratch_directory("simulate_ball_steps");
  const Run failed = run_checked({"simulate", "bouncing-ball", "--max-steps", "20", "--out", (dir2 / "arc.csv").string(), "--json"}, 1);
  const json f = json::parse(failed.out);
  CHECK(f.at("status") == "solver_failure");
  CHECK(f.at("steps").get<long>() == 20);
  CHECK(f.at("t_final").get<double>() > 0.0);  // it ran, and stopped before --t-end 5 (the default)
  CHECK(f.at("t_final").get<double>() < 5.0);
  CHECK(directory_entries(dir2).empty());
}

namespace {

// Stick phases of the belt (m xddot + k x = -F(xdot - v_dr)): stuck to the belt, xdot = v_dr and
// x grows linearly until the spring force k x reaches F_s, so a stick phase entered at x_entry lasts
// (F_s / k - x_entry) / v_dr.
struct StickPhase {
  double entry = 0, exit = 0, x_entry = 0;
};

std::vector<StickPhase> stick_phases(const json& j) {
  std::vector<StickPhase> out;
  const json& events = j.at("events");
  for (std::size_t k = 0; k + 1 < events.size(); ++k)
    if (events[k].at("to") == "stick")
      out.push_back({events[k].at("t").get<double>(), events[k + 1].at("t").get<double>(), events[k].at("x_plus").at("x").get<double>()});
  return out;
}

}  // namespace

TEST_CASE("cli: simulate belt-friction --solver moreau --h --theta --t-end: the library's Moreau run, stick phases by the closed form",
          "[cli][simulate][inclusions]") {
  const models::BeltFrictionParameters p;
  const models::InclusionModel model = models::belt_friction_model();
  const LoopTransformation lt = loop_transform(model.inclusion);
  for (const std::string theta : {"1", "0.5"}) {
    INFO("--theta " << theta);
    // docs/inclusions.md: hysim simulate belt-friction --solver moreau --h 1e-3 --t-end 20 --json
    const json j = json::parse(run_checked({"simulate", "belt-friction", "--solver", "moreau", "--h", "1e-3", "--theta", theta, "--t-end", "20", "--json"}).out);
    CHECK(j.at("h").get<double>() == 1e-3);
    CHECK(j.at("theta").get<double>() == std::stod(theta));
    CHECK(j.at("t_final").get<double>() == 20.0);
    CHECK(j.at("steps").get<long>() == 20000);
    // The same scheme through the library: the same final state and phase changes.
    MoreauOptions options;
    options.t_end = 20.0;
    options.h = 1e-3;
    options.theta = std::stod(theta);
    options.record_every = 1000000;
    MoreauState state = make_moreau_state(lt.inclusion, model.x0, 0.0, model.input);
    HybridArc arc;
    const MoreauSummary s = simulate_moreau(lt.inclusion, state, options, arc);
    REQUIRE(s.ok());
    CHECK(j.at("final_state").at("x").get<double>() == state.x[0]);
    CHECK(j.at("final_state").at("xdot").get<double>() == state.x[1]);
    CHECK(j.at("jumps").get<long>() == s.jumps);
    REQUIRE(j.at("events").size() == arc.events().size());
    for (std::size_t k = 0; k < arc.events().size(); ++k) CHECK(j.at("events")[k].at("t").get<double>() == arc.events()[k].time);
    // Each stick phase lasts (F_s / k - x_entry) / v_dr: in stick the scheme moves x by exactly
    // h v_dr per step, and the phase ends at a step end, within one step of the spring force
    // passing F_s; theta = 1/2 weighs that force over the step, which can hold it one step
    // longer: within 2 h either way.
    const std::vector<StickPhase> phases = stick_phases(j);
    REQUIRE(phases.size() == 2);
    for (const StickPhase& ph : phases) {
      INFO("stick from " << ph.entry << " to " << ph.exit << ", x_entry = " << ph.x_entry);
      CHECK(std::abs((ph.exit - ph.entry) - (p.static_level / p.stiffness - ph.x_entry) / p.belt_velocity) <= 2e-3);
    }
  }
}

TEST_CASE("cli: simulate belt-friction --solver event --rtol --atol --method --out: the library's run, stick phases by the closed form",
          "[cli][simulate][inclusions]") {
  const fs::path dir = scratch_directory("simulate_belt_event");
  const models::BeltFrictionParameters p;
  const models::InclusionModel model = models::belt_friction_model();
  struct Case {
    std::vector<std::string> options;
    double rtol, atol;
    MultistepMethod method;
  };
  for (const Case& c : {Case{{"--rtol", "1e-10"}, 1e-10, 1e-10, MultistepMethod::bdf},
                        Case{{"--rtol", "1e-10", "--atol", "1e-12", "--method", "adams"}, 1e-10, 1e-12, MultistepMethod::adams}}) {
    INFO(show(c.options));
    // docs/inclusions.md: hysim simulate belt-friction --solver event --rtol 1e-10 --t-end 20 --json --out belt.csv
    std::vector<std::string> args{"simulate", "belt-friction", "--solver", "event"};
    args.insert(args.end(), c.options.begin(), c.options.end());
    const fs::path csv = dir / "belt.csv";
    for (const std::string a : {"--t-end", "20", "--json", "--out"}) args.push_back(a);
    args.push_back(csv.string());
    const json j = json::parse(run_checked(args).out);
    CHECK(j.at("rtol").get<double>() == c.rtol);
    CHECK(j.at("atol").get<double>() == c.atol);
    // The library's run: the stick/slip automaton on the event-driven solver, same tolerances.
    const HybridAutomaton automaton = models::stick_slip_automaton(model);
    Context ctx = automaton.make_context(model.x0, 0.0, model.input);
    EventDrivenOptions options;
    options.t_end = 20.0;
    options.rtol = c.rtol;
    options.atol = c.atol;
    options.method = c.method;
    HybridArc arc;
    const EventDrivenSummary s = simulate_event_driven(automaton, ctx, options, arc);
    REQUIRE(s.termination == Termination::reached_end_time);
    REQUIRE(j.at("events").size() == arc.events().size());
    for (std::size_t k = 0; k < arc.events().size(); ++k) CHECK(j.at("events")[k].at("t").get<double>() == arc.events()[k].time);
    CHECK(j.at("final_state").at("x").get<double>() == ctx.state()[0]);
    CHECK(j.at("steps").get<long>() == s.steps);
    // Stick phases by the closed form. The release guard k x - F_s is linear in t during stick,
    // so its root is located to CVODE's root tolerance (about 100 ulp of t); what remains is the
    // error of x_entry, rtol |x| + atol, over v_dr: with a factor 10 for global against local
    // error, 10 (rtol + atol) / v_dr.
    const std::vector<StickPhase> phases = stick_phases(j);
    REQUIRE(phases.size() == 2);
    for (const StickPhase& ph : phases) {
      INFO("stick from " << ph.entry << " to " << ph.exit << ", x_entry = " << ph.x_entry);
      CHECK(std::abs((ph.exit - ph.entry) - (p.static_level / p.stiffness - ph.x_entry) / p.belt_velocity) <=
            10.0 * (c.rtol + c.atol) / p.belt_velocity + 100 * eps * 20.0);
    }
    // The CSV: in every stick phase xdot = v_dr and x on its line x_entry + v_dr (t - t_entry)
    // (linear: the solver integrates it exactly up to rounding of t, 1e-13).
    const CsvColumns rows = read_columns(csv);
    REQUIRE(rows.header == std::vector<std::string>{"t", "j", "mode", "x", "xdot"});
    const std::vector<double> t = rows.column("t"), x = rows.column("x"), xdot = rows.column("xdot");
    const std::vector<std::string> mode = rows.text_column("mode");
    int in_stick = 0, off_line = 0;
    for (std::size_t i = 0; i < rows.size(); ++i) {
      if (mode[i] != "stick") continue;
      for (const StickPhase& ph : phases)
        if (t[i] >= ph.entry && t[i] <= ph.exit) {
          ++in_stick;
          off_line += xdot[i] != p.belt_velocity || std::abs(x[i] - (ph.x_entry + p.belt_velocity * (t[i] - ph.entry))) > 1e-13 * 20.0;
        }
    }
    CHECK(in_stick >= 2 * static_cast<int>(phases.size()));
    CHECK(off_line == 0);
  }
}
