// `hysim list`, `hysim list --params MODEL` and `hysim graph MODEL [| dot -Tpng]`: what they say
// about each model against the model library (models/include), the closed forms the descriptions
// quote, and the runs of `hysim simulate` (which must use the parameters, the initial state and the
// horizon that `list --params` shows).
#include <catch2/catch.hpp>
#include <fmt/format.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "hysim/models/belt_friction.hpp"
#include "hysim/models/bouncing_ball.hpp"
#include "hysim/models/complementarity_model.hpp"
#include "hysim/models/box_billiard.hpp"
#include "hysim/models/forced_friction.hpp"
#include "hysim/models/inclusion_model.hpp"
#include "hysim/models/mechanical_model.hpp"
#include "hysim/models/relay.hpp"
#include "hysim/models/thermostat.hpp"
#include "hysim/solvers/complementarity_stepping.hpp"
#include "run_hysim.hpp"

namespace fs = std::filesystem;
using nlohmann::json;
using namespace hysim;
using namespace hysim::test;

namespace {

// Each model as the library builds it with its default parameters, and those defaults by the
// names `--param` takes.
struct LibraryModel {
  std::string name;
  bool hybrid = true;
  HybridAutomaton automaton;              ///< hybrid: the model; inclusion: its stick/slip automaton (what graph draws)
  std::map<std::string, double> defaults;
  std::vector<std::string> state;         ///< "name [unit]" or "name"
  int multipliers = 0;                    ///< inclusions: l
  double t_end = 0.0;                     ///< inclusions: the model's horizon
  Vector x0;                              ///< inclusions: the model's initial state
};

std::vector<LibraryModel> library_models() {
  std::vector<LibraryModel> out;
  const models::ThermostatParameters th;
  out.push_back({"thermostat", true, models::thermostat(),
                 {{"rate", th.rate}, {"heater", th.heater}, {"ambient", th.ambient}, {"switch_off", th.switch_off}, {"switch_on", th.switch_on}},
                 {"T [degC]"}, 0, 0.0, Vector()});
  const models::BoxBilliardParameters box;
  out.push_back({"box-billiard", true, models::box_billiard(), {{"width", box.width}, {"height", box.height}},
                 {"px [m]", "py [m]", "vx [m/s]", "vy [m/s]"}, 0, 0.0, Vector()});
  const auto inclusion = [&](const std::string& name, const models::InclusionModel& m, std::map<std::string, double> defaults,
                             std::vector<std::string> state) {
    out.push_back({name, false, models::stick_slip_automaton(m), std::move(defaults), std::move(state),
                   static_cast<int>(m.inclusion.map.dimension()), m.t_end, m.x0});
  };
  const models::BeltFrictionParameters belt;
  inclusion("belt-friction", models::belt_friction_model(),
            {{"mass", belt.mass}, {"stiffness", belt.stiffness}, {"belt_velocity", belt.belt_velocity}, {"static_level", belt.static_level},
             {"delta", belt.delta}},
            {"x [m]", "xdot [m/s]"});
  const models::RelayParameters relay;
  inclusion("relay", models::relay_model(), {{"a", relay.a}, {"b", relay.b}}, {"x"});
  const models::ForcedFrictionParameters ff;
  inclusion("forced-friction", models::forced_friction_model(), {{"k", ff.k}, {"c", ff.c}, {"Fc", ff.Fc}, {"F0", ff.F0}, {"omega", ff.omega}},
            {"x [m]", "xdot [m/s]"});
  return out;
}

// The mechanical models as the library builds them with the catalogue's defaults.
struct LibraryMechanicalModel {
  std::string name;
  models::MechanicalModel model;
  std::map<std::string, double> defaults;
};

std::vector<LibraryMechanicalModel> library_mechanical_models() {
  std::vector<LibraryMechanicalModel> out;
  models::MechanicalModel ball = models::ball_on_floor({.gravity = 9.81, .restitution = 0.8, .h0 = 1.0});
  ball.t_end = 5.0;
  out.push_back({"bouncing-ball", ball, {{"gravity", 9.81}, {"restitution", 0.8}}});
  const models::ImpactOscillatorParameters osc;
  out.push_back({"impact-oscillator", models::impact_oscillator(osc), {{"omega", osc.omega}, {"r", osc.r}, {"sigma", osc.sigma}}});
  const models::NewtonCradleParameters cradle;
  out.push_back({"newton-cradle", models::newton_cradle(cradle),
                 {{"balls", cradle.balls}, {"mass", cradle.mass}, {"gap", cradle.gap}, {"restitution", cradle.restitution}, {"v_first", cradle.v0}}});
  const models::BeamStopParameters beam;
  out.push_back({"beam-stop", models::beam_with_stop(beam),
                 {{"restitution", beam.restitution}, {"amplitude", beam.amplitude}, {"frequency", beam.frequency}}});
  const models::RollingDiskParameters disk;
  out.push_back({"rolling-disk", models::rolling_disk(disk), {{"radius", disk.radius}, {"mu", disk.mu}, {"v_launch", disk.v0}}});
  const models::PendulumWallParameters pendulum;
  out.push_back({"pendulum-wall", models::pendulum_wall(pendulum),
                 {{"length", pendulum.length}, {"wall_angle", pendulum.wall_angle}, {"restitution", pendulum.restitution},
                  {"theta_release", pendulum.theta0}}});
  return out;
}

// The circuits as the library builds them with the catalogue's defaults.
struct LibraryCircuit {
  std::string name;
  models::ComplementarityModel model;
  std::map<std::string, double> defaults;
};

std::vector<LibraryCircuit> library_circuits() {
  const models::DiodeBridgeParameters bridge;
  const models::HalfWaveRectifierParameters rectifier;
  return {{"diode-bridge", models::diode_bridge(bridge), {{"L", bridge.L}, {"C", bridge.C}, {"R", bridge.R}}},
          {"half-wave-rectifier", models::half_wave_rectifier(rectifier),
           {{"amplitude", rectifier.amplitude}, {"frequency", rectifier.frequency}, {"Rs", rectifier.Rs}, {"R", rectifier.R}, {"C", rectifier.C}}}};
}

// The line of `hysim list` that describes `name`.
std::string list_line(const std::string& listing, const std::string& name) {
  std::istringstream lines(listing);
  for (std::string line; std::getline(lines, line);)
    if (line.starts_with("  " + name + " ")) return line;
  FAIL("hysim list has no line for " << name << ":\n" << listing);
  return {};
}

std::string direction_word(CrossingDirection d) {
  switch (d) {
    case CrossingDirection::rising: return "rising";
    case CrossingDirection::falling: return "falling";
    case CrossingDirection::either: return "either";
  }
  return "?";
}

}  // namespace

TEST_CASE("cli: list names every model with the library's mode and transition counts, state and l", "[cli][list]") {
  const std::string listing = run_ok({"list"}).out;
  int model_lines = 0;
  {
    std::istringstream lines(listing);
    for (std::string line; std::getline(lines, line);) model_lines += line.starts_with("  ");
  }
  const std::vector<LibraryModel> models = library_models();
  const std::vector<LibraryMechanicalModel> mechanical = library_mechanical_models();
  const std::vector<LibraryCircuit> circuits = library_circuits();
  CHECK(model_lines == static_cast<int>(models.size() + mechanical.size() + circuits.size()));
  for (const LibraryCircuit& m : circuits) {
    INFO(m.name);
    CHECK_THAT(list_line(listing, m.name), Catch::EndsWith(fmt::format("{} pairs]", m.model.system.pair_count())));
  }
  for (const LibraryMechanicalModel& m : mechanical) {
    INFO(m.name);
    CHECK_THAT(list_line(listing, m.name),
               Catch::EndsWith(fmt::format("[{} dofs, {} contacts{}]", m.model.dofs(), m.model.contacts(),
                                           m.model.lagrangian                 ? ", nonlinear: moreau-jean only"
                                           : m.model.system.has_friction()   ? ", friction: moreau-jean only"
                                                                              : "")));
  }
  for (const LibraryModel& m : models) {
    INFO(m.name);
    const std::string line = list_line(listing, m.name);
    INFO(line);
    std::string state;
    for (const std::string& s : m.state) state += (state.empty() ? "" : ", ") + s;
    std::ostringstream expected;
    if (m.hybrid)
      expected << "[" << m.automaton.mode_count() << " modes, " << m.automaton.transition_count() << " transitions, state " << state << "]";
    else
      expected << "[state " << state << ", l = " << m.multipliers << "]";
    CHECK_THAT(line, Catch::EndsWith(expected.str()));
  }
}

TEST_CASE("cli: the figures the list's descriptions quote hold: closed forms and the runs of hysim simulate", "[cli][list]") {
  const std::string listing = run_ok({"list"}).out;
  const auto number_after = [](const std::string& text, const std::string& marker) {
    const std::size_t at = text.find(marker);
    INFO("'" << marker << "' in: " << text);
    REQUIRE(at != std::string::npos);
    return std::stod(text.substr(at + marker.size()));
  };
  {  // bouncing ball: "dropped from 1 m, g = 9.81 m/s^2, restitution 0.8: impacts accumulate at t = 4.0637 s (Zeno), then it rests"
    const std::string line = list_line(listing, "bouncing-ball");
    const models::BouncingBallParameters p;
    CHECK(number_after(line, "dropped from ") == 1.0);
    CHECK(number_after(line, "g = ") == p.gravity);
    CHECK(number_after(line, "restitution ") == p.restitution);
    // t_inf = t1 (1 + 2 e / (1 - e)), t1 = sqrt(2 h0 / g): 4.06370 s, quoted to 4 decimals.
    const double t_inf = std::sqrt(2.0 / p.gravity) * (1.0 + 2.0 * p.restitution / (1.0 - p.restitution));
    CHECK(models::bouncing_ball_zeno_time(p, 1.0) == Approx(t_inf).epsilon(1e-14));
    CHECK(std::abs(number_after(line, "accumulate at t = ") - t_inf) <= 5e-5);
    // simulate completes the accumulation there, and the ball rests after it.
    const json run = json::parse(run_ok({"simulate", "bouncing-ball", "--rtol", "1e-10", "--atol", "1e-14", "--json"}).out);
    REQUIRE(run.at("accumulations").size() == 1);
    CHECK(std::abs(run.at("accumulations")[0].at("t_inf").get<double>() - t_inf) <= 1e-9);
    CHECK(run.at("final_state").at("h").get<double>() == 0.0);
    CHECK(run.at("final_state").at("v").get<double>() == 0.0);
    CHECK(run.at("final_mode") == "contact");
  }
  {  // impact oscillator: "one impact per period at omega = 2.5"
    const std::string line = list_line(listing, "impact-oscillator");
    CHECK(number_after(line, "at omega = ") == models::ImpactOscillatorParameters{}.omega);
    const json run = json::parse(run_ok({"simulate", "impact-oscillator", "--rtol", "1e-10", "--atol", "1e-12", "--json"}).out);
    const json& events = run.at("events");
    REQUIRE(events.size() >= 20);
    const double T = 2.0 * M_PI / 2.5;
    for (std::size_t k = events.size() - 5; k < events.size(); ++k)
      CHECK(events[k].at("t").get<double>() - events[k - 1].at("t").get<double>() == Approx(T).epsilon(1e-6));
  }
  {  // thermostat: "hysteresis between 18 and 22 degrees (period 4 ln 1.5 s)"; simulate's events
    // repeat with that period (rtol 1e-10: event times to about 1e-9 s, so 1e-7 s is safe).
    const std::string line = list_line(listing, "thermostat");
    const models::ThermostatParameters p;
    CHECK(number_after(line, "between ") == p.switch_on);
    CHECK(number_after(line, " and ") == p.switch_off);
    // Heating from 18 to 22 towards 30 and cooling from 22 to 18 towards 10, at rate 0.5 each:
    // ln(12/8) / 0.5 + ln(12/8) / 0.5 = 4 ln 1.5.
    const double period = std::log((p.heater - p.switch_on) / (p.heater - p.switch_off)) / p.rate +
                          std::log((p.switch_off - p.ambient) / (p.switch_on - p.ambient)) / p.rate;
    CHECK(number_after(line, "(period ") * std::log(1.5) == Approx(period).epsilon(1e-14));
    CHECK(models::thermostat_period(p) == Approx(period).epsilon(1e-14));
    const json run = json::parse(run_ok({"simulate", "thermostat", "--rtol", "1e-10", "--json"}).out);
    const json& events = run.at("events");
    REQUIRE(events.size() >= 5);
    for (std::size_t k = 2; k < events.size(); ++k)
      CHECK(std::abs(events[k].at("t").get<double>() - events[k - 2].at("t").get<double>() - period) <= 1e-7);
  }
  {  // relay: "xdot in -sign(x) + 0.5 from x = 1: reaches 0 at t = 2 and sticks"
    const std::string line = list_line(listing, "relay");
    const models::RelayParameters p;
    CHECK(number_after(line, "-sign(x) + ") == p.b);
    CHECK(number_after(line, "from x = ") == p.x0);
    // xdot = -a + b until x = 0: t = x0 / (a - b) = 2.
    CHECK(number_after(line, "reaches 0 at t = ") == p.x0 / (p.a - p.b));
    CHECK(models::relay_arrival_time(p) == p.x0 / (p.a - p.b));
    const json run = json::parse(run_ok({"simulate", "relay", "--rtol", "1e-10", "--json"}).out);
    REQUIRE(run.at("events").size() == 1);
    CHECK(std::abs(run.at("events")[0].at("t").get<double>() - 2.0) <= 1e-8);  // a straight line: the root to CVODE's tolerance
    CHECK(run.at("final_mode") == "stick");
    CHECK(run.at("final_state").at("x").get<double>() == 0.0);
  }
  {  // belt: "F(v) = sign(v)/(1 + 3|v|)"; forced friction: "at Fc = 0.8", and it does stick and slip repeatedly
    const models::BeltFrictionParameters belt;
    CHECK(number_after(list_line(listing, "belt-friction"), "F(v) = sign(v)/(1 + ") == belt.delta);
    CHECK(belt.static_level == 1.0);
    const models::ForcedFrictionParameters ff;
    CHECK(number_after(list_line(listing, "forced-friction"), "at Fc = ") == ff.Fc);
    const json run = json::parse(run_ok({"simulate", "forced-friction", "--json"}).out);
    int sticks = 0, slips = 0;
    for (const json& phase : run.at("phases")) (phase.at("kind") == "stick" ? sticks : slips) += 1;
    CHECK(sticks >= 2);
    CHECK(slips >= 2);
  }
  {  // rolling disk: "launched sliding at 2 m/s on a floor with mu = 0.3: it rolls from t = 0.2265 s at 4/3 m/s"
    const std::string line = list_line(listing, "rolling-disk");
    const models::RollingDiskParameters p;
    CHECK(number_after(line, "launched sliding at ") == p.v0);
    CHECK(number_after(line, "with mu = ") == p.mu);
    // Slip decreases at 3 mu g (mu g from the floor's force, 2 mu g from the spin it gives).
    CHECK(std::abs(number_after(line, "rolls from t = ") - p.v0 / (3.0 * p.mu * p.gravity)) < 5e-5);
    const json run = json::parse(run_ok({"simulate", "rolling-disk", "--h", "1e-4", "--json"}).out);
    REQUIRE(run.at("events").size() == 2);
    CHECK(run.at("events")[1].at("guard") == "slip->contact");
    CHECK(std::abs(run.at("events")[1].at("t").get<double>() - p.v0 / (3.0 * p.mu * p.gravity)) <= 1.01e-4);
    CHECK(run.at("final_state").at("vx").get<double>() == Approx(4.0 / 3.0).epsilon(1e-12));
  }
  {  // pendulum against a wall: "released at -0.8 rad strikes a wall at 0.3 rad (a nonlinear gap) at 2.2526 rad/s, e = 0.7"
    const std::string line = list_line(listing, "pendulum-wall");
    const models::PendulumWallParameters p;
    CHECK(number_after(line, "released at ") == p.theta0);
    CHECK(number_after(line, "strikes a wall at ") == p.wall_angle);
    const double speed = std::sqrt(2.0 * p.gravity / p.length * (std::cos(p.wall_angle) - std::cos(p.theta0)));  // energy
    CHECK(std::abs(number_after(line, "(a nonlinear gap) at ") - speed) < 5e-5);
    CHECK(number_after(line, "e = ") == p.restitution);
    const json run = json::parse(run_ok({"simulate", "pendulum-wall", "--h", "1e-4", "--json"}).out);
    REQUIRE(run.at("events").size() >= 1);
    const json& first = run.at("events")[0];
    CHECK(first.at("guard") == "impact");
    CHECK(std::abs(first.at("x_minus").at("omega").get<double>() - speed) < 1e-3);
    CHECK(first.at("x_plus").at("omega").get<double>() == Approx(-p.restitution * first.at("x_minus").at("omega").get<double>()).epsilon(1e-12));
  }
}

TEST_CASE("cli: list --params shows the library's defaults, and simulate runs with them, from that state, to that horizon",
          "[cli][list]") {
  for (const LibraryModel& m : library_models()) {
    INFO(m.name);
    const std::string text = run_ok({"list", "--params", m.name}).out;
    INFO(text);
    // "  name           = value    unit    description" under "parameters", "  name = value unit" under "state".
    std::map<std::string, double> parameters, state;
    double t_end = -1.0;
    std::map<std::string, double>* section = nullptr;
    std::istringstream lines(text);
    const std::regex entry(R"(^  (\S+) +=\s+(\S+).*$)");
    for (std::string line; std::getline(lines, line);) {
      std::smatch match;
      if (line.starts_with("parameters")) section = &parameters;
      else if (line.starts_with("state")) section = &state;
      else if (line.starts_with("end time (--t-end): ")) t_end = std::stod(line.substr(20)), section = nullptr;
      else if (section && std::regex_match(line, match, entry)) (*section)[match[1]] = std::stod(match[2]);
    }
    // The printed defaults ({:g}: 6 digits) are the library's.
    CHECK(parameters.size() == m.defaults.size());
    for (const auto& [name, value] : m.defaults) {
      INFO("parameter " << name);
      REQUIRE(parameters.contains(name));
      CHECK(std::abs(parameters[name] - value) <= 5e-6 * std::abs(value));
    }
    CHECK(state.size() == m.state.size());
    CHECK_THAT(text, Catch::Contains("modes: "));
    // simulate with no option: the same parameters, the listed state, the listed horizon.
    const json run = json::parse(run_ok({"simulate", m.name, "--json"}).out);
    for (const auto& [name, value] : m.defaults) CHECK(run.at("parameters").at(name).get<double>() == value);
    for (const auto& [name, value] : state) CHECK(run.at("initial_state").at(name).get<double>() == Approx(value).epsilon(5e-6));
    CHECK(run.at("status") == "reached_end_time");
    CHECK(run.at("t_final").get<double>() == Approx(t_end).epsilon(1e-12));
    if (!m.hybrid) {
      CHECK(t_end == m.t_end);
      for (Eigen::Index k = 0; k < m.x0.size(); ++k) CHECK(run.at("initial_state").at(m.state[k].substr(0, m.state[k].find(' '))) == m.x0[k]);
    }
    // The modes line lists the automaton's modes (inclusions: the phases of the law).
    for (const std::string& mode : m.automaton.mode_names()) CHECK_THAT(text, Catch::Contains(mode));
  }
}

TEST_CASE("cli: graph prints the library's mode graph: one node per mode, one edge per transition, and dot can draw it",
          "[cli][graph]") {
  const fs::path dir = scratch_directory("graph");
  const bool have_dot = std::system("command -v dot > /dev/null 2>&1") == 0;
  for (const LibraryModel& m : library_models()) {
    INFO(m.name);
    const std::string dot = run_ok({"graph", m.name}).out;
    INFO(dot);
    CHECK(dot == m.automaton.to_dot(m.name));
    // Parsed back: nodes "<id>[label=\"<mode>\"];", edges "<a>-><b> [label=\"<transition> (<direction>)\"];".
    std::map<std::string, std::string> nodes;
    std::multiset<std::string> edges;
    const std::regex node(R"re(^(\d+)\[label="([^"]*)"\];$)re"), edge(R"re(^(\d+)->(\d+) \[label="([^"]*)"\];$)re");
    std::istringstream lines(dot);
    std::string first;
    std::getline(lines, first);
    CHECK(first == "digraph G {");
    for (std::string line; std::getline(lines, line);) {
      std::smatch match;
      if (std::regex_match(line, match, node)) nodes[match[1]] = match[2];
      else if (std::regex_match(line, match, edge)) edges.insert(nodes.at(match[1]) + " -> " + nodes.at(match[2]) + ": " + std::string(match[3]));
    }
    std::multiset<std::string> modes, transitions;
    for (const auto& [id, name] : nodes) modes.insert(name);
    const std::vector<std::string> names = m.automaton.mode_names();
    CHECK(modes == std::multiset<std::string>(names.begin(), names.end()));
    for (std::size_t k = 0; k < m.automaton.transition_count(); ++k) {
      const Transition& t = m.automaton.transition(k);
      transitions.insert(t.from + " -> " + t.to + ": " + t.name + " (" + direction_word(t.direction) + ")");
    }
    CHECK(edges == transitions);
    if (have_dot) {  // the README's `hysim graph thermostat | dot -Tpng > thermostat.png`
      const fs::path dot_file = dir / (m.name + ".dot"), png = dir / (m.name + ".png");
      std::ofstream(dot_file) << dot;
      REQUIRE(std::system(("dot -Tpng '" + dot_file.string() + "' > '" + png.string() + "'").c_str()) == 0);
      const std::string bytes = file_text(png);
      CHECK(bytes.compare(0, 8, "\x89PNG\r\n\x1a\n", 8) == 0);
    }
  }
  if (!have_dot) WARN("Graphviz dot is not installed: the PNG step of `hysim graph ... | dot -Tpng` was not run");
}

TEST_CASE("cli: list --params and graph of a mechanical model show the library's defaults, state names and per-contact phases",
          "[cli][list][graph]") {
  for (const LibraryMechanicalModel& m : library_mechanical_models()) {
    INFO(m.name);
    const std::string text = run_ok({"list", "--params", m.name}).out;
    INFO(text);
    std::map<std::string, double> parameters;
    std::vector<std::pair<std::string, double>> state;
    double t_end = -1.0;
    int section = 0;
    std::istringstream lines(text);
    const std::regex entry(R"(^  (\S+) +=\s+(\S+).*$)");
    for (std::string line; std::getline(lines, line);) {
      std::smatch match;
      if (line.starts_with("parameters")) section = 1;
      else if (line.starts_with("state")) section = 2;
      else if (line.starts_with("end time (--t-end): ")) t_end = std::stod(line.substr(20)), section = 0;
      else if (section && std::regex_match(line, match, entry)) {
        if (section == 1) parameters[match[1]] = std::stod(match[2]);
        else state.emplace_back(match[1], std::stod(match[2]));
      }
    }
    CHECK(parameters.size() == m.defaults.size());
    for (const auto& [name, value] : m.defaults) {
      INFO("parameter " << name);
      REQUIRE(parameters.contains(name));
      CHECK(std::abs(parameters[name] - value) <= 5e-6 * std::abs(value));
    }
    // The state is [q; v] under the model's own names, at the model's initial state.
    REQUIRE(state.size() == m.model.states.size());
    const Vector x0 = m.model.x0();
    for (std::size_t k = 0; k < state.size(); ++k) {
      CHECK(state[k].first == m.model.states[k].name);
      CHECK(state[k].second == Approx(x0[static_cast<Eigen::Index>(k)]).margin(5e-6));
    }
    CHECK(t_end == Approx(m.model.t_end).epsilon(5e-6));
    // simulate with no option runs to that horizon from that state, with both paradigms.
    for (const std::string solver : {"event", "moreau-jean", "hybrid"}) {
      if (!m.model.moreau_jean_only().empty() && solver != "moreau-jean") {
        // Friction, or a nonlinear model: Moreau-Jean only, and the default; the others are
        // refused with the reason.
        CHECK_THAT(run_hysim({"simulate", m.name, "--solver", solver}).err, Catch::Contains("only Moreau-Jean simulates"));
        CHECK(json::parse(run_ok({"simulate", m.name, "--json"}).out).at("solver") == "moreau-jean");
        continue;
      }
      const json run = json::parse(run_ok({"simulate", m.name, "--solver", solver, "--json"}).out);
      INFO(solver << ": " << run.at("message"));
      if (solver == "event" && run.at("status") == "zeno") {
        // The beam's chatter at the stop is not a geometric sequence at CVODE's default
        // tolerances: a documented stop, which names the way on.
        CHECK(m.name == "beam-stop");
        CHECK_THAT(run.at("message").get<std::string>(), Catch::Contains("run Moreau-Jean"));
        continue;
      }
      CHECK(run.at("status") == "reached_end_time");
      CHECK(run.at("t_final").get<double>() == Approx(m.model.t_end).epsilon(1e-12));
      for (const auto& [name, value] : m.defaults) CHECK(run.at("parameters").at(name).get<double>() == value);
    }
    // graph: one cluster per contact with its two phases and three labelled edges.
    const std::string dot = run_ok({"graph", m.name}).out;
    for (int i = 0; i < m.model.contacts(); ++i) {
      const std::string c = m.model.contact_name(i);
      CHECK_THAT(dot, Catch::Contains(fmt::format("subgraph \"cluster_{}\"", c)));
      CHECK_THAT(dot, Catch::Contains(fmt::format("\"{0}/free\" -> \"{0}/contact\"", c)));
    }
  }
}

TEST_CASE("cli: a circuit's list --params, graph and simulate agree with the library's model and its run", "[cli][list][graph]") {
  for (const LibraryCircuit& m : library_circuits()) {
    INFO(m.name);
    const std::string text = run_ok({"list", "--params", m.name}).out;
    INFO(text);
    for (const auto& [name, value] : m.defaults) CHECK_THAT(text, Catch::Contains(fmt::format("  {:<14} = {:<8g}", name, value)));
    CHECK_THAT(text, Catch::Contains(fmt::format("default step --h {:g}", m.model.h)));
    // simulate with no option: time-stepping at the model's own step, the same numbers as the
    // library's run here.
    const json run = json::parse(run_ok({"simulate", m.name, "--json"}).out);
    ComplementarityStepOptions options;
    options.h = m.model.h;
    options.t_end = m.model.t_end;
    ComplementarityState state = make_complementarity_state(m.model.system, m.model.x0, 0.0, m.model.input, m.model.input_time_scale);
    HybridArc arc;
    const ComplementaritySummary summary = simulate_complementarity(m.model.system, state, options, arc);
    REQUIRE(summary.ok());
    CHECK(run.at("status") == "reached_end_time");
    CHECK(run.at("solver") == "moreau");
    CHECK(run.at("h").get<double>() == m.model.h);
    CHECK(run.at("t_final").get<double>() == summary.t_final);
    CHECK(run.at("events").size() == arc.events().size());
    for (std::size_t k = 0; k < m.model.states.size(); ++k)
      CHECK(run.at("final_state").at(m.model.states[k].name).get<double>() == state.x[static_cast<Eigen::Index>(k)]);
    // graph: one cluster per pair with its two labelled edges.
    const std::string dot = run_ok({"graph", m.name}).out;
    for (int i = 0; i < m.model.system.pair_count(); ++i)
      CHECK_THAT(dot, Catch::Contains(fmt::format("\"{0}/off\" -> \"{0}/on\" [label = \"{0}:off->on\"]", m.model.system.pair_name(i))));
  }
  // Options of other paradigms are refused with the reason.
  CHECK_THAT(run_hysim({"simulate", "diode-bridge", "--solver", "event"}).err, Catch::Contains("runs by time-stepping only"));
  CHECK_THAT(run_hysim({"simulate", "diode-bridge", "--gamma", "0.5"}).err, Catch::Contains("--gamma does not apply"));
  // A step that cannot resolve the tank is run, and said so.
  const Run coarse = run_hysim({"simulate", "diode-bridge", "--h", "1e-3", "--json"});
  CHECK(coarse.exit_code == 0);
  CHECK_THAT(json::parse(coarse.out).at("warning").get<std::string>(), Catch::Contains("do not resolve"));
}
