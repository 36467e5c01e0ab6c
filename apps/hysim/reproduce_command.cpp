// hysim reproduce [--out DIR] [--t-end-scale S]: the paper's observer experiments end to end
// (Doris et al. 2008, Fig. 3 and Fig. 6), both ways of simulating each, with CSVs, PNG plots
// (gnuplot, if installed; without it the run says so on stderr and in the report) and
// DIR/report.md: every measured figure next to the paper's, and the findings.
//
//   hysim reproduce --out out/
//   hysim reproduce --out quick/ --t-end-scale 0.1   # every horizon x 0.1: a quick check, not the paper's figures
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>

#include "command_registry.hpp"
#include "hysim/experiments/experiment_log.hpp"
#include "hysim/experiments/paper_experiments.hpp"
#include "hysim/core/errors.hpp"
#include "output_file.hpp"
#include "hysim/runs/observe_report.hpp"
#include "hysim/runs/strict_numbers.hpp"

namespace hysim::cli {

using namespace runs;  // the runs the CLI shares with the Python module
namespace {

namespace fs = std::filesystem;

void progress(const std::string& line) { fmt::print(stderr, "reproduce: {}\n", line); }

std::string fmt_g(double v) { return std::isfinite(v) ? fmt::format("{:.4g}", v) : std::string("n/a"); }

std::string mode_shares(const BeamOutcome& o) {
  std::string s;
  for (const auto& [name, seconds] : o.result.mode_time_s)
    s += fmt::format("{}{} {:.4f} s ({:.1f} %)", s.empty() ? "" : ", ", name, seconds, 100.0 * seconds / o.t_end);
  return s;
}

bool have_gnuplot() { return std::system("command -v gnuplot > /dev/null 2>&1") == 0; }

std::string quoted(const fs::path& p) { return "'" + p.string() + "'"; }

// The horizons of one reproduction: the paper's (scale 1) or all of them multiplied by `scale`.
struct Horizons {
  double scale = 1.0;
  double beam = 2.0;             ///< Fig. 3: 2 s
  double rotor = 10.0;           ///< Fig. 6: 10 s
  double virtual_beam = 1.0;     ///< run_virtual_experiment's defaults
  double virtual_rotor = 10.0;
  double residual_early = 3.7;   ///< the second time of the residual study (the paper's "after 3.7 s")
  explicit Horizons(double s)
      : scale(s), beam(2.0 * s), rotor(10.0 * s), virtual_beam(1.0 * s), virtual_rotor(10.0 * s), residual_early(3.7 * s) {}
};

// --t-end-scale: (0, 1]; below 1e-3 the rotor's horizon would be shorter than the residual study's
// longest step (1e-2 s) and the virtual logs would have fewer than 10 samples.
double parse_scale(const std::string& text) {
  const double s = parse_real("--t-end-scale", text);
  if (!(s >= 1e-3 && s <= 1.0))
    throw ArgumentError(fmt::format("--t-end-scale must lie in [0.001, 1] (it shortens every horizon), got {}", text));
  return s;
}

// One gnuplot script per run of plots; returns the PNGs written.
std::vector<std::string> make_plots(const fs::path& dir, const Horizons& horizons) {
  const fs::path beam = dir / "beam_monolithic.csv", beam_s = dir / "beam_sampled.csv";
  const fs::path rotor = dir / "rotor_monolithic.csv", rotor_s = dir / "rotor_sampled.csv";
  const fs::path residual = dir / "rotor_residual_vs_h.csv";
  std::ostringstream gp;
  gp << "set terminal pngcairo size 900,520 noenhanced\nset datafile separator ','\nset key autotitle columnhead\nset grid\n"
     << "set xlabel 't [s]'\n";
  gp << "set output " << quoted(dir / "fig3a_beam_y2.png") << "\nset title 'Fig. 3(a): beam, y2 and its estimate (paper gains)'\n"
     << "set ylabel 'displacement [m]'\nplot " << quoted(beam) << " using 1:2 with lines lw 2 title 'y2', '' using 1:3 with lines dt 2 title 'yhat2'\n";
  gp << "set output " << quoted(dir / "fig3b_beam_error.png")
     << "\nset title 'Fig. 3(b): e_o = yhat2 - y2 (settling: last |e_o| > 1 % of its peak)'\nset ylabel 'e_o [m]'\n"
     << "plot " << quoted(beam) << " using 1:4 with lines title 'monolithic', " << quoted(beam_s)
     << " using 1:4 with lines dt 2 title 'sampled'\n";
  gp << "set output " << quoted(dir / "fig3c_beam_zoom.png") << "\nset title 'Fig. 3(c): zoom, y2 and yhat2 for t in [0, 0.2] s'\n"
     << "set xrange [0:0.2]\nset ylabel 'displacement [m]'\nplot " << quoted(beam)
     << " using 1:2 with lines lw 2 title 'y2', '' using 1:3 with lines dt 2 title 'yhat2'\n";
  gp << "set output " << quoted(dir / "fig3d_beam_qmid.png")
     << "\nset title 'Fig. 3(d): q_mid and its estimate (mode boundary q_mid = 0), t in [0, 0.2] s'\n"
     << "set ylabel 'q_mid [m]'\nplot " << quoted(beam) << " using 1:5 with lines lw 2 title 'q_mid', '' using 1:6 with lines dt 2 "
     << "title 'qhat_mid', 0 with lines lc rgb 'gray' notitle\nunset xrange\n";
  gp << "set output " << quoted(dir / "fig6a_rotor_states.png") << "\nset title 'Fig. 6(a): rotor states and estimates (paper gains, Moreau)'\n"
     << "set ylabel 'x'\nplot for [k=2:4] " << quoted(rotor) << " using 1:k with lines lw 2, for [k=5:7] '' using 1:k with lines dt 2\n";
  gp << "set output " << quoted(dir / "fig6c_rotor_error.png") << "\nset title \"Fig. 6(c): e'e and the certified bound (paper gains)\"\n"
     << "set key bottom left\nset logscale y\nset format y '%.0e'\nset ylabel \"e'e\"\nplot " << quoted(rotor)
     << " using 1:8 with lines lw 2 title \"e'e monolithic (Moreau)\", " << quoted(rotor_s)
     << " using 1:8 with lines dt 2 title \"e'e sampled\", " << quoted(rotor) << " using 1:9 with lines lc rgb 'black' title 'bound'\n";
  gp << "set output " << quoted(dir / "fig3f_virtual_beam_error.png")
     << "\nset title 'Virtual beam experiment (not the rig): |e_o| = |yhat2 - y_m2|'\nset key top right\nset logscale y\n"
     << "set format y '%.0e'\nset ylabel '|e_o| [m]'\nplot " << quoted(dir / "virtual_beam_e_o.csv")
     << " using 1:(abs($2)) with lines title 'paper gains', '' using 1:(abs($3)) with lines title 'designed gains'\n";
  gp << "set output " << quoted(dir / "fig6d_virtual_rotor_error.png")
     << "\nset title \"Virtual rotor experiment (not the rig): e'e and the certified bound (paper gains)\"\nset ylabel \"e'e\"\nplot "
     << quoted(dir / "virtual_rotor_ete.csv") << " using 1:2 with lines title \"e'e\", '' using 1:3 with lines lc rgb 'black' title 'bound'\n"
     << "unset logscale y\nset format y '%g'\n";
  gp << "set output " << quoted(dir / "rotor_residual_vs_h.png")
     << fmt::format("\nset title \"Rotor: e'e({:g} s) versus the step / sample period h\"\n", horizons.rotor)
     << "set logscale xy\nset xlabel 'h [s]'\nplot " << quoted(residual) << " using 1:2 with linespoints title 'monolithic (Moreau)', '' "
     << "using 1:3 with linespoints title 'sampled observer'\n";
  const fs::path script = dir / "plots.gp";
  std::ofstream(script) << gp.str();
  const std::string command = "gnuplot " + quoted(script);
  if (std::system(command.c_str()) != 0) throw std::runtime_error("gnuplot failed on " + script.string());
  return {"fig3a_beam_y2.png", "fig3b_beam_error.png", "fig3c_beam_zoom.png", "fig3d_beam_qmid.png",
          "fig6a_rotor_states.png", "fig6c_rotor_error.png", "rotor_residual_vs_h.png",
          "fig3f_virtual_beam_error.png", "fig6d_virtual_rotor_error.png"};
}

struct Residual {
  double h = 0.0, monolithic = 0.0, sampled = 0.0, monolithic_early = 0.0, sampled_early = 0.0;
};

void add_reproduce_command(CLI::App& root) {
  auto out = std::make_shared<std::string>("out");
  auto scale = std::make_shared<double>(1.0);
  auto* cmd = root.add_subcommand("reproduce", "Reproduce the paper's observer experiments (Fig. 3, Fig. 6): CSVs, plots, report.md");
  cmd->add_option("--out", *out, "output directory")->capture_default_str();
  cmd->add_option_function<std::string>("--t-end-scale", [scale](const std::string& v) { *scale = parse_scale(v); },
                                        "multiply every horizon by S in [0.001, 1] (beam 2 s, rotor 10 s, the virtual experiments "
                                        "1 s and 10 s, the residual study's 10 s and 3.7 s): a quick check, not the paper's "
                                        "figures; default 1, the paper's horizons")
      ->type_name("S");
  cmd->callback([out, scale] {
    const Horizons horizons(*scale);
    const bool quick = *scale != 1.0;
    const auto start = std::chrono::steady_clock::now();
    const fs::path dir = *out;
    experiments::prepare_output_directory("--out", dir);
    OutputFile report_file("--out", (dir / "report.md").string());  // fails now, not after the runs
    if (quick)
      progress(fmt::format("--t-end-scale {:g}: every horizon x {:g} (beam {:g} s, rotor {:g} s): a quick check, not the paper's figures",
                           horizons.scale, horizons.scale, horizons.beam, horizons.rotor));

    progress("beam, paper gains, monolithic (event-driven product automaton)");
    const BeamOutcome beam_m = run_beam({.system = PaperSystem::beam, .integration = ObserverIntegration::monolithic, .t_end = horizons.beam});
    write_beam_csv((dir / "beam_monolithic.csv").string(), beam_m);
    progress("beam, paper gains, sampled (h = 1e-4)");
    const BeamOutcome beam_s = run_beam({.system = PaperSystem::beam, .integration = ObserverIntegration::sampled, .t_end = horizons.beam});
    write_beam_csv((dir / "beam_sampled.csv").string(), beam_s);
    progress("beam, designed gains, monolithic");
    const BeamOutcome beam_d = run_beam({.system = PaperSystem::beam, .integration = ObserverIntegration::monolithic, .t_end = horizons.beam, .gains = "designed"});
    write_beam_csv((dir / "beam_designed_monolithic.csv").string(), beam_d);

    progress("rotor, paper gains, monolithic (Moreau, h = 1e-3)");
    const RotorOutcome rotor_m = run_rotor({.system = PaperSystem::rotor, .integration = ObserverIntegration::monolithic, .t_end = horizons.rotor});
    write_rotor_csv((dir / "rotor_monolithic.csv").string(), rotor_m);
    progress("rotor, paper gains, sampled (h = 1e-3)");
    const RotorOutcome rotor_s = run_rotor({.system = PaperSystem::rotor, .integration = ObserverIntegration::sampled, .t_end = horizons.rotor});
    write_rotor_csv((dir / "rotor_sampled.csv").string(), rotor_s);
    progress("rotor, designed gains, both ways");
    const RotorOutcome rotor_dm = run_rotor({.system = PaperSystem::rotor, .integration = ObserverIntegration::monolithic, .t_end = horizons.rotor, .gains = "designed"});
    const RotorOutcome rotor_ds = run_rotor({.system = PaperSystem::rotor, .integration = ObserverIntegration::sampled, .t_end = horizons.rotor, .gains = "designed"});
    write_rotor_csv((dir / "rotor_designed_monolithic.csv").string(), rotor_dm);
    write_rotor_csv((dir / "rotor_designed_sampled.csv").string(), rotor_ds);

    std::vector<Residual> residuals;
    for (double h : {1e-2, 3e-3, 1e-3, 3e-4, 1e-4}) {
      progress(fmt::format("rotor residual, h = {:g} (both ways)", h));
      const RotorOutcome m = run_rotor({.system = PaperSystem::rotor, .integration = ObserverIntegration::monolithic, .h = h, .t_end = horizons.rotor});
      const RotorOutcome s = run_rotor({.system = PaperSystem::rotor, .integration = ObserverIntegration::sampled, .h = h, .t_end = horizons.rotor});
      residuals.push_back({h, m.result.error_norm_sq_at(horizons.rotor), s.result.error_norm_sq_at(horizons.rotor),
                           m.result.error_norm_sq_at(horizons.residual_early), s.result.error_norm_sq_at(horizons.residual_early)});
    }
    OutputFile residual_file("--out", (dir / "rotor_residual_vs_h.csv").string());
    residual_file.commit([&](std::ostream& o) {
      o << fmt::format("h,ete{0:g}_monolithic,ete{0:g}_sampled,ete{1:g}_monolithic,ete{1:g}_sampled\n", horizons.rotor,
                       horizons.residual_early);
      for (const Residual& r : residuals)
        o << fmt::format("{:g},{:.6g},{:.6g},{:.6g},{:.6g}\n", r.h, r.monolithic, r.sampled, r.monolithic_early, r.sampled_early);
    });

    // Virtual experiments (issue 10): perturbed plants and modelled sensors, the observers run over
    // the logs, the paper's experimental comparisons. Not the paper's rig.
    namespace ex = hysim::experiments;
    progress("virtual experiments: beam (K_r 2 %, k_nl 5 %, B_r 10 %, seed 7), rotor (J_l 5 %, T_sl 10 %, seed 7)");
    const ex::VirtualExperiment beam_log = ex::run_virtual_experiment(
        {.system = ex::PaperSystem::beam, .t_end = horizons.virtual_beam, .perturb = {{"K_r", 2.0}, {"k_nl", 5.0}, {"B_r", 10.0}}, .seed = 7});
    ex::write_experiment_log(dir / "virtual_beam_log.csv", beam_log.log);
    struct BeamVirtual {
      std::string gains;
      ex::BeamComparison c;
    };
    std::vector<BeamVirtual> beam_virtual;
    std::vector<ex::LogEstimate> beam_estimates;
    for (const ex::ObserverGains& g : {ex::paper_gains(ex::PaperSystem::beam), ex::designed_gains(ex::PaperSystem::beam)}) {
      beam_estimates.push_back(ex::estimate_on_log(ex::PaperSystem::beam, beam_log.log, g));
      beam_virtual.push_back({g.source + (g.certified ? "" : " (not certified)"),
                              ex::compare_beam(beam_log.log, beam_estimates.back(), beam_log.options.t_end.value() / 2)});
    }
    // e_o = yhat2 - y_m2 of both gains against the measured y_m2, for the plot of Fig. 3(e.3)/(f.3).
    OutputFile virtual_beam_file("--out", (dir / "virtual_beam_e_o.csv").string());
    virtual_beam_file.commit([&](std::ostream& o) {
      o << "t,e_o_paper,e_o_designed\n";
      const ex::EstimateTrace& a = beam_estimates[0].trace;
      const ex::EstimateTrace& b = beam_estimates[1].trace;
      for (Eigen::Index k = 0; k < std::min(a.time.size(), b.time.size()); ++k)
        o << fmt::format("{:.9g},{:.9g},{:.9g}\n", a.time[k], a.validation_error(0, k), b.validation_error(0, k));
    });
    const ex::VirtualExperiment rotor_log = ex::run_virtual_experiment(
        {.system = ex::PaperSystem::rotor, .t_end = horizons.virtual_rotor, .perturb = {{"J_l", 5.0}, {"T_sl", 10.0}}, .seed = 7});
    ex::write_experiment_log(dir / "virtual_rotor_log.csv", rotor_log.log);
    const ex::ObserverGains rotor_gains = ex::paper_gains(ex::PaperSystem::rotor);
    const ex::LogEstimate rotor_estimate = ex::estimate_on_log(ex::PaperSystem::rotor, rotor_log.log, rotor_gains);
    const ex::RotorComparison rotor_virtual = ex::compare_rotor(rotor_log.log, rotor_estimate, rotor_gains);
    // e'e with e = (measured x1, differenced x2, x3) - xhat, and the certified bound from e'e(0), for Fig. 6(d).
    OutputFile virtual_rotor_file("--out", (dir / "virtual_rotor_ete.csv").string());
    virtual_rotor_file.commit([&](std::ostream& o) {
      o << "t,ete,bound\n";
      const ex::EstimateTrace& tr = rotor_estimate.trace;
      const ex::ExperimentLog& seen = rotor_estimate.observed;
      double ete0 = 0.0;
      for (Eigen::Index k = 0; k < tr.time.size(); ++k) {
        const double e1 = seen.outputs(0, k) - tr.estimates(0, k);
        const double ete = e1 * e1 + tr.validation_error.col(k).squaredNorm();
        if (k == 0) ete0 = ete;
        o << fmt::format("{:.9g},{:.9g},{:.9g}\n", tr.time[k], ete, rotor_gains.bound.squared_error_bound(ete0, tr.time[k] - tr.time[0]));
      }
    });

    std::vector<std::string> plots;
    if (have_gnuplot()) {
      progress("plots (gnuplot)");
      plots = make_plots(dir, horizons);
    } else {
      progress("gnuplot not found: no plots (apt-get install gnuplot-nox); CSVs and report.md are written");
    }
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

    std::ostringstream md;
    md << "# Reproduction of Doris et al. 2008 (observer designs), generated by `hysim reproduce`\n\n";
    if (quick)
      md << fmt::format("**Quick run (`--t-end-scale {:g}`): every horizon multiplied by {:g} (beam {:g} s, rotor {:g} s, virtual "
                        "experiments {:g} s and {:g} s). These are not the paper's horizons, so the figures are not the paper's.**\n\n",
                        horizons.scale, horizons.scale, horizons.beam, horizons.rotor, horizons.virtual_beam, horizons.virtual_rotor);
    md << fmt::format("Settling time: the last time |e_o| = |yhat2 - y2| exceeds 1 % of its peak over the run ({:g} s).\n", horizons.beam)
       << "Switches do not count the initial mode assignment. The rotor's bound is (12) with the certified rate "
          "(alpha, Q >= alpha P) instead of the printed lambda_min(Q)/lambda_min(P).\n\n";
    md << "## Beam (Sec. III, Fig. 3): 35 Hz, u0 = 50 N, paper gains L1, L2\n\n";
    md << "| figure | paper | monolithic (event-driven product) | sampled (h = 1e-4) | designed gains (monolithic) |\n|---|---|---|---|---|\n";
    const auto beam_row = [&](const std::string& what, const std::string& paper, auto get) {
      md << "| " << what << " | " << paper << " | " << get(beam_m) << " | " << get(beam_s) << " | " << get(beam_d) << " |\n";
    };
    beam_row("settling time of e_o [s]", "< 0.7", [](const BeamOutcome& o) { return fmt_g(o.result.settling_time_s); });
    beam_row(fmt::format("abs(e_o) at {:g} s [m]", horizons.beam), "-> 0", [](const BeamOutcome& o) { return fmt_g(std::abs(o.result.e_o.back())); });
    beam_row("plant switches", "-", [](const BeamOutcome& o) { return std::to_string(o.result.plant_switches); });
    beam_row("observer switches", "-", [](const BeamOutcome& o) { return std::to_string(o.result.observer_switches); });
    beam_row("first plant / observer switch [s]", "at different instants", [](const BeamOutcome& o) {
      return fmt_g(o.result.plant_switch_times.empty() ? NAN : o.result.plant_switch_times.front()) + " / " +
             fmt_g(o.result.observer_switch_times.empty() ? NAN : o.result.observer_switch_times.front());
    });
    beam_row("(4a)-(4b) certified", "claimed", [](const BeamOutcome& o) { return std::string(o.gains.certified ? "yes" : "no"); });
    beam_row("wall time [s]", "-", [](const BeamOutcome& o) { return fmt_g(o.result.wall_time_s); });
    md << "\nError-mode time shares (plant|observer), monolithic: " << mode_shares(beam_m) << ".\n\nSampled: "
       << mode_shares(beam_s) << ".\n\n";
    md << "## Rotor (Sec. IV, Fig. 6): u = 2 V, xhat(0) = [3 3 3], paper gains L, K\n\n";
    md << "| figure | paper | monolithic (Moreau, h = 1e-3) | sampled (h = 1e-3) | designed, monolithic | designed, sampled |\n|---|---|---|---|---|---|\n";
    const auto rotor_row = [&](const std::string& what, const std::string& paper, auto get) {
      md << "| " << what << " | " << paper << " | " << get(rotor_m) << " | " << get(rotor_s) << " | " << get(rotor_dm) << " | "
         << get(rotor_ds) << " |\n";
    };
    // The paper's times within the horizon, and the horizon's end (the same five at the paper's 10 s).
    std::vector<double> rotor_times;
    for (double t : {1.0, 2.0, 3.7, 5.0, 10.0})
      if (t <= horizons.rotor) rotor_times.push_back(t);
    if (rotor_times.empty() || rotor_times.back() != horizons.rotor) rotor_times.push_back(horizons.rotor);
    for (double t : rotor_times)
      rotor_row(fmt::format("e'e({:g} s)", t), t == 3.7 ? "~1e-3 (after 3.7 s)" : "-",
                [t](const RotorOutcome& o) { return fmt_g(o.result.error_norm_sq_at(t)); });
    rotor_row("e'e under the certified bound", "yes", [](const RotorOutcome& o) {
      return std::string(o.result.bound_holds ? "yes" : "no") + fmt::format(" (max ratio {:.3g})", o.result.max_bound_ratio);
    });
    rotor_row("printed (12) exceeded", "-", [](const RotorOutcome& o) {
      return o.result.printed_bound_exceeded ? fmt::format("yes, from {:.3g} s", o.result.printed_bound_first_exceeded_at)
                                             : std::string("no");
    });
    rotor_row("certified rate / printed rate [1/s]", "-",
              [](const RotorOutcome& o) { return fmt_g(o.gains.certified ? o.gains.bound.rate : 0.0) + " / " + fmt_g(o.printed_rate); });
    rotor_row("stick-slip period (last cycle) [s]", "limit cycle",
              [](const RotorOutcome& o) { return o.result.stick_slip.complete ? fmt_g(o.result.stick_slip.period_s) : "none"; });
    rotor_row("stick duration (last cycle) [s]", "-", [](const RotorOutcome& o) {
      return o.result.stick_slip.complete ? fmt_g(o.result.stick_slip.stick_duration_s) : "none";
    });
    rotor_row("plant / observer phase switches", "-", [](const RotorOutcome& o) {
      return fmt::format("{} / {}", o.result.plant_switches, o.result.observer_switches);
    });
    rotor_row("wall time [s]", "-", [](const RotorOutcome& o) { return fmt_g(o.result.wall_time_s); });
    md << "\nStick entries (sampled run, exact plant) [s]:";
    for (double t : rotor_s.result.stick_slip.stick_entries) md << " " << fmt_g(t);
    md << "; exits:";
    for (double t : rotor_s.result.stick_slip.stick_exits) md << " " << fmt_g(t);
    md << fmt::format("\n\n### Residual e'e versus h (paper gains)\n\n| h [s] | e'e({0:g}) monolithic | e'e({0:g}) sampled | "
                      "e'e({1:g}) monolithic | e'e({1:g}) sampled |\n|---|---|---|---|---|\n",
                      horizons.rotor, horizons.residual_early);
    for (const Residual& r : residuals)
      md << fmt::format("| {:g} | {} | {} | {} | {} |\n", r.h, fmt_g(r.monolithic), fmt_g(r.sampled), fmt_g(r.monolithic_early),
                        fmt_g(r.sampled_early));
    md << "\n## Virtual experiments (Figs. 3(e)-(f), 6(d)): perturbed plants, modelled sensors - not the paper's rig\n\n";
    md << "Beam: " << beam_log.description() << "\n\n";
    md << fmt::format("| gains | max abs(e_o), t >= {:g} s [m] | max abs(e_m) [m] | e_m / e_o | paper (rig) |\n|---|---|---|---|---|\n",
                      beam_log.options.t_end.value() / 2);
    for (const BeamVirtual& b : beam_virtual)
      md << fmt::format("| {} | {} | {} | {:.3g} | 2e-5 vs 2.2e-4, e_o at least 3x smaller |\n", b.gains, fmt_g(b.c.max_abs_e_o),
                        fmt_g(b.c.max_abs_e_m), b.c.ratio());
    md << "\nRotor (paper gains): " << rotor_log.description() << "\n\n";
    md << fmt::format(
        "| figure | value | paper (rig) |\n|---|---|---|\n| e'e at the end | {} | ~1e-1 after 3.7 s |\n| floor (max e'e, last quarter) | {} | - |\n"
        "| largest e'e / bound | {:.3g} at {:.3g} s | under the bound |\n| first time above the bound | {} | - |\n",
        fmt_g(rotor_virtual.final_squared_error), fmt_g(rotor_virtual.floor), rotor_virtual.max_ratio_to_bound, rotor_virtual.at,
        rotor_virtual.first_above_bound < 0 ? std::string("never") : fmt::format("{:.3g} s", rotor_virtual.first_above_bound));
    md << "\nThe bound (12) is the nominal, noise-free model's: on a perturbed plant with quantised encoders e'e "
          "settles on a floor, so the bound is crossed once it falls below that floor.\n";
    md << "\n## Findings (computed by the framework's checks)\n\n";
    std::vector<std::string> findings = beam_m.findings;
    for (const RotorOutcome* o : {&rotor_m, &rotor_s, &rotor_dm, &rotor_ds})
      for (const std::string& f : o->findings) {
        // Findings about the model or the gains repeat in every run; say them once.
        const bool about_run = f.rfind("e'e", 0) == 0;
        const std::string tagged = fmt::format("rotor ({} gains{}{}): {}", o->request.gains, about_run ? ", " : "",
                                               about_run ? std::string(to_string(o->request.integration)) : "", f);
        if (std::find(findings.begin(), findings.end(), tagged) == findings.end()) findings.push_back(tagged);
      }
    for (const std::string& f : findings) md << "- " << f << "\n";
    md << "\n## Plots\n\n";
    if (plots.empty()) md << "gnuplot was not found: no plots.\n";
    for (const std::string& p : plots) md << "![" << p << "](" << p << ")\n";
    md << fmt::format("\nWall time of the whole reproduction: {:.2f} s.\n", wall);
    report_file.commit([&](std::ostream& o) { o << md.str(); });
    progress(fmt::format("done in {:.2f} s: {}", wall, (dir / "report.md").string()));
    fmt::print("{}", md.str());
    exit_code() = exit_ok;
  });
}

const CommandRegistration reproduce_registration{45, &add_reproduce_command};

}  // namespace
}  // namespace hysim::cli
