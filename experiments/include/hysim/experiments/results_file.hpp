#pragma once
// The pieces run_sweep and run_sweep_mpi share: the results file (created, or checked and
// resumed), a writer that puts rows arriving in any order into the file in index order, the
// progress display, and the SIGINT flag. Not needed to run a sweep, only to write another runner.
//
//   ResultsFile file(options.results, spec, options.existing);   // file.done() points are there
//   Progress progress(spec.points, file.done(), options);
//   OrderedWriter writer(file, spec, progress);
//   writer.submit(i, row);                                        // any thread, any order
#include <map>
#include <memory>
#include <mutex>
#include <ostream>

#include "hysim/experiments/sweep.hpp"

namespace hysim::experiments {

/// A sweep's CSV results file, held open for appending rows in index order.
class ResultsFile {
 public:
  /// Creates the file with its header, or checks an existing one (see ExistingResults); a file
  /// ending in a line without its line end (a write cut off) is rewritten without it.
  ResultsFile(const std::filesystem::path& path, const SweepSpec& spec, ExistingResults existing);
  ~ResultsFile();
  ResultsFile(const ResultsFile&) = delete;
  ResultsFile& operator=(const ResultsFile&) = delete;

  /// Points 0 .. done()-1 are in the file.
  std::size_t done() const { return done_; }
  /// Appends point done()'s row with one write(); ArgumentError for any other index.
  void append(std::size_t index, const std::string& line);

 private:
  std::filesystem::path path_;
  int fd_ = -1;
  std::size_t done_ = 0;
};

/// The progress display of a sweep: a redrawn bar with the time left, or a line per tenth of the points.
class Progress {
 public:
  /// Shows the start: `total` points, `already_done` of them resumed. automatic becomes a bar when `stream` is std::cerr
  /// (or nullptr, which means std::cerr) and stderr is a terminal, lines otherwise.
  Progress(std::size_t total, std::size_t already_done, ProgressStyle style, std::ostream* stream);
  /// `done` points are now in the file (a count, not an increment): redraws the bar, or prints a line at a new tenth.
  void advance(std::size_t done);
  /// Ends the display; `interrupted` adds that the points done are kept and a rerun resumes.
  void finish(bool interrupted);

 private:
  void draw(std::size_t done);
  std::size_t total_;
  std::size_t start_done_;
  std::size_t last_decile_ = 0;
  ProgressStyle style_;
  std::ostream& out_;
  double t0_;
};

/// Takes rows in any order from any thread and appends each to the file once every row before it is there.
class OrderedWriter {
 public:
  /// Writes into `file`, formats rows by `spec` and advances `progress`; all three must outlive the writer.
  OrderedWriter(ResultsFile& file, const SweepSpec& spec, Progress& progress);
  /// Thread-safe. SweepError (naming the point) if the row's width is not spec.columns'.
  void submit(std::size_t index, const ResultRow& row);
  /// Points in the file so far (file.done()); rows waiting for an earlier one are not counted.
  std::size_t written() const;

 private:
  ResultsFile& file_;
  const SweepSpec& spec_;
  Progress& progress_;
  mutable std::mutex mutex_;
  std::map<std::size_t, std::string> pending_;
};

/// The line point `index` gets in the file (its index, seed and fields).
std::string result_line(const SweepSpec& spec, std::size_t index, const ResultRow& row);

/// While alive, SIGINT sets interrupted() (the previous handler is restored afterwards, and a
/// second SIGINT gets the default action). Inactive when `install` is false.
class SigintGuard {
 public:
  /// With `install`, clears the flag and installs the handler (one-shot: the next SIGINT gets the default action).
  explicit SigintGuard(bool install);
  ~SigintGuard();
  SigintGuard(const SigintGuard&) = delete;
  SigintGuard& operator=(const SigintGuard&) = delete;
  /// True once SIGINT arrived since the last guard was installed (process-wide, safe from any thread).
  static bool interrupted();

 private:
  bool installed_;
};

/// Seconds on a monotonic clock.
double monotonic_seconds();

}  // namespace hysim::experiments
