// The full-order beam: the 112-DOF Euler-Bernoulli finite-element beam (224 states) that Doris et
// al. 2008 reduced to 3 DOF because simulating and observing it online was too expensive. Answers:
//
//  1. How far CSDP scales on the LMIs (4a)-(4b): designs on modal reductions of 3, 6, 12, 24 modes
//     (6 ... 48 states), each in a child process under a wall-time budget (a CSDP solve cannot be
//     interrupted otherwise), the fitted growth exponent of the solve time, and its extrapolation
//     to the 224 full-order states.
//  2. What to do when it does not: design on the 3-mode reduction (the paper's order) and lift
//     the gain, L_j = blkdiag(Phi, Phi) L_r,j (output injection into the designed modes only; Phi
//     the mass-normalised mode shapes), then check on the full model what can be checked without
//     the LMIs: the closed-loop abscissae of A_j - L_j C and the error of a full-order run. That is
//     evidence, not a certificate.
//  3. Whether the observer's online step (SampledPwlObserver, exact ZOH per mode) runs in real time
//     at 1 kHz and 10 kHz, at full order and on the reduction.
//  4. The cost per simulated second of plant + observer at full order in each paradigm that
//     applies: event-driven (the coupled product automaton, CVODE BDF with the composed Jacobian)
//     and sampled time-stepping (the plant by its exact ZOH step per mode, the observer by its
//     online step). The exact PWL paradigm is not run: its bracketing step is 1/16 of the fastest
//     period of the augmented matrix, about 1e-7 s for the stiff high element modes (printed).
//
//   fe_beam_scaling [--quick] [--out DIR] [--budget SECONDS]
//
// CPU times (the machine is shared), medians of 5 repetitions for the online steps. Writes
// DIR/fe_beam_scaling.json.
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <functional>
#include <iostream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <string>
#include <thread>
#include <vector>

#include <Eigen/Eigenvalues>

#include "bench_support.hpp"
#include "hysim/models/fe_beam.hpp"
#include "hysim/models/paper_beam.hpp"
#include "hysim/observers/pwl_observer_automaton.hpp"
#include "hysim/observers/pwl_observer_design.hpp"
#include "hysim/observers/sampled_pwl_observer.hpp"
#include "hysim/solvers/event_driven.hpp"

using namespace hysim;
using json = nlohmann::json;

namespace {

double cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

double spectral_abscissa(const Matrix& A) { return Eigen::EigenSolver<Matrix>(A, false).eigenvalues().real().maxCoeff(); }

// ---- 1. LMI design on a reduction, in a child process under a budget ----
struct DesignRun {
  int modes = 0;
  bool finished = false;
  json result;  // status, message, alpha, solve_time_s, L (when certified)
  double wall_s = 0.0;
};

DesignRun design_in_child(const models::FeBeam& beam, int modes, double budget_s) {
  DesignRun run;
  run.modes = modes;
  int fds[2];
  if (pipe(fds) != 0) throw std::runtime_error("pipe failed");
  std::fflush(stdout);  // or the child's stdio would print the parent's buffered lines again
  const auto start = std::chrono::steady_clock::now();
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("fork failed");
  if (pid == 0) {
    close(fds[0]);
    json out;
    try {
      const PwlObserverDesign d = design_pwl_observer(PwlSystem::from(beam.modal_reduction(modes)));
      out = {{"status", d.ok() ? "certified" : "not certified"}, {"message", d.message}, {"alpha", d.certificate.alpha},
             {"solve_time_s", d.solve_time_s}};
      if (d.ok()) {
        json gains = json::array();
        for (const Matrix& L : d.L) gains.push_back(std::vector<double>(L.data(), L.data() + L.size()));
        out["L"] = gains;
      }
    } catch (const std::exception& e) {
      out = {{"status", "error"}, {"message", e.what()}};
    }
    const std::string text = out.dump();
    std::size_t written = 0;
    while (written < text.size()) {
      const ssize_t w = write(fds[1], text.data() + written, text.size() - written);
      if (w <= 0) break;
      written += static_cast<std::size_t>(w);
    }
    close(fds[1]);
    _exit(0);
  }
  close(fds[1]);
  std::string text;
  char buffer[4096];
  int status = 0;
  for (;;) {
    // Drain the pipe while waiting, so a large answer cannot block the child.
    fd_set set;
    FD_ZERO(&set);
    FD_SET(fds[0], &set);
    timeval tv{0, 100000};
    if (select(fds[0] + 1, &set, nullptr, nullptr, &tv) > 0) {
      const ssize_t r = read(fds[0], buffer, sizeof buffer);
      if (r > 0) text.append(buffer, static_cast<std::size_t>(r));
    }
    if (waitpid(pid, &status, WNOHANG) == pid) {
      for (ssize_t r; (r = read(fds[0], buffer, sizeof buffer)) > 0;) text.append(buffer, static_cast<std::size_t>(r));
      run.finished = WIFEXITED(status) && !text.empty();
      break;
    }
    if (std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() > budget_s) {
      kill(pid, SIGKILL);
      waitpid(pid, &status, 0);
      break;
    }
  }
  close(fds[0]);
  run.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (run.finished) run.result = json::parse(text);
  return run;
}

// ---- 3./4. sampled time-stepping: the plant by its exact ZOH step, the observer online ----
struct SampledRun {
  double plant_step_s = 0.0;     // CPU per plant step (median)
  double observer_step_s = 0.0;  // CPU per observer step (median)
  double setup_s = 0.0;          // both discretisations (matrix exponentials)
  double output_error_start = 0.0;  // |y - yhat| at t = 0
  double output_error_late = 0.0;   // max |y - yhat| over the last 10 % of the run
  double output_floor_late = 0.0;   // the same started without error: what the hold of y costs
  long observer_switches = 0;
};

SampledRun run_sampled(const PwlSystem& plant, const std::vector<Matrix>& gains, const Vector& x0, const Vector& xhat0,
                       const std::function<double(double)>& input, double h, double t_end, int reps) {
  SampledRun out;
  const long steps = std::lround(t_end / h);
  const double setup_start = cpu_seconds();
  const Matrix zero = Matrix::Zero(plant.state_dim(), plant.output_dim());
  SampledPwlObserver exact_plant(plant, {zero, zero}, h);  // L = 0: the plant itself, input held
  SampledPwlObserver observer(plant, gains, h);
  out.setup_s = cpu_seconds() - setup_start;

  std::vector<double> y(static_cast<std::size_t>(steps)), u(static_cast<std::size_t>(steps));
  std::vector<double> plant_times, observer_times;
  for (int rep = 0; rep < reps; ++rep) {
    SampledObserverState s = exact_plant.make_state(x0);
    Vector uk(1), dummy(1);
    dummy[0] = 0.0;
    const double t0 = cpu_seconds();
    for (long k = 0; k < steps; ++k) {
      uk[0] = u[static_cast<std::size_t>(k)] = input(static_cast<double>(k) * h);
      y[static_cast<std::size_t>(k)] = plant.C.row(0).dot(s.xhat);
      exact_plant.step(s, dummy, uk);
    }
    plant_times.push_back((cpu_seconds() - t0) / static_cast<double>(steps));
  }
  // The estimate at each step is compared with the plant's at the same time: rerun the plant
  // alongside once, untimed, for the error figures.
  Vector yk(1), uk(1);
  for (int rep = 0; rep < reps; ++rep) {
    SampledObserverState o = observer.make_state(xhat0);
    const double t0 = cpu_seconds();
    for (long k = 0; k < steps; ++k) {
      yk[0] = y[static_cast<std::size_t>(k)];
      uk[0] = u[static_cast<std::size_t>(k)];
      observer.step(o, yk, uk);
    }
    observer_times.push_back((cpu_seconds() - t0) / static_cast<double>(steps));
    if (rep == 0) out.observer_switches = o.mode_switches;
  }
  out.plant_step_s = median(plant_times);
  out.observer_step_s = median(observer_times);
  out.output_error_start = std::abs(plant.C.row(0).dot(x0 - xhat0));
  for (const Vector* start : {&xhat0, &x0}) {
    SampledObserverState o = observer.make_state(*start);
    double late = 0.0;
    for (long k = 0; k < steps; ++k) {
      uk[0] = u[static_cast<std::size_t>(k)];
      yk[0] = y[static_cast<std::size_t>(k)];
      if (k >= steps - steps / 10) late = std::max(late, std::abs(yk[0] - plant.C.row(0).dot(o.xhat)));
      observer.step(o, yk, uk);
    }
    (start == &xhat0 ? out.output_error_late : out.output_floor_late) = late;
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  bool quick = false;
  std::string out_dir = ".";
  double budget_s = 300.0;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw std::runtime_error(a + " needs a value");
      return argv[++i];
    };
    if (a == "--quick") {
      quick = true;
      budget_s = 30.0;
    } else if (a == "--out") {
      out_dir = value();
    } else if (a == "--budget") {
      budget_s = std::stod(value());
    } else {
      std::cerr << "usage: fe_beam_scaling [--quick] [--out DIR] [--budget SECONDS]\n";
      return 2;
    }
  }

  bench::make_output_directory(out_dir, "fe_beam_scaling");
  const models::FeBeam beam = models::fe_beam({});  // 56 elements, 112 DOF
  const BimodalPwlSystem full = beam.system();
  const int n = full.state_dim();
  const models::PaperBeam paper = models::paper_beam();
  const double u0 = paper.excitation_amplitude_N, omega = 2.0 * std::numbers::pi * paper.excitation_frequency_hz;
  const auto input = [u0, omega](double t) { return u0 * std::sin(omega * t); };
  json report;
  report["model"] = {{"dof", beam.dof()}, {"states", n}, {"f1_hz", beam.free_frequencies_hz(1)[0]},
                     {"fastest_eigenvalue_modulus", Eigen::EigenSolver<Matrix>(full.A1, false).eigenvalues().cwiseAbs().maxCoeff()}};
  const double rho = report["model"]["fastest_eigenvalue_modulus"];
  std::printf("FE beam: %d DOF, %d states, f1 = %.2f Hz, fastest |eigenvalue| %.3g 1/s (exact-PWL bracketing step %.2g s)\n",
              beam.dof(), n, report["model"]["f1_hz"].get<double>(), rho, 2.0 * std::numbers::pi / 16.0 / rho);

  // 1. CSDP scaling on the reductions.
  std::vector<int> modes_list = quick ? std::vector<int>{3, 6} : std::vector<int>{3, 6, 12, 24};
  json designs = json::array();
  std::vector<Matrix> reduced_gains;
  std::vector<double> fit_n, fit_t;
  for (int modes : modes_list) {
    const DesignRun d = design_in_child(beam, modes, budget_s);
    json row = {{"modes", modes}, {"states", 2 * modes}, {"finished", d.finished}, {"wall_s", d.wall_s}};
    if (d.finished) {
      row.update(d.result);
      std::printf("LMI design, %2d modes (%2d states): %s, alpha %.4g 1/s, CSDP %.3g s\n", modes, 2 * modes,
                  d.result["status"].get<std::string>().c_str(), d.result.value("alpha", 0.0), d.result.value("solve_time_s", 0.0));
      if (d.result.value("solve_time_s", 0.0) > 0.05) fit_n.push_back(2.0 * modes), fit_t.push_back(d.result["solve_time_s"]);
      if (modes == 3 && d.result.contains("L"))
        for (const auto& flat : d.result["L"]) {
          const std::vector<double> v = flat;
          reduced_gains.push_back(Eigen::Map<const Matrix>(v.data(), 2 * modes, 1));
        }
    } else {
      std::printf("LMI design, %2d modes (%2d states): not finished within the %.0f s budget (killed)\n", modes, 2 * modes, budget_s);
    }
    row.erase("L");
    designs.push_back(row);
    if (!d.finished) break;  // larger ones only take longer
  }
  report["lmi_designs"] = designs;
  if (fit_n.size() >= 2) {
    double mx = 0, my = 0;
    for (std::size_t i = 0; i < fit_n.size(); ++i) mx += std::log(fit_n[i]), my += std::log(fit_t[i]);
    mx /= static_cast<double>(fit_n.size()), my /= static_cast<double>(fit_n.size());
    double sxy = 0, sxx = 0;
    for (std::size_t i = 0; i < fit_n.size(); ++i)
      sxy += (std::log(fit_n[i]) - mx) * (std::log(fit_t[i]) - my), sxx += (std::log(fit_n[i]) - mx) * (std::log(fit_n[i]) - mx);
    const double p = sxy / sxx;
    const double extrapolated = fit_t.back() * std::pow(static_cast<double>(n) / fit_n.back(), p);
    report["csdp_growth_exponent"] = p;
    report["csdp_extrapolated_full_order_s"] = extrapolated;
    std::printf("CSDP solve time grows as n^%.2f; extrapolated to %d states: %.3g s (%.3g days)\n", p, n, extrapolated,
                extrapolated / 86400.0);
  }
  if (reduced_gains.size() != 2) {
    std::printf("the 3-mode design was not certified: no gains to lift, stopping\n");
    std::ofstream(out_dir + "/fe_beam_scaling.json") << report.dump(2) << "\n";
    return 1;
  }

  // 2. Lift the 3-mode gains to full order and check what can be checked.
  const int r = 3;
  const Matrix Phi = beam.mode_shapes(r);
  Matrix T = Matrix::Zero(n, 2 * r);
  T.topLeftCorner(beam.dof(), r) = Phi;
  T.bottomRightCorner(beam.dof(), r) = Phi;
  const std::vector<Matrix> lifted = {T * reduced_gains[0], T * reduced_gains[1]};
  const double abscissa1 = spectral_abscissa(full.A1 - lifted[0] * full.C), abscissa2 = spectral_abscissa(full.A2 - lifted[1] * full.C);
  const double open1 = spectral_abscissa(full.A1), open2 = spectral_abscissa(full.A2);
  report["lifted_gains"] = {{"closed_loop_abscissa", {abscissa1, abscissa2}}, {"open_loop_abscissa", {open1, open2}}};
  std::printf("lifted 3-mode gains on the full model: closed-loop abscissae %.4g, %.4g 1/s (open loop %.4g, %.4g)\n", abscissa1,
              abscissa2, open1, open2);

  // The plant starts 0.1 mm up at mid-span in the first mode (off the contact plane, so its mode
  // is clear), the estimate 1 mm further up.
  const PwlSystem plant = PwlSystem::from(full);
  const double mid = beam.h.dot(Phi.col(0));
  Vector x0 = Vector::Zero(n), xhat0 = Vector::Zero(n);
  x0.head(beam.dof()) = Phi.col(0) * (1e-4 / mid);
  xhat0.head(beam.dof()) = Phi.col(0) * (1.1e-3 / mid);

  // 3. Online steps, full order and reduced, at 1 kHz and 10 kHz.
  const BimodalPwlSystem reduced = beam.modal_reduction(r);
  const PwlSystem reduced_plant = PwlSystem::from(reduced);
  Vector xr0 = Vector::Zero(2 * r), xhatr0 = Vector::Zero(2 * r);
  xr0[0] = 1e-4 / mid;
  xhatr0[0] = 1.1e-3 / mid;
  json online = json::array();
  const double t_sampled = quick ? 0.1 : 1.0;
  for (double h : {1e-3, 1e-4}) {
    for (const bool at_full : {true, false}) {
      const SampledRun s = at_full ? run_sampled(plant, lifted, x0, xhat0, input, h, t_sampled, 5)
                                   : run_sampled(reduced_plant, reduced_gains, xr0, xhatr0, input, h, t_sampled, 5);
      const int states = at_full ? n : 2 * r;
      const double rt = h / s.observer_step_s;
      online.push_back({{"states", states}, {"h", h}, {"t_end", t_sampled}, {"observer_step_s", s.observer_step_s},
                        {"plant_step_s", s.plant_step_s}, {"setup_s", s.setup_s}, {"real_time_factor", rt},
                        {"plant_and_observer_cpu_per_simulated_s", (s.observer_step_s + s.plant_step_s) / h},
                        {"output_error_start", s.output_error_start}, {"output_error_last_10pct", s.output_error_late},
                        {"output_error_last_10pct_without_initial_error", s.output_floor_late},
                        {"observer_switches", s.observer_switches}});
      std::printf("online step, %3d states, %5.0f Hz: observer %.3g us (%.0fx real time), plant %.3g us, set-up %.3g s; "
                  "plant+observer %.3g CPU s per simulated s; |y - yhat| %.3g at 0, <= %.3g over the last 10 %% of %.1f s "
                  "(%.3g when started without error)\n",
                  states, 1.0 / h, 1e6 * s.observer_step_s, rt, 1e6 * s.plant_step_s, s.setup_s, (s.observer_step_s + s.plant_step_s) / h,
                  s.output_error_start, s.output_error_late, t_sampled, s.output_floor_late);
    }
  }
  report["online"] = online;

  // 4. Event-driven plant + observer at full order (the coupled product, 2n states), short horizon.
  {
    const double t_end = quick ? 2e-4 : 2e-3;
    const HybridAutomaton coupled = couple_pwl_plant_and_observer(plant, lifted).automaton;
    Vector z0(2 * n);
    z0 << x0, xhat0;
    Context ctx = coupled.make_context(z0);
    ctx.set_input([input](double t, VectorRef u) { u[0] = input(t); }, 1.0 / omega);
    EventDrivenOptions o;
    o.t_end = t_end;
    o.rtol = 1e-6;
    o.atol = 1e-10;
    HybridArc arc;
    const double t0 = cpu_seconds();
    const EventDrivenSummary s = simulate_event_driven(coupled, ctx, o, arc);
    const double cpu = cpu_seconds() - t0;
    report["event_driven_full_order"] = {{"t_end", t_end}, {"ok", s.ok()}, {"cpu_s", cpu}, {"steps", s.steps},
                                         {"cpu_per_simulated_s", cpu / t_end}, {"jacobian_used", s.jacobian_used},
                                         {"summary", s.brief_report()}};
    std::printf("event-driven plant+observer, %d states, rtol 1e-6, %.0e s simulated: %.3g CPU s (%ld steps) -> %.3g CPU s per simulated s\n",
                2 * n, t_end, cpu, s.steps, cpu / t_end);
  }

  std::ofstream(out_dir + "/fe_beam_scaling.json") << report.dump(2) << "\n";
  std::printf("wrote %s/fe_beam_scaling.json\n", out_dir.c_str());
  return 0;
}
