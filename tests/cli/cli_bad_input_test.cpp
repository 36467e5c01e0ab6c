// The command line refuses bad input the same way every time: exit code 2 exactly, a message on
// stderr that names the problem, the JSON error object on stdout under --json, no file left in the
// output directory (not even a temporary), and no hang (every run has a deadline). The table holds
// the bad inputs of issue 7 and of the earlier reviews; runs that fail (exit 1) and the documented
// outcomes that are not failures (Zeno, the jump limit: exit 0) are checked alongside.
#include <catch2/catch.hpp>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "../support/fifo_reader.hpp"
#include "run_hysim.hpp"
#include "hysim/experiments/csv_table.hpp"

namespace fs = std::filesystem;
using nlohmann::json;
using namespace hysim::test;

namespace {

std::string replace_all(std::string text, const std::string& from, const std::string& to) {
  for (std::size_t at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size())) text.replace(at, from.size(), to);
  return text;
}

struct BadInput {
  std::vector<std::string> arguments;  ///< "{dir}" stands for the case's scratch directory
  std::string names;                   ///< the message must contain this (it names the problem)
  bool add_outputs = true;             ///< simulate: also pass --out/--events-out into {dir}
};

// Commands whose runs print JSON; an error under --json must be the JSON error object.
bool takes_json(const std::vector<std::string>& arguments) {
  if (arguments.empty()) return true;
  const std::string& command = arguments[0];
  return command == "simulate" || command == "design" || command == "monotonicity" || command == "frobnicate" ||
         command.starts_with("-");
}

const std::vector<BadInput>& bad_inputs() {
  static const std::vector<BadInput> table = {
      // Commands and the words CLI11 used to answer with "A subcommand is required" or its own exit codes 104-114.
      {{}, "no command given", false},
      {{"frobnicate"}, "unknown command 'frobnicate'", false},
      {{"--bogus"}, "--bogus", false},
      {{"simulate"}, "model is required", false},
      {{"simulate", "no-such-model"}, "unknown model 'no-such-model'"},
      {{"simulate", "bouncing-ball", "surplus"}, "surplus"},
      {{"simulate", "bouncing-ball", "--bogus"}, "--bogus"},
      {{"simulate", "bouncing-ball", "--t-end"}, "--t-end", false},
      {{"simulate", "bouncing-ball", "--t-end", "1", "--t-end", "2"}, "--t-end"},
      {{"simulate", "bouncing-ball", "--solver", "rk4"}, "--solver"},
      {{"simulate", "bouncing-ball", "--method", "rk4"}, "--method"},
      // --t-end: negative, zero-length, not finite, not a number (all used to become the default).
      {{"simulate", "bouncing-ball", "--t-end", "-1"}, "--t-end"},
      {{"simulate", "bouncing-ball", "--t-end", "0"}, "--t-end"},
      {{"simulate", "bouncing-ball", "--t-end", "-0"}, "--t-end"},
      {{"simulate", "bouncing-ball", "--t-end", "nan"}, "--t-end"},
      {{"simulate", "bouncing-ball", "--t-end", "NaN"}, "--t-end"},
      {{"simulate", "bouncing-ball", "--t-end", "inf"}, "--t-end"},
      {{"simulate", "bouncing-ball", "--t-end", "-inf"}, "--t-end"},
      {{"simulate", "bouncing-ball", "--t-end", "1e999"}, "--t-end"},
      {{"simulate", "bouncing-ball", "--t-end", "1e-3x"}, "'1e-3x' is not a number"},
      {{"simulate", "bouncing-ball", "--t-end", "0x10"}, "--t-end"},
      {{"simulate", "bouncing-ball", "--t-end", ""}, "--t-end"},
      {{"simulate", "bouncing-ball", "--t-end", " 1"}, "--t-end"},
      {{"simulate", "bouncing-ball", "--t-end", "++1"}, "--t-end"},
      {{"simulate", "belt-friction", "--solver", "moreau", "--t-end", "-5"}, "--t-end"},
      // Options that do not apply to the paradigm that runs.
      {{"simulate", "bouncing-ball", "--h", "1e-3"}, "--h does not apply"},
      {{"simulate", "bouncing-ball", "--theta", "0.5"}, "--theta does not apply"},
      {{"simulate", "bouncing-ball", "--solver", "moreau"}, "--solver moreau needs a differential inclusion"},
      {{"simulate", "belt-friction", "--h", "1e-3"}, "--h does not apply"},
      {{"simulate", "belt-friction", "--solver", "event", "--theta", "0.5"}, "--theta does not apply"},
      {{"simulate", "belt-friction", "--solver", "moreau", "--rtol", "1e-6"}, "--rtol does not apply"},
      {{"simulate", "belt-friction", "--solver", "moreau", "--atol", "1e-9"}, "--atol does not apply"},
      {{"simulate", "belt-friction", "--solver", "moreau", "--method", "adams"}, "--method does not apply"},
      {{"simulate", "belt-friction", "--solver", "moreau", "--max-jumps", "3"}, "--max-jumps does not apply"},
      {{"simulate", "relay", "--solver", "moreau", "--max-steps", "3"}, "--max-steps does not apply"},
      // Numbers out of their meaning.
      {{"simulate", "belt-friction", "--solver", "moreau", "--h", "0"}, "--h"},
      {{"simulate", "belt-friction", "--solver", "moreau", "--h", "-1e-3"}, "--h"},
      {{"simulate", "belt-friction", "--solver", "moreau", "--h", "nan"}, "--h"},
      {{"simulate", "belt-friction", "--solver", "moreau", "--theta", "0.3"}, "--theta"},
      {{"simulate", "belt-friction", "--solver", "moreau", "--theta", "2"}, "--theta"},
      {{"simulate", "belt-friction", "--solver", "moreau", "--t-end", "1e9", "--h", "1e-9"}, "Moreau steps"},
      {{"simulate", "thermostat", "--rtol", "0"}, "--rtol"},
      {{"simulate", "thermostat", "--rtol", "1"}, "--rtol"},
      {{"simulate", "thermostat", "--rtol", "-1e-8"}, "--rtol"},
      {{"simulate", "thermostat", "--rtol", "abc"}, "--rtol"},
      {{"simulate", "thermostat", "--atol", "0"}, "--atol"},
      {{"simulate", "thermostat", "--atol", "inf"}, "--atol"},
      {{"simulate", "thermostat", "--output-interval", "-1"}, "--output-interval"},
      {{"simulate", "thermostat", "--output-interval", "nan"}, "--output-interval"},
      {{"simulate", "thermostat", "--max-jumps", "-1"}, "--max-jumps"},
      {{"simulate", "thermostat", "--max-jumps", "1.5"}, "--max-jumps"},
      {{"simulate", "thermostat", "--max-steps", "0"}, "--max-steps"},
      // Initial states.
      {{"simulate", "bouncing-ball", "--x0", "1"}, "--x0"},
      {{"simulate", "bouncing-ball", "--x0", "1,2,3"}, "h [m], v [m/s]"},
      {{"simulate", "bouncing-ball", "--x0", "1,nan"}, "--x0"},
      {{"simulate", "bouncing-ball", "--x0", "1,,2"}, "--x0"},
      {{"simulate", "bouncing-ball", "--x0", ""}, "--x0"},
      {{"simulate", "bouncing-ball", "--x0", "1;0"}, "--x0"},
      {{"simulate", "bouncing-ball", "--x0=-1,0"}, "below the floor"},
      {{"simulate", "box-billiard", "--x0", "2,0.5,1,1"}, "outside the box"},
      {{"simulate", "relay", "--x0", "1,2"}, "--x0"},
      {{"simulate", "belt-friction", "--solver", "moreau", "--x0", "0,inf"}, "--x0"},
      // Parameters: unknown names (the valid ones listed), malformed, non-finite, refused by the model.
      {{"simulate", "bouncing-ball", "--param", "foo=1"}, "gravity, restitution"},
      {{"simulate", "bouncing-ball", "--param", "gravity"}, "NAME=VALUE"},
      {{"simulate", "bouncing-ball", "--param", "=1"}, "--param"},
      {{"simulate", "bouncing-ball", "--param", "gravity=abc"}, "--param gravity"},
      {{"simulate", "bouncing-ball", "--param", "gravity=nan"}, "--param gravity"},
      {{"simulate", "bouncing-ball", "--param", "gravity=-1"}, "gravity must be > 0"},
      {{"simulate", "bouncing-ball", "--param", "restitution=1.5"}, "restitution"},
      {{"simulate", "bouncing-ball", "--param", "gravity=1", "--param", "gravity=2"}, "given twice"},
      {{"simulate", "thermostat", "--param", "switch_on=25"}, "switch_on"},
      {{"simulate", "thermostat", "--param", "rate=0"}, "rate"},
      {{"simulate", "box-billiard", "--param", "width=0"}, "width"},
      {{"simulate", "relay", "--param", "b=2"}, "|b| < a"},
      {{"simulate", "relay", "--solver", "moreau", "--param", "a=-1"}, "a must be"},
      {{"simulate", "belt-friction", "--param", "mass=0"}, "mass"},
      {{"simulate", "belt-friction", "--solver", "moreau", "--param", "delta=-1"}, "delta"},
      {{"simulate", "belt-friction", "--param", "x0=1"}, "static_level, delta"},
      // Output paths: checked before the run, distinct, writable.
      {{"simulate", "bouncing-ball", "--out", "{dir}/no/such/dir/arc.csv"}, "does not exist", false},
      {{"simulate", "bouncing-ball", "--events-out", "{dir}/no/events.csv"}, "does not exist", false},
      {{"simulate", "bouncing-ball", "--out", "{dir}"}, "is a directory", false},
      {{"simulate", "bouncing-ball", "--out", ""}, "empty", false},
      {{"simulate", "bouncing-ball", "--out", "/proc/hysim-arc.csv"}, "cannot create a file", false},
      {{"simulate", "bouncing-ball", "--out", "{dir}/a.csv", "--events-out", "{dir}/a.csv"}, "name the same file", false},
      {{"simulate", "bouncing-ball", "--out", "{dir}/a.csv", "--events-out", "{dir}/./a.csv"}, "name the same file", false},
      {{"simulate", "bouncing-ball", "--out", "{dir}/a.csv", "--events-out", "{dir}/x/../a.csv"}, "name the same file", false},
      {{"simulate", "belt-friction", "--solver", "moreau", "--out", "{dir}//a.csv", "--events-out", "{dir}/a.csv"}, "name the same file",
       false},
      // The other commands.
      {{"list", "surplus"}, "surplus", false},
      {{"list", "--params", "no-such-model"}, "unknown model 'no-such-model'", false},
      {{"list", "--params"}, "--params", false},
      {{"graph"}, "model is required", false},
      {{"graph", "no-such-model"}, "unknown model 'no-such-model'", false},
      {{"monotonicity"}, "law is required", false},
      {{"monotonicity", "no-such-law"}, "unknown law 'no-such-law'", false},
      {{"monotonicity", "doris2008", "--m", "nan"}, "--m", false},
      {{"monotonicity", "doris2008", "--m", "-0.02x"}, "--m", false},
      {{"design"}, "system is required", false},
      {{"design", "frob"}, "frob", false},
      {{"design", "beam", "--objective", "bogus"}, "--objective", false},
      {{"design", "beam", "--mu", "nan"}, "--mu", false},
      {{"design", "beam", "--mu", "1e-3x"}, "--mu", false},
      {{"design", "beam", "--kappa", "inf"}, "--kappa", false},
      {{"design", "beam", "--gain-bound", "-1"}, "gain_bound", false},
      {{"design", "beam", "--nu", "0.1"}, "--nu belongs to the rotor", false},
      {{"design", "rotor", "--mu", "0.1"}, "--mu belongs to the beam", false},
      {{"design", "beam", "--mu", "0.1", "--nu", "0.1"}, "excludes", false},
      {{"design", "beam", "--verify-paper", "--objective", "gain"}, "takes no --objective", false},
      {{"design", "beam", "--objective", "decay", "--mu", "0.1"}, "--objective decay", false},
      {{"design", "rotor", "--loop-slope", "steep"}, "--loop-slope", false},
      // Virtual experiments and sweeps: a rate or duration of 0 and a negative noise used to become
      // the defaults (10 kHz, 1 s, 1e-6 m); an option not given is what takes the default.
      {{"experiment", "beam", "--rate", "0", "--out", "{dir}/log.csv"}, "--rate", false},
      {{"experiment", "rotor", "--rate", "0", "--out", "{dir}/log.csv"}, "--rate", false},
      {{"experiment", "beam", "--rate", "-5", "--out", "{dir}/log.csv"}, "--rate", false},
      {{"experiment", "beam", "--t-end", "0", "--out", "{dir}/log.csv"}, "--t-end", false},
      {{"experiment", "beam", "--noise", "-1", "--out", "{dir}/log.csv"}, "--noise", false},
      {{"experiment", "rotor", "--resolution", "-1e-3", "--out", "{dir}/log.csv"}, "--resolution", false},
      {{"sweep", "beam", "--parameter", "mu", "--from", "0.002", "--to", "0.01", "--points", "1", "--rate", "0", "--progress", "none",
        "--plot", "none", "--out", "{dir}/pareto.csv"}, "--rate", false},
      {{"sweep", "beam", "--parameter", "mu", "--from", "0.002", "--to", "0.01", "--points", "1", "--t-end", "0", "--progress", "none",
        "--plot", "none", "--out", "{dir}/pareto.csv"}, "--t-end", false},
      {{"sweep", "beam", "--parameter", "mu", "--from", "0.002", "--to", "0.01", "--points", "1", "--noise", "-1", "--progress", "none",
        "--plot", "none", "--out", "{dir}/pareto.csv"}, "--noise", false},
  };
  return table;
}

// The table is checked in kParts slices, one TEST_CASE each, so that ctest runs them side by side
// (each case starts hysim twice; under the sanitizers a start costs about a second).
constexpr std::size_t kParts = 4;

void check_bad_inputs(std::size_t part) {
  int tried = 0;
  for (std::size_t k = part; k < bad_inputs().size(); k += kParts) {
    const BadInput& bad = bad_inputs()[k];
    const fs::path dir = scratch_directory("bad_" + std::to_string(k));
    std::vector<std::string> arguments;
    for (const std::string& a : bad.arguments) arguments.push_back(replace_all(a, "{dir}", dir.string()));
    if (bad.add_outputs) {
      for (const std::string& a : {std::string("--out"), (dir / "arc.csv").string(), std::string("--events-out"), (dir / "events.csv").string()})
        arguments.push_back(a);
    }
    for (const bool json_output : {false, true}) {
      if (json_output && !takes_json(bad.arguments)) continue;
      std::vector<std::string> args = arguments;
      if (json_output) args.push_back("--json");
      INFO(show(args));
      const Run run = run_hysim(args);
      ++tried;
      INFO("stderr: " << run.err << "\nstdout: " << run.out);
      CHECK_FALSE(run.timed_out);
      CHECK(run.exit_code == 2);
      CHECK(run.err.find("hysim: error: ") != std::string::npos);
      CHECK(run.err.find(bad.names) != std::string::npos);
      if (json_output) {
        const json error = json::parse(run.out, nullptr, /*allow_exceptions=*/false);
        REQUIRE_FALSE(error.is_discarded());
        CHECK(error.value("status", "") == "bad_input");
        CHECK(error.value("exit_code", 0) == 2);
        CHECK(error.value("error", "").find(bad.names) != std::string::npos);
      } else {
        CHECK(run.out.empty());
      }
      CHECK(directory_entries(dir).empty());
    }
  }
  WARN(tried << " bad inputs tried in part " << part + 1 << " of " << kParts << " (" << bad_inputs().size()
              << " cases in all, with and without --json)");
  REQUIRE(tried > 0);
}

}  // namespace

TEST_CASE("cli: every bad input exits with 2, names the problem, prints the JSON error under --json and leaves no file (1/4)",
          "[cli]") {
  check_bad_inputs(0);
}
TEST_CASE("cli: every bad input exits with 2, names the problem, prints the JSON error under --json and leaves no file (2/4)",
          "[cli]") {
  check_bad_inputs(1);
}
TEST_CASE("cli: every bad input exits with 2, names the problem, prints the JSON error under --json and leaves no file (3/4)",
          "[cli]") {
  check_bad_inputs(2);
}
TEST_CASE("cli: every bad input exits with 2, names the problem, prints the JSON error under --json and leaves no file (4/4)",
          "[cli]") {
  check_bad_inputs(3);
}

TEST_CASE("cli: the same file through a symbolic link is refused", "[cli]") {
  const fs::path dir = scratch_directory("symlink");
  fs::create_directory(dir / "real");
  fs::create_directory_symlink(dir / "real", dir / "link");
  const Run run = run_hysim({"simulate", "thermostat", "--out", (dir / "real" / "a.csv").string(), "--events-out",
                             (dir / "link" / "a.csv").string()});
  INFO(run.err);
  CHECK(run.exit_code == 2);
  CHECK(run.err.find("name the same file") != std::string::npos);
  CHECK(directory_entries(dir / "real").empty());
}

TEST_CASE("cli: a failed run exits with 1, says so, and writes no file (an existing one is left as it was)", "[cli]") {
  const fs::path dir = scratch_directory("failed_run");
  { std::ofstream(dir / "events.csv") << "kept\n"; }
  for (const bool json_output : {false, true}) {
    std::vector<std::string> args = {"simulate", "thermostat", "--max-steps", "5", "--out", (dir / "arc.csv").string(), "--events-out",
                                     (dir / "events.csv").string()};
    if (json_output) args.push_back("--json");
    const Run run = run_hysim(args);
    INFO(run.err << run.out);
    CHECK(run.exit_code == 1);
    CHECK(run.err.find("solver_failure") != std::string::npos);
    if (json_output) {
      const json out = json::parse(run.out);
      CHECK(out.at("status") == "solver_failure");
      CHECK(out.at("steps") == 5);
    } else {
      CHECK(run.out.find("status       solver_failure") != std::string::npos);
      CHECK(run.out.find("no output file written") != std::string::npos);
    }
    CHECK(directory_entries(dir) == std::vector<std::string>{"events.csv"});
    std::ifstream kept(dir / "events.csv");
    std::string line;
    std::getline(kept, line);
    CHECK(line == "kept");
  }
}

TEST_CASE("cli: design verdicts have exact exit codes: certified 0, not certified 1", "[cli]") {
  // The rotor's paper gains pass (14) at the law's own slope; with the paper's m = -0.02 the law is
  // not monotone, so the theorem does not apply and the design says so.
  CHECK(run_hysim({"design", "rotor", "--verify-paper"}).exit_code == 0);
  const Run not_monotone = run_hysim({"design", "rotor", "--verify-paper", "--loop-slope", "paper", "--json"});
  CHECK(not_monotone.exit_code == 1);
  CHECK_FALSE(json::parse(not_monotone.out).at("feasible").get<bool>());
  // The beam's paper gains fail (4a)-(4b).
  const Run beam = run_hysim({"design", "beam", "--verify-paper", "--json"});
  CHECK(beam.exit_code == 1);
  CHECK_FALSE(json::parse(beam.out).at("feasible").get<bool>());
}

TEST_CASE("cli: Zeno and the jump limit are documented outcomes, exit 0, and their files are written", "[cli]") {
  SECTION("bouncing ball: the accumulation at t = t1 (1 + 2e/(1-e)) = 9 sqrt(2/9.81) completed, then at rest to --t-end") {
    const Run run = run_hysim({"simulate", "bouncing-ball", "--json"});
    CHECK(run.exit_code == 0);
    const json out = json::parse(run.out);
    CHECK(out.at("status") == "reached_end_time");
    REQUIRE(out.at("accumulations").size() == 1);
    CHECK(std::abs(out.at("accumulations")[0].at("t_inf").get<double>() - 9.0 * std::sqrt(2.0 / 9.81)) < 1e-5);
  }
  SECTION("bouncing ball with the accumulation stepped over by Moreau-Jean: at rest too") {
    const Run run = run_hysim({"simulate", "bouncing-ball", "--solver", "moreau-jean", "--json"});
    CHECK(run.exit_code == 0);
    const json out = json::parse(run.out);
    CHECK(out.at("status") == "reached_end_time");
    CHECK(out.at("final_mode") == "contact");
    CHECK(out.at("final_state").at("v").get<double>() == 0.0);
  }
  SECTION("thermostat --max-jumps 3: jump_limit after three switches, alternating") {
    const fs::path dir = scratch_directory("jump_limit");
    const Run run = run_hysim({"simulate", "thermostat", "--max-jumps", "3", "--events-out", (dir / "events.csv").string(), "--json"});
    CHECK(run.exit_code == 0);
    const json out = json::parse(run.out);
    CHECK(out.at("status") == "jump_limit");
    REQUIRE(out.at("events").size() == 3);
    CHECK(out.at("events")[0].at("guard") == "too_warm");
    CHECK(out.at("events")[1].at("guard") == "too_cold");
    CHECK(directory_entries(dir) == std::vector<std::string>{"events.csv"});
  }
}

TEST_CASE("cli: --param and --x0 set the model, checked against closed forms", "[cli]") {
  SECTION("bouncing ball on the Moon from 2 m: first impact at sqrt(2 h0 / g), rebound at e times the speed") {
    const Run run = run_hysim({"simulate", "bouncing-ball", "--param", "gravity=1.62", "--param", "restitution=0.5", "--x0", "2,0",
                               "--t-end", "2", "--rtol", "1e-10", "--json"});
    REQUIRE(run.exit_code == 0);
    const json out = json::parse(run.out);
    CHECK(out.at("parameters").at("gravity") == 1.62);
    CHECK(out.at("initial_state").at("h") == 2.0);
    const double t1 = std::sqrt(2.0 * 2.0 / 1.62);
    REQUIRE(out.at("events").size() == 1);
    CHECK(std::abs(out.at("events")[0].at("t").get<double>() - t1) < 1e-8);
    CHECK(std::abs(out.at("events")[0].at("x_plus").at("v").get<double>() - 0.5 * 1.62 * t1) < 1e-7);
  }
  SECTION("thermostat from 25 degC: starts cooling, reaches switch_on = 15 at ln((25 - 10)/(15 - 10)) / 0.25") {
    const Run run = run_hysim({"simulate", "thermostat", "--param", "rate=0.25", "--param", "switch_on=15", "--x0", "25", "--max-jumps",
                               "1", "--t-end", "100", "--rtol", "1e-10", "--json"});
    REQUIRE(run.exit_code == 0);
    const json out = json::parse(run.out);
    REQUIRE(out.at("events").size() == 1);
    CHECK(out.at("events")[0].at("from") == "cooling");
    CHECK(std::abs(out.at("events")[0].at("t").get<double>() - std::log(15.0 / 5.0) / 0.25) < 1e-7);
  }
  SECTION("relay with a = 2, b = 0.5 from x = 3: reaches 0 at |x0| / (a - b) = 2, both solvers") {
    for (const std::string solver : {"event", "moreau"}) {
      const Run run = run_hysim({"simulate", "relay", "--solver", solver, "--param", "a=2", "--x0", "3", "--t-end", "4", "--json"});
      INFO(solver << ": " << run.err);
      REQUIRE(run.exit_code == 0);
      const json out = json::parse(run.out);
      REQUIRE(out.at("events").size() == 1);
      CHECK(std::abs(out.at("events")[0].at("t").get<double>() - 2.0) < (solver == "moreau" ? 2e-3 : 1e-8));
      CHECK(out.at("final_mode") == "stick");
    }
  }
}

TEST_CASE("cli: CSV headers and JSON use the models' state names, files appear only complete", "[cli]") {
  const fs::path dir = scratch_directory("names");
  const Run run = run_hysim({"simulate", "belt-friction", "--solver", "moreau", "--t-end", "2", "--output-interval", "0.5", "--out",
                             (dir / "arc.csv").string(), "--events-out", (dir / "events.csv").string(), "--json"});
  REQUIRE(run.exit_code == 0);
  const json out = json::parse(run.out);
  CHECK(out.at("state")[0].at("name") == "x");
  CHECK(out.at("state")[1].at("unit") == "m/s");
  CHECK(out.at("final_state").contains("xdot"));
  std::string header;
  std::getline(std::ifstream(dir / "arc.csv") >> std::ws, header);
  CHECK(header == "t,j,mode,x,xdot");
  std::getline(std::ifstream(dir / "events.csv") >> std::ws, header);
  CHECK(header == "t,j,from,to,guard,x_minus,xdot_minus,x_plus,xdot_plus");
  std::vector<std::string> files = directory_entries(dir);
  std::sort(files.begin(), files.end());
  CHECK(files == std::vector<std::string>{"arc.csv", "events.csv"});
}

TEST_CASE("cli: the text summary is on stdout, with the same words for both paradigms", "[cli]") {
  for (const std::string solver : {"event", "moreau"}) {
    const Run run = run_hysim({"simulate", "belt-friction", "--solver", solver, "--t-end", "12"});
    INFO(solver << ":\n" << run.out);
    REQUIRE(run.exit_code == 0);
    for (const char* line : {"  status       reached_end_time", "  final time   12", "  final mode   stick", "  final state  x = ",
                             "  jumps        3", "  steps        ", "events (3):", "slip- -> stick", "stick -> slip-"})
      CHECK(run.out.find(line) != std::string::npos);
  }
}

TEST_CASE("cli: hysim list --params shows each model's parameters with defaults and units", "[cli]") {
  const Run run = run_hysim({"list", "--params", "bouncing-ball"});
  REQUIRE(run.exit_code == 0);
  CHECK(run.out.find("gravity        = 9.81     m/s^2") != std::string::npos);
  CHECK(run.out.find("h              = 1        m") != std::string::npos);
  const Run help = run_hysim({"--help"});
  CHECK(help.exit_code == 0);
  CHECK(help.out.find("2  bad input") != std::string::npos);
}

TEST_CASE("cli: a run ended by SIGTERM or SIGINT leaves no file, not even its temporary", "[cli]") {
  for (const int signal_number : {SIGTERM, SIGINT}) {
    const fs::path dir = scratch_directory("signal_" + std::to_string(signal_number));
    // About a minute of Moreau steps; the files are reserved before the first step. The signal
    // goes once both have appeared (their temporaries), so "no file afterwards" means the run
    // removed them, not that it had not made them yet.
    const SignalTrigger once_files_exist{.ready = [&dir] { return directory_entries(dir).size() >= 2; },
                                         .signal_number = signal_number};
    const Run run = run_hysim({"simulate", "belt-friction", "--solver", "moreau", "--t-end", "60", "--h", "1e-6", "--output-interval",
                               "1", "--out", (dir / "arc.csv").string(), "--events-out", (dir / "events.csv").string()},
                              once_files_exist);
    CHECK(run.signalled);
    CHECK_FALSE(run.timed_out);
    CHECK(run.exit_code == -1);  // ended by the signal, as an interrupted program should be
    CHECK(directory_entries(dir).empty());
  }
}

namespace {

std::vector<std::string> thermostat_run(const fs::path& samples, const fs::path& events) {
  return {"simulate", "thermostat", "--t-end", "20", "--out", samples.string(), "--events-out", events.string()};
}

}  // namespace

TEST_CASE("cli: an output path that is a symbolic link writes the link's target and the link stays a link", "[cli][outputs]") {
  const fs::path dir = scratch_directory("output_links");
  // The content a plain run writes, to compare with.
  const Run plain = run_hysim(thermostat_run(dir / "arc.csv", dir / "events.csv"));
  REQUIRE(plain.exit_code == 0);
  const std::string arc = file_text(dir / "arc.csv"), events = file_text(dir / "events.csv");
  REQUIRE(arc.starts_with("t,j,mode,"));
  REQUIRE(events.starts_with("t,j,from,to,guard"));

  fs::create_directory(dir / "results");
  { std::ofstream(dir / "results" / "arc.csv") << "old\n"; }
  fs::create_symlink("results/arc.csv", dir / "arc_link.csv");  // relative: read from the link's directory
  fs::create_symlink(dir / "results" / "events.csv", dir / "hop.csv");
  fs::create_symlink("hop.csv", dir / "events_link.csv");  // a chain, ending at a file that does not exist yet
  const Run run = run_hysim(thermostat_run(dir / "arc_link.csv", dir / "events_link.csv"));
  INFO(run.err);
  REQUIRE(run.exit_code == 0);
  CHECK(fs::is_symlink(dir / "arc_link.csv"));
  CHECK(fs::read_symlink(dir / "arc_link.csv") == "results/arc.csv");
  CHECK(fs::is_symlink(dir / "events_link.csv"));
  CHECK(fs::is_symlink(dir / "hop.csv"));
  CHECK(file_text(dir / "results" / "arc.csv") == arc);
  CHECK(file_text(dir / "results" / "events.csv") == events);
  // No temporary left anywhere: the ones next to the targets were renamed into place.
  std::vector<std::string> top = directory_entries(dir), results = directory_entries(dir / "results");
  std::sort(top.begin(), top.end());
  std::sort(results.begin(), results.end());
  CHECK(top == std::vector<std::string>{"arc.csv", "arc_link.csv", "events.csv", "events_link.csv", "hop.csv", "results"});
  CHECK(results == std::vector<std::string>{"arc.csv", "events.csv"});
}

TEST_CASE("cli: an output path that is a FIFO is written in place and stays a FIFO", "[cli][outputs]") {
  const fs::path dir = scratch_directory("output_fifo");
  const Run plain = run_hysim(thermostat_run(dir / "arc.csv", dir / "events.csv"));
  REQUIRE(plain.exit_code == 0);
  const std::string events = file_text(dir / "events.csv");
  REQUIRE(::mkfifo((dir / "events.fifo").c_str(), 0600) == 0);
  hysim::test::FifoReader reader(dir / "events.fifo");
  const Run run = run_hysim(thermostat_run(dir / "arc2.csv", dir / "events.fifo"));
  reader.writer_done();
  INFO(run.err);
  CHECK(run.exit_code == 0);
  const std::string read = reader.text();
  CHECK(reader.writer_connected());
  CHECK(read == events);  // the same bytes a regular file gets
  CHECK(fs::symlink_status(dir / "events.fifo").type() == fs::file_type::fifo);
  std::vector<std::string> files = directory_entries(dir);
  std::sort(files.begin(), files.end());
  CHECK(files == std::vector<std::string>{"arc.csv", "arc2.csv", "events.csv", "events.fifo"});
}

TEST_CASE("cli: an output path that is a character device is written in place and never replaced", "[cli][outputs]") {
  const fs::path dir = scratch_directory("output_device");
  struct stat before {};
  REQUIRE(::stat("/dev/null", &before) == 0);
  REQUIRE(S_ISCHR(before.st_mode));
  // /dev/null through a link: a version that replaces what the path names replaces the link (in
  // the scratch directory), so this never risks the machine's /dev/null, yet the fixed code writes
  // /dev/null itself, in place.
  fs::create_symlink("/dev/null", dir / "null_link");
  std::vector<std::string> paths{(dir / "null_link").string()};
  // As root, a private node for the same device (1, 3) is also made here and named directly.
  const bool private_node = ::mknod((dir / "null").c_str(), S_IFCHR | 0666, before.st_rdev) == 0;
  if (private_node) paths.push_back((dir / "null").string());
  for (const std::string& path : paths) {
    INFO("--events-out " << path);
    const Run run = run_hysim(thermostat_run(dir / "arc.csv", path));
    INFO(run.err);
    CHECK(run.exit_code == 0);
    struct stat after {};
    REQUIRE(::stat(path.c_str(), &after) == 0);  // through the link: /dev/null itself
    CHECK(S_ISCHR(after.st_mode));
    CHECK(after.st_rdev == before.st_rdev);
    CHECK(fs::status("/dev/null").type() == fs::file_type::character);
    CHECK(fs::file_size(dir / "arc.csv") > 0);
  }
  CHECK(fs::is_symlink(dir / "null_link"));
  std::vector<std::string> files = directory_entries(dir);
  std::sort(files.begin(), files.end());
  std::vector<std::string> expected{"arc.csv", "null_link"};
  if (private_node) expected = {"arc.csv", "null", "null_link"};
  CHECK(files == expected);
  fs::remove(dir / "null");
}

TEST_CASE("cli: a sweep resumes only a results file whose rows have its settings and names the one that differs", "[cli][sweep]") {
  const fs::path dir = scratch_directory("sweep_settings");
  const std::string out = (dir / "pareto.csv").string();
  const std::vector<std::string> base{"sweep",    "beam",  "--parameter", "mu",   "--from",     "0.002", "--to",     "0.01",
                                      "--points", "2",     "--t-end",     "0.1",  "--rate",     "2000",  "--seed",   "11",
                                      "--threads", "2",    "--progress",  "none", "--plot",     "none",  "--out",    out};
  // `base` with option `name` given `value` instead.
  const auto with = [&](const std::string& name, const std::string& value) {
    std::vector<std::string> args = base;
    const auto at = std::find(args.begin(), args.end(), name);
    if (at == args.end()) {
      args.push_back(name);
      args.push_back(value);
    } else {
      *(at + 1) = value;
    }
    return args;
  };
  const Run first = run_hysim(base);
  INFO(first.err);
  REQUIRE(first.exit_code == 0);
  CHECK(first.out.find("(0 resumed, 2 computed)") != std::string::npos);
  const std::string rows = file_text(out);

  struct Changed {
    std::string option, value, setting;  ///< the message must name the setting and both values
  };
  const std::vector<Changed> changes{{"--t-end", "0.3", "t_end_s = 0.1, this sweep has t_end_s = 0.3"},
                                     {"--from", "0.003", "from = 0.002, this sweep has from = 0.003"},
                                     {"--to", "0.02", "to = 0.01, this sweep has to = 0.02"},
                                     {"--points", "3", "points = 2, this sweep has points = 3"},
                                     {"--noise", "2e-6", "noise_std = 1e-06, this sweep has noise_std = 2e-06"},
                                     {"--rate", "4000", "rate_hz = 2000, this sweep has rate_hz = 4000"},
                                     {"--parameter", "alpha", "parameter = mu, this sweep has parameter = alpha"}};
  for (const Changed& c : changes) {
    INFO(c.option << " " << c.value);
    const Run run = run_hysim(with(c.option, c.value));
    INFO("stdout: " << run.out << "\nstderr: " << run.err);
    CHECK(run.exit_code == 2);
    CHECK(run.err.find("hysim: error: ") != std::string::npos);
    CHECK(run.err.find(c.setting) != std::string::npos);
    CHECK(run.out.find("resumed") == std::string::npos);
    CHECK(file_text(out) == rows);  // refused before anything is written
  }
  // The same settings, spelled otherwise (1e-1 is 0.1): resumed, nothing computed, the file as it was.
  const Run again = run_hysim(with("--t-end", "1e-1"));
  INFO(again.err);
  CHECK(again.exit_code == 0);
  CHECK(again.out.find("(2 resumed, 0 computed)") != std::string::npos);
  CHECK(file_text(out) == rows);
  // --overwrite with the other horizon: computed afresh, and every row says which horizon it had.
  std::vector<std::string> overwrite = with("--t-end", "0.3");
  overwrite.push_back("--overwrite");
  const Run fresh = run_hysim(overwrite);
  INFO(fresh.err);
  REQUIRE(fresh.exit_code == 0);
  CHECK(fresh.out.find("(0 resumed, 2 computed)") != std::string::npos);
  const hysim::experiments::CsvTable table = hysim::experiments::read_csv_table(out);
  REQUIRE(table.records.size() == 3);
  const std::vector<std::string>& header = table.records[0].fields;
  const auto column = [&](const std::string& name) {
    const auto at = std::find(header.begin(), header.end(), name);
    REQUIRE(at != header.end());
    return static_cast<std::size_t>(at - header.begin());
  };
  for (std::size_t r = 1; r < table.records.size(); ++r) {
    const std::vector<std::string>& f = table.records[r].fields;
    REQUIRE(f.size() == header.size());
    CHECK(f[column("t_end_s")] == "0.3");
    CHECK(std::stod(f[column("settling_s")]) <= 0.3);  // a settling time within the run it comes from
  }
}
