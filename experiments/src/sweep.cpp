#include "hysim/experiments/sweep.hpp"

#include <fmt/format.h>

#include <atomic>
#include <exception>
#include <thread>

#include "hysim/core/errors.hpp"
#include "hysim/experiments/results_file.hpp"
#include "hysim/experiments/seeding.hpp"

namespace hysim::experiments {

void SweepSpec::validate() const {
  if (points == 0) throw ArgumentError("sweep: no points");
  if (!compute) throw ArgumentError("sweep: no compute callable");
  if (columns.empty()) throw ArgumentError("sweep: no result columns");
  // Columns and settings share the header, so their names must be unique together.
  std::vector<std::string> names;
  for (const std::string& c : columns) names.push_back(c);
  for (const SweepSetting& s : settings) names.push_back(s.name);
  for (std::size_t i = 0; i < names.size(); ++i) {
    const bool is_column = i < columns.size();
    const std::size_t number = is_column ? i : i - columns.size();
    if (names[i].empty() || names[i] == "index" || names[i] == "seed") {
      throw ArgumentError(fmt::format("sweep: {} {} is named '{}' (empty, 'index' and 'seed' are taken)",
                                      is_column ? "column" : "setting", number, names[i]));
    }
    for (std::size_t j = 0; j < i; ++j) {
      if (names[j] == names[i]) {
        throw ArgumentError(fmt::format("sweep: '{}' appears twice among the columns and settings", names[i]));
      }
    }
  }
}

std::vector<std::string> SweepSpec::header() const {
  std::vector<std::string> out{"index", "seed"};
  out.insert(out.end(), columns.begin(), columns.end());
  for (const SweepSetting& s : settings) out.push_back(s.name);
  return out;
}

void SweepOptions::validate() const {
  if (results.empty()) throw ArgumentError("sweep: no results file given");
}

std::string SweepSummary::brief_report() const {
  return fmt::format("sweep: {}/{} points in the file ({} resumed, {} computed) on {} worker{} in {:.2f} s{}\n",
                     resumed + computed, points, resumed, computed, workers, workers == 1 ? "" : "s", wall_seconds,
                     interrupted ? ", interrupted" : "");
}

SweepSummary run_sweep(const SweepSpec& spec, const SweepOptions& options) {
  spec.validate();
  options.validate();
  const double t0 = monotonic_seconds();
  ResultsFile file(options.results, spec, options.existing);
  SweepSummary summary;
  summary.points = spec.points;
  summary.resumed = file.done();
  unsigned threads = options.threads ? options.threads : std::max(1u, std::thread::hardware_concurrency());
  threads = static_cast<unsigned>(std::min<std::size_t>(threads, std::max<std::size_t>(1, spec.points - file.done())));
  summary.workers = threads;

  Progress progress(spec.points, file.done(), options.progress, options.progress_stream);
  OrderedWriter writer(file, spec, progress);
  const SigintGuard sigint(options.stop_on_sigint);
  std::atomic<std::size_t> next{file.done()};
  std::atomic<bool> failed{false};
  std::exception_ptr failure;
  std::mutex failure_mutex;

  auto work = [&] {
    while (!failed.load() && !SigintGuard::interrupted()) {
      const std::size_t i = next.fetch_add(1);
      if (i >= spec.points) return;
      try {
        ResultRow row = spec.compute({i, point_seed(spec.seed, i)});
        writer.submit(i, row);
      } catch (const SweepError&) {
        const std::lock_guard lock(failure_mutex);
        if (!failure) failure = std::current_exception();
        failed.store(true);
      } catch (const std::exception& e) {
        const std::lock_guard lock(failure_mutex);
        if (!failure) {
          failure = std::make_exception_ptr(
              SweepError(fmt::format("sweep point {} (seed {}) failed: {}", i, point_seed(spec.seed, i), e.what())));
        }
        failed.store(true);
      }
    }
  };
  std::vector<std::thread> pool;
  for (unsigned k = 1; k < threads; ++k) pool.emplace_back(work);
  work();
  for (std::thread& t : pool) t.join();

  summary.computed = writer.written() - summary.resumed;
  summary.interrupted = SigintGuard::interrupted() && !summary.complete();
  summary.wall_seconds = monotonic_seconds() - t0;
  progress.finish(summary.interrupted);
  if (failure) std::rethrow_exception(failure);
  return summary;
}

}  // namespace hysim::experiments
