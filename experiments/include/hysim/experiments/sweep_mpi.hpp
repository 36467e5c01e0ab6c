#pragma once
// The sweep of sweep.hpp over MPI ranks (hysim::experiments_mpi): the same file, byte for byte,
// as run_sweep's on any thread count, with the same resume. The caller initialises MPI.
//
//   MPI_Init(&argc, &argv);
//   SweepSummary s = run_sweep_mpi(spec, {.results = "pareto.csv"}, MPI_COMM_WORLD);
//   MPI_Finalize();
//
// Rank 0 owns the results file: it resumes it, broadcasts the first missing point, and writes
// every row in index order. Point i (from that one on) is computed by rank (i - first) mod size,
// one point at a time per rank (run one rank per core); the other ranks send their rows to rank 0
// as they finish. options.threads is ignored. A point that throws on any rank stops that rank's
// remaining points; every rank then throws the same SweepError, after rank 0 has written the
// rows before the failed point. On every rank the summary is rank 0's.
// SIGINT: under mpirun, Ctrl-C ends the job; the file holds the points written so far and is
// resumed like a threaded run's.
#include <mpi.h>

#include "hysim/experiments/sweep.hpp"

namespace hysim::experiments {

/// run_sweep over the ranks of `comm`, as described above; every rank of `comm` calls it with the same spec and options.
SweepSummary run_sweep_mpi(const SweepSpec& spec, const SweepOptions& options, MPI_Comm comm);

}  // namespace hysim::experiments
