// Cost of Moreau time-stepping per simulated second for a symmetric friction chain, dense versus
// sparse linear algebra (MoreauOptions::linear_algebra), and the fitted exponent p of cost ~ N^p.
//
//   moreau_chain_benchmark [--reps R] [--t-end T]      (Release build; defaults R = 5, T = 4)
//
// The chain: N masses, springs between neighbours and to a wall at each end (K = tridiag(-1, 2,
// -1)), damping 0.05, Coulomb friction with bound 0.1 + 0.05 (i mod 3) on each mass, mass 0
// forced by 1.5 sin 2t; state (q_1..q_N, p_1..p_N), l = N, h = 1e-3, from rest. Each
// configuration runs R times; the table gives the median process CPU time of
// MoreauStepper::advance_to (set-up excluded, nothing recorded), dense and sparse runs alternating
// so that both see the same machine load. Not a Google Benchmark: the fit needs all N at once.
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "bench_support.hpp"
#include "hysim/models/friction_chain.hpp"
#include "hysim/solvers/moreau.hpp"

using namespace hysim;

namespace {

// The symmetric chain of models/friction_chain.hpp (springs between neighbours and to the walls).
LureInclusion symmetric_chain(int N) { return models::friction_chain_model({.N = N}).inclusion; }

const InputSignal forcing = models::friction_chain_model({.N = 1}).input;

struct Timing {
  double cpu_per_simulated_s = 0.0;
  long phase_changes = 0;
  long newton_iterations = 0;
};

// Least-squares slope of log(cost) against log(N).
double fitted_exponent(const std::vector<int>& ns, const std::vector<double>& cost, std::size_t from) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0, k = 0;
  for (std::size_t i = from; i < ns.size(); ++i) {
    const double x = std::log(ns[i]), y = std::log(cost[i]);
    sx += x, sy += y, sxx += x * x, sxy += x * y, k += 1;
  }
  return (k * sxy - sx * sy) / (k * sxx - sx * sx);
}

}  // namespace

int main(int argc, char** argv) {
  int reps = 5;
  double t_end = 4.0;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--reps" && i + 1 < argc) reps = std::stoi(argv[++i]);
    else if (a == "--t-end" && i + 1 < argc) t_end = std::stod(argv[++i]);
    else {
      std::fprintf(stderr, "usage: moreau_chain_benchmark [--reps R] [--t-end T]\n");
      return 2;
    }
  }
  const std::vector<int> ns = {1, 2, 4, 8, 16, 32, 64};
  const MoreauLinearAlgebra paths[2] = {MoreauLinearAlgebra::dense, MoreauLinearAlgebra::sparse};
  std::vector<double> cost[2];
  std::printf("symmetric friction chain, h = 1e-3, t_end = %g s, %d repetitions (median CPU ms per simulated second)\n",
              t_end, reps);
  std::printf("%4s %12s %12s %8s %9s %14s %14s %10s\n", "N", "dense", "sparse", "ratio", "changes", "newton(dense)",
              "newton(sparse)", "max|dx|");
  for (int N : ns) {
    const LureInclusion chain = symmetric_chain(N);
    std::vector<double> samples[2];
    Timing timing[2];
    Vector x_final[2];
    std::unique_ptr<MoreauStepper> steppers[2];
    for (int p = 0; p < 2; ++p) {
      MoreauOptions options;
      options.h = 1e-3;
      options.linear_algebra = paths[p];
      steppers[p] = std::make_unique<MoreauStepper>(chain, options);
    }
    for (int r = 0; r < reps; ++r)
      for (int p = 0; p < 2; ++p) {
        MoreauState state = make_moreau_state(chain, Vector::Zero(2 * N), 0.0, forcing);
        NullSink sink;
        const double start = bench::cpu_seconds();
        const MoreauSummary summary = steppers[p]->advance_to(t_end, state, sink);
        samples[p].push_back((bench::cpu_seconds() - start) / t_end);
        if (!summary.ok()) {
          std::fprintf(stderr, "N = %d: %s\n", N, summary.brief_report().c_str());
          return 1;
        }
        timing[p].phase_changes = summary.jumps;
        timing[p].newton_iterations = summary.newton_iterations;
        x_final[p] = state.x;
      }
    for (int p = 0; p < 2; ++p) cost[p].push_back(bench::median(samples[p]));
    const double dense = cost[0].back(), sparse = cost[1].back();
    std::printf("%4d %12.3f %12.3f %8.2f %9ld %14ld %14ld %10.2e\n", N, 1e3 * dense, 1e3 * sparse, dense / sparse,
                timing[1].phase_changes, timing[0].newton_iterations, timing[1].newton_iterations,
                (x_final[0] - x_final[1]).lpNorm<Eigen::Infinity>());
  }
  for (int p = 0; p < 2; ++p)
    std::printf("%s: fitted exponent of cost vs N: %.2f over N = 1..64, %.2f over N = 8..64, %.2f over N = 16..64\n",
                p == 0 ? "dense " : "sparse", fitted_exponent(ns, cost[p], 0), fitted_exponent(ns, cost[p], 3),
                fitted_exponent(ns, cost[p], 4));
  return 0;
}
