#pragma once
// Sweeps: many independent points (a design parameter, a seed, ...), each a callable computing one
// result row from its index and its own seed, run on all cores with the rows written to a CSV
// results file in point order.
//
//   SweepSpec spec{.points = 40, .seed = 2008, .columns = {"mu", "settling_s", "error_m"},
//                  .compute = [&](const SweepPoint& p) -> ResultRow {
//                    const double mu = mus[p.index];
//                    const Outcome o = design_and_run(mu, p.seed);      // p.seed: the noise
//                    return {exact_number(mu), exact_number(o.settling), exact_number(o.error)};
//                  }};
//   SweepSummary s = run_sweep(spec, {.results = "pareto.csv", .threads = 0});
//   std::cerr << s.brief_report();
//
// A row depends on its index and seed, and on whatever else compute() reads (the values swept, an
// experiment's horizon, its noise): those are the spec's settings, written with every row and
// compared on resume, so that rows computed with other settings are never taken for this sweep's.
//
//   spec.settings = {{"t_end_s", exact_number(t_end)}, {"noise_std", exact_number(noise)}};
//
// The file: a header "index,seed,<columns>,<settings>", then one line per point, in index order,
// each written with a single write() once the points before it are written. So it is a valid CSV
// holding a prefix of the points at every moment, also after a kill -9 or a power cut (a
// last line without its line end is dropped on resume).
// Guarantees:
//   - identical files for any thread count (and for run_sweep_mpi on any number of ranks):
//     a row depends only on (index, point_seed(seed, index)) and the settings, and rows are
//     written in order;
//   - resume (ExistingResults::resume, the default): an existing file whose header matches and
//     whose rows carry this sweep's indices, seeds and settings is continued from its first
//     missing point; anything else is a LogError naming the line (and the setting that differs);
//   - Ctrl-C (SIGINT, when stop_on_sigint): no new point starts; the points in flight finish and
//     are written; run_sweep returns with interrupted = true. A second Ctrl-C kills at once
//     (the file stays valid);
//   - a point that throws stops the sweep: the rows before it are kept, and run_sweep throws
//     SweepError naming the point.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <iosfwd>
#include <stdexcept>
#include <string>
#include <vector>

namespace hysim::experiments {

/// The fields of one result row, already formatted (exact_number() for doubles).
using ResultRow = std::vector<std::string>;

/// What compute() is given for one point.
struct SweepPoint {
  std::size_t index = 0;   ///< 0 .. spec.points - 1
  std::uint64_t seed = 0;  ///< point_seed(spec.seed, index)
};

/// Something besides (index, seed) that a row depends on: a column of the results file whose value
/// is the same in every row.
struct SweepSetting {
  std::string name;   ///< its column name in the header
  std::string value;  ///< as written (exact_number() for doubles, so that a resume compares exactly)
};

/// A sweep: how many points, its seed, the columns of a row, how to compute one and what else the rows depend on.
struct SweepSpec {
  std::size_t points = 0;   ///< number of points, > 0; indices 0 .. points - 1
  std::uint64_t seed = 0;   ///< the sweep's seed; point i gets point_seed(seed, i)
  std::vector<std::string> columns;  ///< the row's fields; "index" and "seed" come first in the file
  std::function<ResultRow(const SweepPoint&)> compute;  ///< must be safe to call from several threads
  /// Everything else compute() depends on; written after the columns in every row, checked on resume.
  std::vector<SweepSetting> settings = {};
  /// ArgumentError unless there are points, columns and compute, and the names of the columns and
  /// settings are non-empty, unique, and not "index" / "seed".
  void validate() const;
  /// The file's header: index, seed, columns..., settings...
  std::vector<std::string> header() const;
};

/// What a sweep does with a results file that already exists.
enum class ExistingResults {
  resume,     ///< continue a matching partial file (default)
  overwrite,  ///< start afresh
  fail,       ///< an ArgumentError if the file exists
};

/// How a sweep shows its progress (Progress).
enum class ProgressStyle {
  automatic,  ///< a bar when the progress stream is a terminal (stderr: isatty), lines otherwise
  bar,        ///< one line redrawn in place: a bar, points done, elapsed time and an estimate of the time left
  lines,      ///< a line at the start, at each new tenth of the points and at the end (for logs and pipes)
  none,       ///< nothing at all, not even the notice of an interruption
};

/// How run_sweep runs a spec: the results file, threads, what to do with an existing file, progress, Ctrl-C.
struct SweepOptions {
  std::filesystem::path results;           ///< the CSV results file (required)
  unsigned threads = 0;                    ///< 0: std::thread::hardware_concurrency()
  ExistingResults existing = ExistingResults::resume;  ///< what to do with a results file that already exists
  ProgressStyle progress = ProgressStyle::automatic;   ///< how progress is shown on progress_stream
  std::ostream* progress_stream = nullptr; ///< nullptr: std::cerr
  bool stop_on_sigint = true;              ///< install a SIGINT handler for the run's duration
  /// ArgumentError when no results file is given.
  void validate() const;
};

/// What a sweep run did: points in the sweep, resumed and computed, workers, whether it was interrupted, how long.
struct SweepSummary {
  std::size_t points = 0;     ///< in the sweep
  std::size_t resumed = 0;    ///< already in the file at the start
  std::size_t computed = 0;   ///< written by this run
  unsigned workers = 0;       ///< threads (run_sweep) or ranks (run_sweep_mpi)
  bool interrupted = false;   ///< stopped by SIGINT before the last point
  double wall_seconds = 0.0;  ///< wall-clock time of the run [s]
  /// Every point is in the file.
  bool complete() const { return resumed + computed == points; }
  /// One line (newline-terminated): points in the file, resumed, computed, workers, seconds, and whether interrupted.
  std::string brief_report() const;
};

/// A point's compute threw (the message names the point) or returned the wrong number of fields.
class SweepError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Runs the points not yet in options.results on options.threads threads.
SweepSummary run_sweep(const SweepSpec& spec, const SweepOptions& options);

}  // namespace hysim::experiments
