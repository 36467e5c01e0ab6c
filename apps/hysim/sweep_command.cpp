// `hysim sweep beam|rotor`: Section V's transient / noise trade-off. Each point designs gains for
// one value of the LMI parameter (mu for the beam, nu for the rotor; alpha: a max-decay design
// whose gain bound is the value), certifies them, runs a virtual experiment with sensor noise and
// the observer on it, and reports the settling time and the steady-state error. The paper's gains
// are placed on the same table and Pareto plot (gnuplot PNG; skipped with a message if absent).
//
//   hysim sweep beam --parameter mu --from 0.5 --to 20 --points 8 --threads 2 --out pareto.csv
//   mpirun -np 2 hysim sweep beam --parameter mu --from 0.5 --to 20 --points 8 --out pareto.csv --mpi
//
// Rows depend only on (index, point seed) and the settings each row records (the range, the
// experiment's horizon, rate, noise, ...): the file is identical for any thread count and under
// MPI; an existing file with the same settings is resumed, one with other settings is refused
// (exit 2, naming the setting; --overwrite starts afresh); Ctrl-C keeps what is done.
#include <fmt/format.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#ifdef HYSIM_WITH_MPI
#include "hysim/experiments/sweep_mpi.hpp"
#endif
#include "command_registry.hpp"
#include "hysim/core/errors.hpp"
#include "hysim/experiments/csv_table.hpp"
#include "hysim/experiments/paper_experiments.hpp"
#include "hysim/experiments/seeding.hpp"
#include "hysim/experiments/sweep.hpp"
#include "hysim/runs/strict_numbers.hpp"

namespace hysim::cli {

using namespace runs;  // the runs the CLI shares with the Python module
namespace {

using namespace hysim::experiments;

struct SweepArguments {
  std::string system;
  std::string parameter;
  double from = 0.0, to = 0.0;
  long points = 0;
  std::uint64_t seed = 2008;
  long threads = 0;
  std::string out = "pareto.csv";
  std::string plot;
  bool overwrite = false;
  std::string progress = "auto";
  bool mpi = false;
  VirtualExperimentOptions experiment;
};

SweepParameter parameter_from(const std::string& p) {
  return p == "mu" ? SweepParameter::mu : p == "nu" ? SweepParameter::nu : SweepParameter::alpha;
}

ProgressStyle progress_from(const std::string& p) {
  return p == "bar" ? ProgressStyle::bar : p == "lines" ? ProgressStyle::lines : p == "none" ? ProgressStyle::none : ProgressStyle::automatic;
}

std::string field(double v) { return std::isfinite(v) ? exact_number(v) : std::string("nan"); }

// Everything a row depends on besides its index and seed: the values swept (from the range) and the
// virtual experiment each point runs, as resolved (so `--t-end 1` and the beam's default 1 s are
// the same sweep). Written with every row; a resume with any of them changed is refused.
std::vector<SweepSetting> row_settings(const SweepArguments& args, const VirtualExperimentOptions& experiment) {
  std::string perturbation;
  for (const auto& [name, percent] : experiment.perturb) perturbation += fmt::format("{}{}={}", perturbation.empty() ? "" : " ", name, exact_number(percent));
  return {{"system", args.system},
          {"parameter", args.parameter},
          {"from", exact_number(args.from)},
          {"to", exact_number(args.to)},
          {"points", std::to_string(args.points)},
          {"t_end_s", exact_number(experiment.t_end.value())},
          {"rate_hz", exact_number(experiment.rate_hz.value())},
          {"noise_std", exact_number(experiment.noise_std.value())},
          {"resolution", exact_number(experiment.resolution.value())},
          {"velocity_cutoff_hz", exact_number(experiment.velocity_cutoff_hz)},
          {"perturbation", perturbation.empty() ? std::string("none") : perturbation}};
}

// Pareto front (minimise settling time and steady error) of the certified rows.
std::vector<bool> pareto_front(const std::vector<TradeOffPoint>& rows) {
  std::vector<bool> front(rows.size(), false);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (!rows[i].certified) continue;
    bool dominated = false;
    for (std::size_t k = 0; k < rows.size() && !dominated; ++k)
      dominated = k != i && rows[k].certified && rows[k].settling_time <= rows[i].settling_time && rows[k].steady_error <= rows[i].steady_error &&
                  (rows[k].settling_time < rows[i].settling_time || rows[k].steady_error < rows[i].steady_error);
    front[i] = !dominated;
  }
  return front;
}

std::vector<TradeOffPoint> read_rows(const std::string& path) {
  const CsvTable t = read_csv_table(path);
  std::vector<TradeOffPoint> rows;
  for (std::size_t r = 1; r < t.records.size(); ++r) {
    const auto& f = t.records[r].fields;
    if (f.size() < 7) continue;
    rows.push_back({std::stod(f[2]), f[3] == "1", std::stod(f[4]), std::stod(f[5]), std::stod(f[6])});
  }
  return rows;
}

void plot(const std::string& png, const std::string& data, const std::string& paper_data, const std::string& title) {
  if (std::system("command -v gnuplot > /dev/null 2>&1") != 0) {
    fmt::print("gnuplot not found: no Pareto plot (the table above has the figures)\n");
    return;
  }
  const std::string script = png + ".gp";
  std::ofstream s(script);
  s << "set terminal pngcairo size 800,600\nset output '" << png << "'\nset datafile separator ','\nset logscale y\n"
    << "set xlabel 'settling time [s]'\nset ylabel 'steady-state max |e| under noise'\nset title '" << title << "'\n"
    << "plot '" << data << "' every ::1 using 6:7 with linespoints pt 7 title 'designed (sweep)', '" << paper_data
    << "' using 1:2 with points pt 5 ps 2 title \"paper's gains\"\n";
  s.close();
  if (std::system(("gnuplot '" + script + "'").c_str()) != 0) fmt::print("gnuplot failed: no plot written\n");
  else fmt::print("Pareto plot: {}\n", png);
  std::filesystem::remove(script);
}

int run(SweepArguments& args) {
  const PaperSystem system = paper_system_from_string(args.system);
  const SweepParameter parameter = parameter_from(args.parameter);
  if (args.parameter == "mu" && system != PaperSystem::beam) throw ArgumentError("--parameter mu belongs to the beam's LMIs (4); the rotor's (14) uses nu");
  if (args.parameter == "nu" && system != PaperSystem::rotor) throw ArgumentError("--parameter nu belongs to the rotor's LMI (14); the beam's (4) use mu");
  if (args.points < 1) throw ArgumentError("--points: at least 1");
  if (!(args.from > 0.0) || !(args.to > 0.0)) throw ArgumentError("--from and --to: the parameter is > 0");
  args.experiment.system = system;
  const VirtualExperimentOptions experiment = args.experiment.resolved();
  const std::size_t n = static_cast<std::size_t>(args.points);
  std::vector<double> values(n);
  for (std::size_t i = 0; i < n; ++i) values[i] = n == 1 ? args.from : args.from + (args.to - args.from) * double(i) / double(n - 1);

  SweepSpec spec{.points = n, .seed = args.seed, .columns = {"value", "certified", "gain_norm", "settling_s", "steady_error"},
                 .compute = [&](const SweepPoint& p) -> ResultRow {
                   const TradeOffPoint r = trade_off_point(system, parameter, values[p.index], p.seed, experiment);
                   return {exact_number(r.value), r.certified ? "1" : "0", field(r.gain_norm), field(r.settling_time), field(r.steady_error)};
                 },
                 .settings = row_settings(args, experiment)};
  SweepOptions options{.results = args.out, .threads = static_cast<unsigned>(args.threads),
                       .existing = args.overwrite ? ExistingResults::overwrite : ExistingResults::resume,
                       .progress = progress_from(args.progress)};
  int rank = 0;
  SweepSummary summary;
  if (args.mpi) {
#ifdef HYSIM_WITH_MPI
    int argc = 0;
    char** argv = nullptr;
    MPI_Init(&argc, &argv);
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    try {
      summary = run_sweep_mpi(spec, options, MPI_COMM_WORLD);
    } catch (...) {
      MPI_Finalize();
      throw;
    }
    MPI_Finalize();
#else
    throw ArgumentError("--mpi: this hysim was built without MPI (hysim::experiments_mpi)");
#endif
  } else {
    summary = run_sweep(spec, options);
  }
  if (rank != 0) return exit_ok;
  fmt::print("{}\n", summary.brief_report());
  if (!summary.complete()) {
    fmt::print("interrupted: {} of {} points in {} (run again to resume)\n", summary.resumed + summary.computed, summary.points, args.out);
    return exit_run_failed;
  }
  // The paper's gains on the same virtual experiment (the seed of a point past the sweep's).
  const ObserverGains paper = paper_gains(system);
  TradeOffPoint p = trade_off_for_gains(system, paper, point_seed(args.seed, n), experiment);
  p.value = paper.parameter;
  const std::vector<TradeOffPoint> rows = read_rows(args.out);
  const std::vector<bool> front = pareto_front(rows);
  const char* name = args.parameter == "alpha" ? "gain bound" : args.parameter.c_str();
  fmt::print("VIRTUAL {} experiments ({} s at {} Hz, noise {}), not the paper's rig:\n", args.system, experiment.t_end.value(),
             experiment.rate_hz.value(), experiment.noise_std.value());
  fmt::print("{:>12} {:>9} {:>11} {:>12} {:>14} {:>7}\n", name, "certified", "|L|", "settling [s]", "steady max|e|", "pareto");
  for (std::size_t i = 0; i < rows.size(); ++i)
    fmt::print("{:>12.5g} {:>9} {:>11.4g} {:>12.4g} {:>14.4g} {:>7}\n", rows[i].value, rows[i].certified ? "yes" : "NO", rows[i].gain_norm,
               rows[i].settling_time, rows[i].steady_error, front[i] ? "*" : "");
  fmt::print("{:>12} {:>9} {:>11.4g} {:>12.4g} {:>14.4g}   (paper's gains, {} = {:.4g}, {})\n", "paper", p.certified ? "yes" : "NO", p.gain_norm,
             p.settling_time, p.steady_error, args.parameter == "nu" ? "nu" : "mu", paper.parameter, paper.certificate);
  const std::string png = args.plot.empty() ? std::filesystem::path(args.out).replace_extension(".png").string() : args.plot;
  if (png != "none") {
    const std::string paper_data = png + ".paper.dat";
    {
      std::ofstream d(paper_data);
      d << exact_number(p.settling_time) << "," << exact_number(p.steady_error) << "\n";
    }
    plot(png, args.out, paper_data, fmt::format("{}: settling time vs steady-state error (virtual experiments)", args.system));
    std::filesystem::remove(paper_data);
  }
  return exit_ok;
}

void add_sweep_command(CLI::App& root) {
  auto args = std::make_shared<SweepArguments>();
  CLI::App* cmd = root.add_subcommand("sweep", "Section V's trade-off: design, certify and run a virtual experiment per LMI parameter value");
  cmd->add_option("system", args->system, "beam or rotor")->required()->check(CLI::IsMember({"beam", "rotor"}));
  cmd->add_option("--parameter", args->parameter, "mu (beam), nu (rotor), or alpha (a max-decay design with gain bound = the value)")
      ->required()
      ->check(CLI::IsMember({"mu", "nu", "alpha"}));
  cmd->add_option_function<std::string>("--from", [args](const std::string& v) { args->from = parse_real("--from", v); }, "first value")->required();
  cmd->add_option_function<std::string>("--to", [args](const std::string& v) { args->to = parse_real("--to", v); }, "last value")->required();
  cmd->add_option_function<std::string>("--points", [args](const std::string& v) { args->points = parse_count("--points", v); }, "number of values (linear)")->required();
  cmd->add_option_function<std::string>("--seed", [args](const std::string& v) { args->seed = static_cast<std::uint64_t>(parse_count("--seed", v)); }, "sweep seed (2008)");
  cmd->add_option_function<std::string>("--threads", [args](const std::string& v) { args->threads = parse_count("--threads", v); }, "threads (0: all cores)");
  cmd->add_option("--out", args->out, "results CSV (resumed if its rows have this sweep's settings)")->capture_default_str();
  cmd->add_option("--plot", args->plot, "Pareto plot PNG (default: --out with .png; 'none': no plot)");
  cmd->add_flag("--overwrite", args->overwrite, "start afresh instead of resuming");
  cmd->add_option("--progress", args->progress, "auto, bar, lines or none")->check(CLI::IsMember({"auto", "bar", "lines", "none"}))->capture_default_str();
  cmd->add_flag("--mpi", args->mpi, "split the points over MPI ranks (run under mpirun)");
  // A duration or rate of 0 and a negative noise are refused by resolved(), never taken for the defaults.
  cmd->add_option_function<std::string>("--t-end", [args](const std::string& v) { args->experiment.t_end = parse_real("--t-end", v); }, "each experiment's duration, > 0 (beam 1 s, rotor 10 s)");
  cmd->add_option_function<std::string>("--rate", [args](const std::string& v) { args->experiment.rate_hz = parse_real("--rate", v); }, "sensor rate, > 0 (beam 10 kHz, rotor 1 kHz)");
  cmd->add_option_function<std::string>("--noise", [args](const std::string& v) { args->experiment.noise_std = parse_real("--noise", v); }, "sensor noise std, >= 0 (beam 1e-6 m, rotor 0)");
  cmd->callback([args] { exit_code() = run(*args); });
}

const CommandRegistration sweep_registration{62, &add_sweep_command};

}  // namespace
}  // namespace hysim::cli
