// A sweep as a user writes one, and the program the resume and MPI tests run (and kill):
// point i measures a sine of frequency 1 + i / 4 Hz with a noisy, quantised 1 kHz sensor, derives
// its velocity (central difference + 20 Hz zero-phase Butterworth) and reports the RMS error
// against the exact derivative. The noise is seeded per point.
//
//   hysim_sweep_demo --out sweep.csv [--points 24] [--seed 1] [--threads 0] [--delay-ms 0]
//                    [--overwrite] [--progress auto|bar|lines|none] [--mpi]
// Exit codes: 0 complete, 3 interrupted (Ctrl-C), 1 error, 2 bad arguments.
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <numbers>
#include <string>
#include <thread>

#include "hysim/experiments/csv_table.hpp"
#include "hysim/experiments/differentiation.hpp"
#include "hysim/experiments/sensors.hpp"
#include "hysim/experiments/sweep.hpp"
#ifdef HYSIM_WITH_MPI
#include "hysim/experiments/sweep_mpi.hpp"
#endif

using namespace hysim;
using namespace hysim::experiments;

namespace {

ResultRow velocity_error(const SweepPoint& p, int delay_ms) {
  const double f = 1.0 + 0.25 * static_cast<double>(p.index);
  const double w = 2.0 * std::numbers::pi * f;
  const Eigen::Index n = 4001;  // 2 s at 0.5 ms: the dense "plant" signal
  Signal truth{Vector::LinSpaced(n, 0.0, 2.0), Matrix(1, n)};
  for (Eigen::Index k = 0; k < n; ++k) truth.values(0, k) = std::sin(w * truth.time[k]);
  const Signal y = measure(truth, {.rate_hz = 1000.0, .noise_std = Vector::Constant(1, 1e-4),
                                   .resolution = Vector::Constant(1, 1e-3)}, p.seed);
  const Signal v = velocity_from_positions(y, 20.0);
  double sum = 0.0;
  for (Eigen::Index k = 0; k < v.samples(); ++k) {
    const double e = v.values(0, k) - w * std::cos(w * v.time[k]);
    sum += e * e;
  }
  if (delay_ms > 0) std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms));
  return {exact_number(f), exact_number(std::sqrt(sum / static_cast<double>(v.samples())))};
}

}  // namespace

int main(int argc, char** argv) {
  SweepSpec spec{.points = 24, .seed = 1, .columns = {"frequency_hz", "velocity_rms_error"}, .compute = {}};
  SweepOptions options;
  int delay_ms = 0;
  bool mpi = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::cerr << "hysim_sweep_demo: " << a << " needs a value\n";
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--out") options.results = value();
    else if (a == "--points") spec.points = std::stoul(value());
    else if (a == "--seed") spec.seed = std::stoull(value());
    else if (a == "--threads") options.threads = static_cast<unsigned>(std::stoul(value()));
    else if (a == "--delay-ms") delay_ms = std::stoi(value());
    else if (a == "--overwrite") options.existing = ExistingResults::overwrite;
    else if (a == "--mpi") mpi = true;
    else if (a == "--progress") {
      const std::string p = value();
      options.progress = p == "bar" ? ProgressStyle::bar : p == "lines" ? ProgressStyle::lines
                         : p == "none" ? ProgressStyle::none : ProgressStyle::automatic;
    } else {
      std::cerr << "hysim_sweep_demo: unknown argument " << a << "\n";
      return 2;
    }
  }
  spec.compute = [delay_ms](const SweepPoint& p) { return velocity_error(p, delay_ms); };
  try {
    SweepSummary summary;
    if (mpi) {
#ifdef HYSIM_WITH_MPI
      MPI_Init(&argc, &argv);
      int rank = 0;
      MPI_Comm_rank(MPI_COMM_WORLD, &rank);
      if (rank != 0) options.progress = ProgressStyle::none;
      summary = run_sweep_mpi(spec, options, MPI_COMM_WORLD);
      MPI_Finalize();
      if (rank != 0) return 0;
#else
      std::cerr << "hysim_sweep_demo: built without MPI\n";
      return 2;
#endif
    } else {
      summary = run_sweep(spec, options);
    }
    std::cerr << summary.brief_report();
    return summary.interrupted ? 3 : 0;
  } catch (const std::exception& e) {
    std::cerr << "hysim_sweep_demo: " << e.what() << "\n";
    return 1;
  }
}
