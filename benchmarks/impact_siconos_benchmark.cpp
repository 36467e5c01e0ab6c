// Cost per step of hysim's Moreau–Jean stepper against Siconos' MoreauJeanOSI on the same models
// in the same run, and of its complementarity time-stepping against Siconos' EulerMoreauOSI on the
// diode bridge (optional target: -DHYSIM_BENCHMARK_SICONOS=ON, needs libsiconos-kernel-dev;
// scripts/impact_siconos.sh builds and runs it pinned to one core).
//
//   impact_siconos_benchmark [--reps R] [--ball-steps S] [--cradle-steps S] [--balls N,N,...]
//
// Models (the catalogue's, hysim::models): the bouncing ball (m = 1, g = 9.81, h0 = 1, e = 0.9,
// h = 1e-3, 10000 steps = 10 s) and Newton's cradle of N = 8, 16, 32, 64 balls (gap 1e-3, e = 1,
// v0 = 1, h = 1e-5, 10000 steps = 0.1 s: the pulse crosses the 64 balls in 63 ms).
// Both sides run the same scheme: theta = 1/2, activation g + gamma h U <= 0 with gamma = 1/2,
// Newton's law e U_k on every active contact (hysim's MoreauJeanLaw::newton, Siconos'
// NewtonImpactNSL), the LCP of the active contacts. Siconos gets the system as hysim holds it
// (one LagrangianLinearTIDS of N dofs, a LagrangianLinearTIR with H = w_i^T, 1 x N, per contact)
// and, for the cradle, as a Siconos user writes it (one system per ball, H = [-1 1] linking the
// two neighbours): the ratio is given against both.
//
// Timing: process CPU time of the step loop alone (set-up and Siconos' initialize() excluded),
// hysim: MoreauJeanStepper::step(), Siconos: TimeStepping::computeOneStep(); nextStep(). Each
// repetition runs every variant of a model once from a fresh state, the order rotating from one
// repetition to the next; the line gives the medians.
//
// Same computation: the final positions and velocities of every Siconos variant against hysim's
// (max abs difference), the program exiting 1 if one is out of tolerance:
// - the ball: the timed runs, to 1e-12;
// - the cradle at gap 1e-3 (the timed runs): the activation test g + h U / 2 <= 0 meets exact ties
//   there (gap / (h v0) = 100 is an integer and each impact moves the struck ball h / 2, so the
//   predicted gap of every later contact is 0 up to rounding, decided by the last bits of q, which
//   hysim and Siconos sum in different orders). A tie decided the other way delays the pulse by one
//   step, h v0 = 1e-5 m downstream; the final velocities (the pulse has crossed) agree to 1e-12,
//   the positions to (N - 1) h v0, and the line gives both differences;
// - the cradle at gap 1e-3 + h / 4 (no ties: the predicted gaps stay h / 4 away from 0), run once
//   more untimed by every variant: to 1e-12, positions and velocities ("tie-free" column).
#include <sched.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <exception>
#include <sstream>
#include <string>
#include <vector>

#include "hysim/models/complementarity_model.hpp"
#include "hysim/models/mechanical_model.hpp"
#include "hysim/solvers/complementarity_stepping.hpp"
#include "hysim/solvers/moreau_jean.hpp"
#include "bench_support.hpp"
#include "siconos_twin.hpp"

using namespace hysim;

namespace {


std::string affinity() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof(set), &set) != 0) return "unknown";
  std::string cores;
  for (int i = 0; i < CPU_SETSIZE; ++i)
    if (CPU_ISSET(i, &set)) {
      if (!cores.empty()) cores += ',';
      cores += std::to_string(i);
    }
  return cores;
}

siconos_twin::Model to_siconos(const models::MechanicalModel& model) {
  const LinearMechanicalSystem& s = model.system;
  const int n = s.dofs(), c = s.contacts();
  auto row_major = [n](const Matrix& a) {
    std::vector<double> out;
    if (a.size() == 0) return out;
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) out.push_back(a(i, j));
    return out;
  };
  auto vec = [](const Vector& x) { return std::vector<double>(x.data(), x.data() + x.size()); };
  siconos_twin::Model m;
  m.n = n;
  m.c = c;
  m.M = row_major(s.M);
  m.C = row_major(s.C);
  m.K = row_major(s.K);
  m.f0 = vec(s.f0);
  m.W.assign(s.W.data(), s.W.data() + s.W.size());  // column-major: column i at i n
  m.g0 = vec(s.g0);
  m.restitution = vec(s.restitution);
  m.q0 = vec(model.q0);
  m.v0 = vec(model.v0);
  return m;
}

struct Outcome {
  double ns_per_step = 0.0;
  Vector q, v;
  double t = 0.0;
  long contact_steps = 0;  // hysim: steps with a contact active
};

constexpr double theta = 0.5, gamma_ = 0.5;

Outcome run_hysim(const models::MechanicalModel& model, double h, long steps) {
  MoreauJeanOptions options;
  options.h = h;
  options.theta = theta;
  options.gamma = gamma_;
  options.law = MoreauJeanLaw::newton;
  options.t_end = static_cast<double>(steps) * h;
  MoreauJeanStepper stepper(model.system, options);
  MoreauJeanState state = make_moreau_jean_state(model.system, model.q0, model.v0);
  Outcome out;
  const double start = bench::cpu_seconds();
  for (long k = 0; k < steps; ++k) {
    const MoreauJeanStepReport r = stepper.step(state);
    if (!r.ok) throw std::runtime_error("hysim: " + stepper.last_failure());
    out.contact_steps += r.active > 0;
  }
  out.ns_per_step = 1e9 * (bench::cpu_seconds() - start) / static_cast<double>(steps);
  out.q = state.q;
  out.v = state.v;
  out.t = state.t;
  return out;
}

Outcome run_siconos(const siconos_twin::Model& model, double h, long steps, siconos_twin::Formulation formulation) {
  siconos_twin::Options options;
  options.h = h;
  options.theta = theta;
  options.gamma = gamma_;
  options.t_end = static_cast<double>(steps + 10) * h;  // a horizon past the last step
  options.formulation = formulation;
  siconos_twin::Run run(model, options);
  const double start = bench::cpu_seconds();
  for (long k = 0; k < steps; ++k) run.step();
  Outcome out;
  out.ns_per_step = 1e9 * (bench::cpu_seconds() - start) / static_cast<double>(steps);
  const std::vector<double> q = run.q(), v = run.v();
  out.q = Eigen::Map<const Vector>(q.data(), static_cast<Eigen::Index>(q.size()));
  out.v = Eigen::Map<const Vector>(v.data(), static_cast<Eigen::Index>(v.size()));
  out.t = run.time();
  return out;
}

double max_difference(const Vector& a, const Vector& b) {
  if (a.size() != b.size()) return INFINITY;
  return (a - b).lpNorm<Eigen::Infinity>();
}

models::MechanicalModel cradle(int balls, double gap) {
  return models::newton_cradle({.balls = balls, .mass = 1.0, .gap = gap, .restitution = 1.0, .v0 = 1.0});
}

// The diode bridge both ways: hysim's ComplementarityStepper::step() and Siconos' EulerMoreauOSI
// step, the same scheme (theta on A, the multipliers at the step end).
siconos_twin::CircuitModel to_siconos(const models::ComplementarityModel& model) {
  const LinearComplementaritySystem& s = model.system;
  auto row_major = [](const Matrix& a) {
    std::vector<double> out;
    for (Eigen::Index i = 0; i < a.rows(); ++i)
      for (Eigen::Index j = 0; j < a.cols(); ++j) out.push_back(a(i, j));
    return out;
  };
  siconos_twin::CircuitModel m;
  m.n = s.state_dim();
  m.k = s.pair_count();
  m.A = row_major(s.A);
  m.B = row_major(s.B);
  m.C = row_major(s.C);
  m.D = row_major(s.D);
  if (s.f0.size()) m.f0.assign(s.f0.data(), s.f0.data() + s.f0.size());
  m.x0.assign(model.x0.data(), model.x0.data() + model.x0.size());
  return m;
}

Outcome run_hysim(const models::ComplementarityModel& model, double h, long steps) {
  ComplementarityStepOptions options;
  options.h = h;
  options.theta = theta;
  options.t_end = static_cast<double>(steps) * h;
  ComplementarityStepper stepper(model.system, options);
  ComplementarityState state = make_complementarity_state(model.system, model.x0);
  Outcome out;
  const double start = bench::cpu_seconds();
  for (long k = 0; k < steps; ++k) {
    const ComplementarityStepReport r = stepper.step(state);
    if (!r.ok) throw std::runtime_error("hysim: " + stepper.last_failure());
    out.contact_steps += r.switches > 0;
  }
  out.ns_per_step = 1e9 * (bench::cpu_seconds() - start) / static_cast<double>(steps);
  out.q = state.x;
  out.v = state.lambda;
  out.t = state.t;
  return out;
}

Outcome run_siconos(const siconos_twin::CircuitModel& model, double h, long steps) {
  siconos_twin::CircuitRun run(model, h, theta, static_cast<double>(steps + 10) * h);
  const double start = bench::cpu_seconds();
  for (long k = 0; k < steps; ++k) run.step();
  Outcome out;
  out.ns_per_step = 1e9 * (bench::cpu_seconds() - start) / static_cast<double>(steps);
  const std::vector<double> x = run.x(), l = run.lambda();
  out.q = Eigen::Map<const Vector>(x.data(), static_cast<Eigen::Index>(x.size()));
  out.v = Eigen::Map<const Vector>(l.data(), static_cast<Eigen::Index>(l.size()));
  out.t = run.time();
  return out;
}

// Least-squares slope of log(y) against log(x).
double fitted_exponent(const std::vector<double>& x, const std::vector<double>& y) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0, k = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double lx = std::log(x[i]), ly = std::log(y[i]);
    sx += lx, sy += ly, sxx += lx * lx, sxy += lx * ly, k += 1;
  }
  return (k * sxy - sx * sy) / (k * sxx - sx * sx);
}

}  // namespace

int main(int argc, char** argv) {
  int reps = 5;
  long ball_steps = 10000, cradle_steps = 10000, circuit_steps = 10000;
  std::vector<int> balls = {8, 16, 32, 64};
  try {
    for (int i = 1; i < argc; ++i) {
      const std::string a = argv[i];
      if (a == "--reps" && i + 1 < argc) reps = std::stoi(argv[++i]);
      else if (a == "--ball-steps" && i + 1 < argc) ball_steps = std::stol(argv[++i]);
      else if (a == "--cradle-steps" && i + 1 < argc) cradle_steps = std::stol(argv[++i]);
      else if (a == "--circuit-steps" && i + 1 < argc) circuit_steps = std::stol(argv[++i]);
      else if (a == "--balls" && i + 1 < argc) {
        balls.clear();
        std::stringstream list(argv[++i]);
        for (std::string item; std::getline(list, item, ',');) balls.push_back(std::stoi(item));
      } else throw std::invalid_argument(a);
    }
    if (reps < 1 || ball_steps < 1 || cradle_steps < 1 || circuit_steps < 1 || balls.empty()) throw std::invalid_argument("non-positive count");
    for (int n : balls)
      if (n < 2) throw std::invalid_argument("a cradle needs 2 balls or more");
  } catch (const std::exception&) {
    std::fprintf(stderr, "usage: impact_siconos_benchmark [--reps R] [--ball-steps S] [--cradle-steps S] [--balls N,N,...] [--circuit-steps S]\n");
    return 2;
  }

  std::printf("hysim Moreau-Jean vs Siconos MoreauJeanOSI + LCP (Lemke): theta = %g, gamma = %g, Newton's law on every active contact;\n"
              "median process CPU ns/step over %d interleaved repetitions; cores allowed: %s\n",
              theta, gamma_, reps, affinity().c_str());
  std::printf("%-10s %6s %7s %6s | %8s %8s %6s | %8s %6s | %8s %8s %9s\n", "model", "steps", "h", "active", "hysim", "siconos", "ratio",
              "sic/ball", "ratio", "max|dq|", "max|dv|", "tie-free");
  bool same = true;
  std::vector<double> ns_x, hysim_ns;
  struct Case {
    std::string name;
    models::MechanicalModel model;
    double h;
    long steps;
    bool is_cradle;
  };
  std::vector<Case> cases;
  cases.push_back({"ball", models::ball_on_floor({.gravity = 9.81, .restitution = 0.9, .h0 = 1.0}), 1e-3, ball_steps, false});
  for (int n : balls) cases.push_back({"cradle " + std::to_string(n), cradle(n, 1e-3), 1e-5, cradle_steps, true});
  try {
    for (const Case& cs : cases) {
      const siconos_twin::Model sm = to_siconos(cs.model);
      const int variants = cs.is_cradle ? 3 : 2;
      auto run = [&](int which, const models::MechanicalModel& model, const siconos_twin::Model& sicmodel) {
        return which == 0   ? run_hysim(model, cs.h, cs.steps)
               : which == 1 ? run_siconos(sicmodel, cs.h, cs.steps, siconos_twin::Formulation::one_system)
                            : run_siconos(sicmodel, cs.h, cs.steps, siconos_twin::Formulation::system_per_dof);
      };
      std::vector<double> samples[3];
      Outcome last[3];
      for (int r = 0; r < reps; ++r)
        for (int k = 0; k < variants; ++k) {
          const int which = (k + r) % variants;  // the order rotates
          Outcome o = run(which, cs.model, sm);
          samples[which].push_back(o.ns_per_step);
          last[which] = std::move(o);
        }
      double dq = 0.0, dv = 0.0, tie_free = 0.0;
      for (int k = 1; k < variants; ++k) {
        dq = std::max(dq, max_difference(last[0].q, last[k].q));
        dv = std::max(dv, max_difference(last[0].v, last[k].v));
      }
      bool ok = dv <= 1e-12;
      if (cs.is_cradle) {
        const int n = cs.model.system.dofs();
        ok = ok && dq <= (n - 1) * cs.h * 1.0 * (1.0 + 1e-9);
        const models::MechanicalModel shifted = cradle(n, 1e-3 + cs.h / 4.0);
        const siconos_twin::Model shifted_sm = to_siconos(shifted);
        const Outcome reference = run(0, shifted, shifted_sm);
        for (int k = 1; k < variants; ++k) {
          const Outcome o = run(k, shifted, shifted_sm);
          tie_free = std::max({tie_free, max_difference(reference.q, o.q), max_difference(reference.v, o.v)});
        }
        ok = ok && tie_free <= 1e-12;
      } else {
        ok = ok && dq <= 1e-12;
      }
      same = same && ok;
      const double hy = bench::median(samples[0]), si = bench::median(samples[1]);
      char per_ball[40] = "       -      -";
      if (cs.is_cradle) std::snprintf(per_ball, sizeof per_ball, "%8.0f %6.1f", bench::median(samples[2]), bench::median(samples[2]) / hy);
      char tie_free_text[24] = "        -";
      if (cs.is_cradle) std::snprintf(tie_free_text, sizeof tie_free_text, "%9.1e", tie_free);
      std::printf("%-10s %6ld %7.0e %6ld | %8.1f %8.0f %6.1f | %s | %8.1e %8.1e %s %s\n", cs.name.c_str(), cs.steps, cs.h,
                  last[0].contact_steps, hy, si, si / hy, per_ball, dq, dv, tie_free_text, ok ? "ok" : "DIFFERENT");
      std::fflush(stdout);
      if (cs.is_cradle) {
        ns_x.push_back(static_cast<double>(cs.model.system.dofs()));
        hysim_ns.push_back(hy);
      }
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "impact_siconos_benchmark: %s\n", e.what());
    return 1;
  }
  if (ns_x.size() >= 2) {
    std::printf("hysim cradle ns/step per ball:");
    for (std::size_t i = 0; i < ns_x.size(); ++i) std::printf(" N=%g %.1f", ns_x[i], hysim_ns[i] / ns_x[i]);
    std::printf("; fitted exponent of ns/step ~ N^p: p = %.2f\n", fitted_exponent(ns_x, hysim_ns));
  }
  // The diode bridge: hysim's complementarity time-stepping against Siconos' EulerMoreauOSI.
  try {
    const models::ComplementarityModel bridge = models::diode_bridge();
    const siconos_twin::CircuitModel sb = to_siconos(bridge);
    std::vector<double> hy_ns, si_ns;
    Outcome hy, si;
    for (int r = 0; r < reps; ++r) {
      if (r % 2 == 0) {
        hy = run_hysim(bridge, bridge.h, circuit_steps);
        si = run_siconos(sb, bridge.h, circuit_steps);
      } else {
        si = run_siconos(sb, bridge.h, circuit_steps);
        hy = run_hysim(bridge, bridge.h, circuit_steps);
      }
      hy_ns.push_back(hy.ns_per_step);
      si_ns.push_back(si.ns_per_step);
    }
    // The states agree to rounding (relative to the initial 10 V); the multipliers are not unique
    // where v = 0 (every diode at zero current and voltage), so only x is compared.
    const double dx = max_difference(hy.q, si.q) / std::max(1.0, bridge.x0.cwiseAbs().maxCoeff());
    const bool ok = dx <= 1e-9;
    same = same && ok;
    std::printf("diode bridge (EulerMoreauOSI, theta = %g, %ld steps of h = %.3g, %ld steps with a switch): hysim %.1f ns/step, Siconos "
                "%.0f ns/step, ratio %.1f; max |dx| / |x0| = %.1e %s\n",
                theta, circuit_steps, bridge.h, hy.contact_steps, bench::median(hy_ns), bench::median(si_ns),
                bench::median(si_ns) / bench::median(hy_ns), dx, ok ? "ok" : "DIFFERENT");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "impact_siconos_benchmark: the diode bridge: %s\n", e.what());
    return 1;
  }
  std::printf("columns: active = hysim steps with a contact active; ratio = siconos / hysim (ns/step); sic/ball = Siconos with one\n"
              "system per ball; max|dq|, max|dv| = largest final difference between hysim and every Siconos variant (cradle: ties\n"
              "in the activation test at gap 1e-3, tolerance (N - 1) h v0 on q); tie-free = the same at gap 1e-3 + h/4 (tolerance 1e-12)\n");
  std::printf("same computation: %s\n", same ? "yes" : "NO");
  return same ? 0 : 1;
}
