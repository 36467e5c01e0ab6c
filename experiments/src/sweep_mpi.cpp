#include "hysim/experiments/sweep_mpi.hpp"

#include <fmt/format.h>

#include <cstring>
#include <optional>

#include "hysim/core/errors.hpp"
#include "hysim/experiments/csv_table.hpp"
#include "hysim/experiments/results_file.hpp"
#include "hysim/experiments/seeding.hpp"

namespace hysim::experiments {
namespace {

enum Tag : int { row_tag = 1, failure_tag = 2, skipped_tag = 3 };

// A message: the point's index (8 bytes) then the row as one CSV line, or a failure text.
std::string encode(std::uint64_t index, const std::string& text) {
  std::string out(sizeof index, '\0');
  std::memcpy(out.data(), &index, sizeof index);
  return out + text;
}

void send(std::uint64_t index, const std::string& text, Tag tag, MPI_Comm comm) {
  const std::string message = encode(index, text);
  MPI_Send(message.data(), static_cast<int>(message.size()), MPI_CHAR, 0, tag, comm);
}

// Broadcasts a string from rank 0.
std::string broadcast(std::string text, int rank, MPI_Comm comm) {
  unsigned long long size = text.size();
  MPI_Bcast(&size, 1, MPI_UNSIGNED_LONG_LONG, 0, comm);
  if (rank != 0) text.resize(size);
  MPI_Bcast(text.data(), static_cast<int>(size), MPI_CHAR, 0, comm);
  return text;
}

struct Received {
  std::uint64_t index = 0;
  Tag tag = row_tag;
  std::string text;
};

Received receive(MPI_Comm comm, const MPI_Status& probed) {
  int size = 0;
  MPI_Get_count(&probed, MPI_CHAR, &size);
  std::string buffer(static_cast<std::size_t>(size), '\0');
  MPI_Recv(buffer.data(), size, MPI_CHAR, probed.MPI_SOURCE, probed.MPI_TAG, comm, MPI_STATUS_IGNORE);
  Received r;
  std::memcpy(&r.index, buffer.data(), sizeof r.index);
  r.tag = static_cast<Tag>(probed.MPI_TAG);
  r.text = buffer.substr(sizeof r.index);
  return r;
}

}  // namespace

SweepSummary run_sweep_mpi(const SweepSpec& spec, const SweepOptions& options, MPI_Comm comm) {
  spec.validate();
  options.validate();
  int rank = 0, size = 1;
  MPI_Comm_rank(comm, &rank);
  MPI_Comm_size(comm, &size);
  const double t0 = monotonic_seconds();

  // Rank 0 opens (or resumes) the file; a failure there is every rank's.
  std::optional<ResultsFile> file;
  std::string open_error;
  if (rank == 0) {
    try {
      file.emplace(options.results, spec, options.existing);
    } catch (const std::exception& e) {
      open_error = e.what();
    }
  }
  open_error = broadcast(open_error, rank, comm);
  if (!open_error.empty()) throw ArgumentError(open_error);
  unsigned long long first = rank == 0 ? file->done() : 0;
  MPI_Bcast(&first, 1, MPI_UNSIGNED_LONG_LONG, 0, comm);

  const auto owner = [&](std::size_t i) { return static_cast<int>((i - first) % static_cast<std::size_t>(size)); };
  std::string failure;  // this rank's first failure (rank 0: the lowest-index failure seen)
  std::size_t failed_index = spec.points;

  auto compute = [&](std::size_t i) -> std::optional<ResultRow> {
    try {
      ResultRow row = spec.compute({i, point_seed(spec.seed, i)});
      if (row.size() != spec.columns.size()) {
        throw SweepError(fmt::format("returned {} fields for {} columns", row.size(), spec.columns.size()));
      }
      return row;
    } catch (const std::exception& e) {
      failure = fmt::format("sweep point {} (seed {}) failed on rank {}: {}", i, point_seed(spec.seed, i), rank,
                            e.what());
      return std::nullopt;
    }
  };

  SweepSummary summary;
  summary.points = spec.points;
  summary.resumed = first;
  summary.workers = static_cast<unsigned>(size);

  if (rank != 0) {
    for (std::size_t i = first; i < spec.points; ++i) {
      if (owner(i) != rank) continue;
      if (!failure.empty()) {
        send(i, "", skipped_tag, comm);
        continue;
      }
      if (auto row = compute(i)) {
        send(i, csv_line(*row), row_tag, comm);
      } else {
        send(i, failure, failure_tag, comm);
      }
    }
  } else {
    Progress progress(spec.points, first, options.progress, options.progress_stream);
    OrderedWriter writer(*file, spec, progress);
    std::size_t remote_expected = 0;
    for (std::size_t i = first; i < spec.points; ++i) {
      if (owner(i) != 0) ++remote_expected;
    }
    std::string first_failure;
    auto handle = [&](const Received& r) {
      if (r.tag == row_tag) {
        const CsvTable parsed = parse_csv(r.text, "row from a rank");
        // A row of one empty field is a blank line to the parser.
        writer.submit(r.index, parsed.records.empty() ? ResultRow(1) : parsed.records.front().fields);
      } else if (r.tag == failure_tag && r.index < failed_index) {
        failed_index = r.index;
        first_failure = r.text;
      }
    };
    auto drain = [&](bool block) {
      while (remote_expected > 0) {
        MPI_Status status;
        int ready = 1;
        if (block) {
          MPI_Probe(MPI_ANY_SOURCE, MPI_ANY_TAG, comm, &status);
        } else {
          MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, comm, &ready, &status);
        }
        if (!ready) return;
        handle(receive(comm, status));
        --remote_expected;
      }
    };
    bool local_failed = false;
    for (std::size_t i = first; i < spec.points; ++i) {
      if (owner(i) != 0 || local_failed) continue;
      drain(false);
      if (auto row = compute(i)) {
        writer.submit(i, *row);  // rows past a failed point stay unwritten: the file is a prefix
      } else {
        local_failed = true;
        if (i < failed_index) {
          failed_index = i;
          first_failure = failure;
        }
      }
    }
    drain(true);
    summary.computed = writer.written() - first;
    failure = first_failure;
    progress.finish(false);
  }

  // Every rank returns rank 0's summary, or throws rank 0's verdict.
  failure = broadcast(failure, rank, comm);
  unsigned long long computed = summary.computed;
  MPI_Bcast(&computed, 1, MPI_UNSIGNED_LONG_LONG, 0, comm);
  summary.computed = computed;
  summary.wall_seconds = monotonic_seconds() - t0;
  if (!failure.empty()) throw SweepError(failure);
  return summary;
}

}  // namespace hysim::experiments
