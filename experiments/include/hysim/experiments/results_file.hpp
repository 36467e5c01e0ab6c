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

class Progress {
 public:
  Progress(std::size_t total, std::size_t already_done, ProgressStyle style, std::ostream* stream);
  void advance(std::size_t done);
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

class OrderedWriter {
 public:
  OrderedWriter(ResultsFile& file, const SweepSpec& spec, Progress& progress);
  /// Thread-safe. ArgumentError (naming the point) if the row's width is not spec.columns'.
  void submit(std::size_t index, const ResultRow& row);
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
  explicit SigintGuard(bool install);
  ~SigintGuard();
  SigintGuard(const SigintGuard&) = delete;
  SigintGuard& operator=(const SigintGuard&) = delete;
  static bool interrupted();

 private:
  bool installed_;
};

/// Seconds on a monotonic clock.
double monotonic_seconds();

}  // namespace hysim::experiments
