// Certified common-gain observers for the finite-element beam without an SDP
// (pwl_circle_design.hpp): for modal reductions of 3, 6, 12, 24 modes (6 ... 48 states) and the
// full 112-mode, 224-state model, the circle design's alpha and solve time, and for the
// reductions CSDP's largest alpha for the same gain (verify_pwl_gains_rate, kappa as given).
//
//   circle_certificate [--quick] [--sdp-max-states N] [--kappa K]     (defaults 48 and 1e4)
//
// --quick: the reductions up to 12 modes and random systems up to n = 50, no full-order run (seconds).
//
// Prints one line per order; wall-clock times on a shared machine. Then the full-order observer
// with the certified gain: the plant (exact ZOH step per mode) and the observer's online step
// (SampledPwlObserver) at 1 kHz and 10 kHz, the beam excited as in the paper and the estimate
// started 1 mm off at mid-span in mode 1; e'e against the certified rate, and the real-time factor.
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <numbers>
#include <random>
#include <vector>

#include "hysim/models/fe_beam.hpp"
#include "hysim/models/paper_beam.hpp"
#include "hysim/models/paper_rotor.hpp"
#include "hysim/models/random_systems.hpp"
#include "hysim/observers/lure_observer_design.hpp"
#include "hysim/observers/lure_riccati_certificate.hpp"
#include "hysim/observers/pwl_circle_design.hpp"
#include "hysim/observers/sampled_pwl_observer.hpp"

#include <Eigen/Eigenvalues>
#include <unsupported/Eigen/MatrixFunctions>

using namespace hysim;

namespace {

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

struct ErrorLog {
  std::vector<std::pair<double, double>> samples;  // (t, e'e / e'e(0))
  long switches = 0;
};

// The rate at which e'e decays while above the floor the end of the run settles at: a
// least-squares fit of log(e'e) from 1e-2 e'e(0) down to 100 times the floor (the floor: the
// largest value over the last 10 % of the run).
std::pair<double, double> fitted_rate(const ErrorLog& log) {
  double floor = 0.0;
  for (auto it = log.samples.rbegin(); it != log.samples.rbegin() + static_cast<long>(log.samples.size() / 10); ++it)
    floor = std::max(floor, it->second);
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  int count = 0;
  for (const auto& [t, r] : log.samples) {
    if (r > 1e-2 || r < 100.0 * floor) continue;
    sx += t, sy += std::log(r), sxx += t * t, sxy += t * std::log(r);
    ++count;
  }
  return {count > 2 ? -(count * sxy - sx * sy) / (count * sxx - sx * sx) : 0.0, floor};
}

double ratio_at(const ErrorLog& log, double t) {
  for (const auto& [ti, r] : log.samples)
    if (ti >= t) return r;
  return log.samples.back().second;
}

struct RunSetup {
  Vector x0, xhat0;
  double u0 = 0.0, omega = 0.0;
};

RunSetup run_setup(const models::FeBeam& beam, int n) {
  const models::PaperBeam paper = models::paper_beam();
  RunSetup r;
  r.u0 = paper.excitation_amplitude_N;
  r.omega = 2.0 * std::numbers::pi * paper.excitation_frequency_hz;
  const double mid = beam.h.dot(beam.mode_shapes(1).col(0));
  r.x0 = Vector::Zero(n);
  r.xhat0 = Vector::Zero(n);
  r.x0[0] = 1e-4 / mid;     // modal coordinates: eta_1 puts mid-span 0.1 mm up
  r.xhat0[0] = 1.1e-3 / mid;  // the estimate 1 mm further up
  return r;
}

// The continuous-time observer: plant and observer as one linear system per pair of modes (i, j),
// stepped exactly (matrix exponential, the shared input held over the step, which the error
// dynamics does not see since both get the same u); the pair is chosen at the start of each step,
// so a switch is late by less than h. This is what the certificate speaks about.
ErrorLog run_continuous_observer(const PwlSystem& plant, const Matrix& L, const RunSetup& setup, double h, double t_end) {
  const int n = plant.state_dim();
  const Vector H = plant.boundaries.front().H;
  Matrix step[2][2];
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j) {
      Matrix M = Matrix::Zero(2 * n + 1, 2 * n + 1);
      M.topLeftCorner(n, n) = plant.A[i];
      M.block(n, 0, n, n) = L * plant.C;
      M.block(n, n, n, n) = plant.A[j] - L * plant.C;
      M.block(0, 2 * n, n, 1) = plant.B;
      M.block(n, 2 * n, n, 1) = plant.B;
      step[i][j] = Matrix((M * h).exp()).topRows(2 * n);
    }
  Vector z(2 * n + 1), next(2 * n);
  z << setup.x0, setup.xhat0, 0.0;
  const double e0 = (setup.x0 - setup.xhat0).squaredNorm();
  ErrorLog log;
  int previous = -1;
  const long steps = std::lround(t_end / h);
  for (long k = 0; k <= steps; ++k) {
    const double t = static_cast<double>(k) * h;
    log.samples.emplace_back(t, (z.head(n) - z.segment(n, n)).squaredNorm() / e0);
    const int i = H.dot(z.head(n)) <= 0.0 ? 0 : 1, j = H.dot(z.segment(n, n)) <= 0.0 ? 0 : 1;
    if (previous >= 0 && j != previous) ++log.switches;
    previous = j;
    z[2 * n] = setup.u0 * std::sin(setup.omega * t);
    next.noalias() = step[i][j] * z;
    z.head(2 * n) = next;
  }
  return log;
}

// The online observer (SampledPwlObserver: y held over each sample) against the plant stepped
// exactly per mode; also the step's cost.
ErrorLog run_online_observer(const PwlSystem& plant, const std::vector<Matrix>& gains, const RunSetup& setup, double h, double t_end,
                             double* step_s) {
  const int n = plant.state_dim();
  const Matrix zero = Matrix::Zero(n, plant.output_dim());
  SampledPwlObserver exact_plant(plant, {zero, zero}, h);
  SampledPwlObserver observer(plant, gains, h);
  SampledObserverState xs = exact_plant.make_state(setup.x0), os = observer.make_state(setup.xhat0);
  const long steps = std::lround(t_end / h);
  Vector y(1), u(1), none(1);
  none[0] = 0.0;
  const double e0 = (setup.x0 - setup.xhat0).squaredNorm();
  std::vector<double> times;
  ErrorLog log;
  for (long k = 0; k < steps; ++k) {
    const double t = static_cast<double>(k) * h;
    u[0] = setup.u0 * std::sin(setup.omega * t);
    y[0] = plant.C.row(0).dot(xs.xhat);
    log.samples.emplace_back(t, (xs.xhat - os.xhat).squaredNorm() / e0);
    const auto t0 = std::chrono::steady_clock::now();
    observer.step(os, y, u);
    times.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    exact_plant.step(xs, none, u);
  }
  log.switches = os.mode_switches;
  *step_s = median(times);
  return log;
}

// Random systems: the circle design at n = 8 ... 500 and CSDP's alpha for the same gain where n
// is small enough; and the system without a common P, where both must say so.
void report_random(int sdp_max_states, double kappa, int max_n) {
  fmt::print("\nrandom rank-one PWL systems (one output):\n{:>5} {:>10} {:>9} {:>10} {:>9} {:>10}  {}\n", "n", "alpha", "time_s", "sdp_alpha",
             "sdp_s", "rel_diff", "no common P (L = 0): circle / CSDP");
  for (int n : {8, 24, 50, 200, 500}) {
    if (n > max_n) break;
    const PwlSystem plant = models::random_rank_one_pwl(n, 11u + static_cast<unsigned>(n));
    const CircleObserverDesign d = design_pwl_observer_circle(plant);
    std::string sdp = "-", sdp_s = "-", diff = "-", zero = "-";
    PwlDesignOptions options;
    options.conditioning_bound = kappa;
    if (n <= sdp_max_states && d.ok()) {
      const PwlObserverDesign v = verify_pwl_gains_rate(plant, d.design.L, options);
      sdp = v.ok() ? fmt::format("{:.6g}", v.certificate.alpha) : std::string(to_string(v.status));
      sdp_s = fmt::format("{:.2f}", v.solve_time_s);
      if (v.ok()) diff = fmt::format("{:+.2e}", (d.design.certificate.alpha - v.certificate.alpha) / v.certificate.alpha);
    }
    const PwlSystem none = models::pwl_without_common_lyapunov(n, 11u + static_cast<unsigned>(n));
    const Matrix L0 = Matrix::Zero(n, 1);
    const CircleObserverDesign c = certify_common_gain(none, L0);
    zero = fmt::format("{} ({:.2f} s)", to_string(c.design.status), c.design.solve_time_s);
    if (n <= sdp_max_states) zero += std::string(" / ") + std::string(to_string(verify_pwl_gains_rate(none, {L0, L0}, options).status));
    fmt::print("{:>5} {:>10.6g} {:>9.3f} {:>10} {:>9} {:>10}  {}\n", n, d.ok() ? d.design.certificate.alpha : 0.0, d.design.solve_time_s, sdp,
               sdp_s, diff, zero);
    if (!d.ok()) fmt::print("      {}\n", d.design.message);
  }
}

// (14) for given gains by the Riccati inequality (lure_riccati_certificate.hpp): the rotor's paper
// gains, and passive systems x' = (J - R) x - G rho(G^T x) with l = 4 multipliers (P = I
// certifies 2 lambda_min(R) with L = 0, K = 0), against CSDP's bisection where n is small.
void report_lure(int sdp_max_states, int max_n) {
  fmt::print("\nLur'e observers, (14) for given gains:\n{:>12} {:>10} {:>9} {:>10} {:>9} {:>10}\n", "system", "alpha", "time_s",
             "sdp_alpha", "sdp_s", "rel_diff");
  auto row = [&](const std::string& name, const LureSystem& system, const Matrix& L, const Matrix& K, double loop_slope) {
    LureRiccatiOptions o;
    o.loop_slope = loop_slope;
    const LureRiccatiCertificate c = certify_lure_gains(system, L, K, o);
    std::string sdp = "-", sdp_s = "-", diff = "-";
    if (system.state_dim() <= sdp_max_states) {
      LureDesignOptions so;
      so.loop_slope = loop_slope;
      so.conditioning_bound = 1e6;
      const LureObserverDesign v = verify_lure_gains_rate(system, L, K, so);
      sdp = v.ok() ? fmt::format("{:.6g}", v.certificate.alpha) : std::string(to_string(v.status));
      sdp_s = fmt::format("{:.2f}", v.solve_time_s);
      if (v.ok() && c.ok()) diff = fmt::format("{:+.2e}", (c.design.certificate.alpha - v.certificate.alpha) / v.certificate.alpha);
    }
    fmt::print("{:>12} {:>10.6g} {:>9.3f} {:>10} {:>9} {:>10}{}\n", name, c.ok() ? c.design.certificate.alpha : 0.0, c.design.solve_time_s, sdp,
               sdp_s, diff, c.ok() ? "" : "  " + c.design.message);
  };
  const models::PaperRotor rotor = models::paper_rotor();
  row("rotor", rotor.system(), rotor.paper_L, rotor.paper_K, LureDesignOptions::for_inclusion(rotor.inclusion()).loop_slope);
  for (int n : {12, 24, 50, 200, 500}) {
    if (n > max_n) break;
    const int l = 4;
    const LureSystem s = models::random_passive_lure(n, l, 7u + static_cast<unsigned>(n));
    row(fmt::format("passive {}", n), s, Matrix::Zero(n, 1), Matrix::Zero(l, 1), 0.0);
  }
}

// The online observer at 1 kHz and 10 kHz: e'e and the step's cost.
void report_online_runs(const PwlSystem& plant, const std::vector<Matrix>& gains, const RunSetup& setup) {
  for (double h : {1e-3, 1e-4}) {
    double step_s = 0.0;
    const ErrorLog log = run_online_observer(plant, gains, setup, h, 1.0, &step_s);
    const auto [rate, floor] = fitted_rate(log);
    fmt::print("full order, the online observer (y held, h = {:g} s): e'e/e'e(0) = {:.3g} at 0.1 s, {:.3g} at 0.2 s, floor {:.3g}; "
               "fitted rate {:.4g} 1/s; step median {:.3g} us, {:.0f}x real time; {} estimate switches\n",
               h, ratio_at(log, 0.1), ratio_at(log, 0.2), floor, rate, 1e6 * step_s, h / step_s, log.switches);
  }
}

void report_runs(const models::FeBeam& beam, const PwlSystem& plant, const CircleObserverDesign& d) {
  const RunSetup setup = run_setup(beam, plant.state_dim());
  const double alpha = d.design.certificate.alpha;
  {
    const double h = 2e-5;
    const auto t0 = std::chrono::steady_clock::now();
    const ErrorLog log = run_continuous_observer(plant, d.design.L.front(), setup, h, 1.0);
    const auto [rate, floor] = fitted_rate(log);
    fmt::print("full order, the continuous observer (exact steps of h = {:g} s): e'e/e'e(0) = {:.3g} at 0.05 s, {:.3g} at 0.1 s, {:.3g} "
               "at 0.2 s, floor {:.3g}; fitted decay rate of e'e {:.4g} 1/s (certified alpha {:.4g} 1/s, so e'e <= prefactor "
               "exp(-alpha t)); {} estimate switches; {:.1f} s\n",
               h, ratio_at(log, 0.05), ratio_at(log, 0.1), ratio_at(log, 0.2), floor, rate, alpha, log.switches,
               std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  report_online_runs(plant, d.design.L, setup);
}

// A slower certified design (CircleDesignOptions::target_alpha) for smaller gains, and the online
// observer with it.
void report_slower_design(const models::FeBeam& beam, const PwlSystem& plant, double target) {
  CircleDesignOptions o;
  o.target_alpha = target;
  const CircleObserverDesign d = design_pwl_observer_circle(plant, o);
  fmt::print("full order, synthesised for alpha = {:g} 1/s: {}, certified alpha {:.4g} 1/s, |L| = {:.3g}, {:.2f} s\n", target,
             to_string(d.design.status), d.design.certificate.alpha, d.design.gain_norms.empty() ? 0.0 : d.design.gain_norms.front(),
             d.design.solve_time_s);
  if (!d.ok()) return;
  const RunSetup setup = run_setup(beam, plant.state_dim());
  report_online_runs(plant, d.design.L, setup);
}

}  // namespace

int main(int argc, char** argv) {
  int sdp_max_states = 48;
  double kappa = 1e4;
  bool quick = false;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--quick") == 0) quick = true;
    else if (i + 1 < argc && std::strcmp(argv[i], "--sdp-max-states") == 0) sdp_max_states = std::atoi(argv[++i]);
    else if (i + 1 < argc && std::strcmp(argv[i], "--kappa") == 0) kappa = std::atof(argv[++i]);
    else {
      fmt::print(stderr, "usage: circle_certificate [--quick] [--sdp-max-states N] [--kappa K]\n");
      return 2;
    }
  }
  const models::FeBeam beam = models::fe_beam();
  PwlSystem full_plant;
  CircleObserverDesign full_design;
  fmt::print("{:>6} {:>6} {:>10} {:>22} {:>9} {:>10} {:>10} {:>8}  verdicts\n", "modes", "states", "alpha", "bracket", "time_s",
             "sdp_alpha", "sdp_time_s", "rel_diff");
  for (int modes : {3, 6, 12, 24, beam.dof()}) {
    if (quick && modes > 12) break;
    const PwlSystem plant = PwlSystem::from(beam.modal_reduction(modes));
    const CircleObserverDesign d = design_pwl_observer_circle(plant);
    if (modes == beam.dof() && d.ok()) full_plant = plant, full_design = d;
    std::string sdp = "-", sdp_time = "-", diff = "-", verdict = std::string(to_string(d.design.status));
    if (plant.state_dim() <= sdp_max_states && !d.design.L.empty()) {
      PwlDesignOptions options;
      options.conditioning_bound = kappa;
      const PwlObserverDesign v = verify_pwl_gains_rate(plant, d.design.L, options);
      sdp = v.ok() ? fmt::format("{:.6g}", v.certificate.alpha) : "none";
      sdp_time = fmt::format("{:.3f}", v.solve_time_s);
      if (v.ok() && d.ok()) diff = fmt::format("{:+.2e}", (d.design.certificate.alpha - v.certificate.alpha) / v.certificate.alpha);
      verdict += std::string(" / CSDP ") + std::string(to_string(v.status));
    }
    fmt::print("{:>6} {:>6} {:>10.6g} [{:>9.6g}, {:>9.6g}] {:>9.3f} {:>10} {:>10} {:>8}  {}\n", modes, plant.state_dim(),
               d.ok() ? d.design.certificate.alpha : 0.0, d.search.alpha_feasible, d.search.alpha_infeasible, d.design.solve_time_s, sdp,
               sdp_time, diff, verdict);
    if (!d.ok()) fmt::print("       {}\n", d.design.message);
    for (const PwlLmiCheck& block : d.design.certificate.lmis)
      fmt::print("       {}: largest eigenvalue {:.3g} of the assembled {}x{} matrix (its largest entry {:.3g}){}\n", block.name,
                 block.max_eigenvalue, 2 * plant.state_dim(), 2 * plant.state_dim(), block.scale,
                 d.basis.size() ? ", eigen-basis" : "");
    if (d.basis.size()) fmt::print("       eigen-basis: cond(V) = {:.3g}, similarity residual {:.2g}; bound prefactor {:.3g}\n", d.basis_condition,
                                   d.similarity_residual, d.design.bound.prefactor);
  }
  if (!quick) {
    if (!full_design.ok()) {
      fmt::print("the full-order design is not certified: no run\n");
      return 1;
    }
    report_runs(beam, full_plant, full_design);
    for (double target : {5.0, 20.0}) report_slower_design(beam, full_plant, target);
  }
  report_random(std::min(sdp_max_states, 24), 1e8, quick ? 50 : 500);
  report_lure(std::min(sdp_max_states, 24), quick ? 50 : 500);
}
