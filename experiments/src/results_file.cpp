#include "hysim/experiments/results_file.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>

#include "hysim/core/errors.hpp"
#include "hysim/experiments/csv_table.hpp"
#include "hysim/experiments/output_file.hpp"
#include "hysim/experiments/seeding.hpp"

namespace hysim::experiments {
namespace {

void write_all(int fd, const std::string& text, const std::filesystem::path& path) {
  std::size_t written = 0;
  while (written < text.size()) {
    const ssize_t n = ::write(fd, text.data() + written, text.size() - written);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw ArgumentError(fmt::format("{}: write failed: {}", path.string(), std::strerror(errno)));
    }
    written += static_cast<std::size_t>(n);
  }
}

int open_for_append(const std::filesystem::path& path, bool truncate) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC | (truncate ? O_TRUNC : 0), 0644);
  if (fd < 0) {
    throw ArgumentError(fmt::format("{}: cannot open the results file: {}", path.string(), std::strerror(errno)));
  }
  return fd;
}

// Checks an existing file against the sweep; returns the number of complete points in it.
std::size_t check_existing(const std::filesystem::path& path, const SweepSpec& spec, bool& rewrite) {
  const CsvTable table = read_csv_table(path, CutOffEnd::drop);
  const std::string source = path.string();
  if (table.records.empty()) {
    rewrite = true;  // an empty file (or a cut-off header): created, nothing written yet
    return 0;
  }
  rewrite = table.cut_off_line != 0;  // a cut-off write: that point is computed again
  const std::vector<std::string> header = spec.header();
  if (table.records.front().fields != header) {
    throw LogError(fmt::format("{}: line {}: the header ({}) is not this sweep's ({}); not resuming another "
                               "sweep's results",
                               source, table.records.front().line, fmt::join(table.records.front().fields, ","),
                               fmt::join(header, ",")),
                   table.records.front().line);
  }
  const std::size_t rows = table.records.size() - 1;
  if (rows > spec.points) {
    throw LogError(fmt::format("{}: holds {} points, this sweep has {}", source, rows, spec.points),
                   table.records.back().line);
  }
  for (std::size_t i = 0; i < rows; ++i) {
    const CsvRecord& r = table.records[i + 1];
    if (r.fields.size() != header.size()) {
      throw LogError(fmt::format("{}: line {} has {} fields, the header has {}", source, r.line, r.fields.size(),
                                 header.size()),
                     r.line);
    }
    const std::string index = std::to_string(i);
    const std::string seed = std::to_string(point_seed(spec.seed, i));
    if (r.fields[0] != index || r.fields[1] != seed) {
      throw LogError(fmt::format("{}: line {}: point {} with seed {}, expected point {} with seed {} (another "
                                 "sweep seed, or rows out of order)",
                                 source, r.line, r.fields[0], r.fields[1], index, seed),
                     r.line);
    }
    // The header matched, so the settings' names are in place; a row computed with other values
    // (another range, horizon, noise ...) is another sweep's result, however alike it looks.
    const std::size_t first_setting = 2 + spec.columns.size();
    for (std::size_t k = 0; k < spec.settings.size(); ++k) {
      const SweepSetting& setting = spec.settings[k];
      const std::string& found = r.fields[first_setting + k];
      if (found != setting.value) {
        throw LogError(fmt::format("{}: line {}: point {} was computed with {} = {}, this sweep has {} = {}; not "
                                   "resuming a sweep with other settings (overwrite the file, or write another one)",
                                   source, r.line, index, setting.name, found, setting.name, setting.value),
                       r.line, first_setting + k + 1);
      }
    }
  }
  if (rewrite) {
    std::string text = csv_line(header);
    for (std::size_t i = 1; i < table.records.size(); ++i) text += csv_line(table.records[i].fields);
    write_output_file("the results file", path, text);
    rewrite = false;
  }
  return rows;
}

std::atomic<bool> g_interrupted{false};
struct sigaction g_previous {};

void on_sigint(int) { g_interrupted.store(true); }

}  // namespace

std::string result_line(const SweepSpec& spec, std::size_t index, const ResultRow& row) {
  ResultRow fields{std::to_string(index), std::to_string(point_seed(spec.seed, index))};
  fields.insert(fields.end(), row.begin(), row.end());
  for (const SweepSetting& setting : spec.settings) fields.push_back(setting.value);
  return csv_line(fields);
}

ResultsFile::ResultsFile(const std::filesystem::path& path, const SweepSpec& spec, ExistingResults existing)
    : path_(path) {
  spec.validate();
  const bool exists = std::filesystem::exists(path);
  if (exists && existing == ExistingResults::fail) {
    throw ArgumentError(fmt::format("{}: the results file exists (resume it, or overwrite it)", path.string()));
  }
  bool fresh = !exists || existing == ExistingResults::overwrite;
  if (!fresh) {
    bool rewrite = false;
    done_ = check_existing(path, spec, rewrite);
    fresh = rewrite;  // only an empty file is left to rewrite here
  }
  fd_ = open_for_append(path, fresh);
  if (fresh) {
    write_all(fd_, csv_line(spec.header()), path_);
  }
}

ResultsFile::~ResultsFile() {
  if (fd_ >= 0) ::close(fd_);
}

void ResultsFile::append(std::size_t index, const std::string& line) {
  if (index != done_) {
    throw ArgumentError(fmt::format("{}: point {} appended, point {} is next", path_.string(), index, done_));
  }
  write_all(fd_, line, path_);  // one write(): a line is in the file whole or (cut off) dropped on resume
  ++done_;
}

OrderedWriter::OrderedWriter(ResultsFile& file, const SweepSpec& spec, Progress& progress)
    : file_(file), spec_(spec), progress_(progress) {}

void OrderedWriter::submit(std::size_t index, const ResultRow& row) {
  if (row.size() != spec_.columns.size()) {
    throw SweepError(fmt::format("sweep point {} returned {} fields for the {} columns ({})", index, row.size(),
                                 spec_.columns.size(), fmt::join(spec_.columns, ", ")));
  }
  std::string line = result_line(spec_, index, row);
  const std::lock_guard lock(mutex_);
  pending_.emplace(index, std::move(line));
  while (!pending_.empty() && pending_.begin()->first == file_.done()) {
    file_.append(pending_.begin()->first, pending_.begin()->second);
    pending_.erase(pending_.begin());
    progress_.advance(file_.done());
  }
}

std::size_t OrderedWriter::written() const {
  const std::lock_guard lock(mutex_);
  return file_.done();
}

SigintGuard::SigintGuard(bool install) : installed_(install) {
  if (!installed_) return;
  g_interrupted.store(false);
  struct sigaction action {};
  action.sa_handler = on_sigint;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESETHAND;  // a second Ctrl-C: the default action, at once
  sigaction(SIGINT, &action, &g_previous);
}

SigintGuard::~SigintGuard() {
  if (installed_) sigaction(SIGINT, &g_previous, nullptr);
}

bool SigintGuard::interrupted() { return g_interrupted.load(); }

}  // namespace hysim::experiments
