#include "output_file.hpp"

#include <fmt/format.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "hysim/core/errors.hpp"

namespace hysim::cli {
namespace {

namespace fs = std::filesystem;

// Temporaries still to be removed if a signal ends the process: plain char buffers, because the
// handler may only call async-signal-safe functions (unlink, _exit).
constexpr std::size_t max_pending = 8;
std::array<std::array<char, 4096>, max_pending> pending_paths{};
volatile std::sig_atomic_t pending_used[max_pending] = {};

extern "C" void remove_pending_and_exit(int signal_number) {
  for (std::size_t i = 0; i < max_pending; ++i)
    if (pending_used[i]) ::unlink(pending_paths[i].data());
  std::signal(signal_number, SIG_DFL);
  std::raise(signal_number);
}

void track(const std::string& path, bool on) {
  static const bool installed = [] {
    std::signal(SIGINT, remove_pending_and_exit);
    std::signal(SIGTERM, remove_pending_and_exit);
    std::signal(SIGHUP, remove_pending_and_exit);
    return true;
  }();
  (void)installed;
  for (std::size_t i = 0; i < max_pending; ++i) {
    if (on && !pending_used[i] && path.size() < pending_paths[i].size()) {
      std::memcpy(pending_paths[i].data(), path.c_str(), path.size() + 1);
      pending_used[i] = 1;
      return;
    }
    if (!on && pending_used[i] && path == pending_paths[i].data()) {
      pending_used[i] = 0;
      return;
    }
  }
}

}  // namespace

OutputFile::OutputFile(std::string option, std::string path) : option_(std::move(option)), path_(std::move(path)) {
  if (path_.empty()) throw ArgumentError(fmt::format("{}: the path is empty", option_));
  std::error_code ec;
  const fs::path target(path_);
  if (fs::is_directory(target, ec)) throw ArgumentError(fmt::format("{} {}: is a directory", option_, path_));
  if (!target.has_filename()) throw ArgumentError(fmt::format("{} {}: names no file", option_, path_));
  const fs::path directory = target.parent_path().empty() ? fs::path(".") : target.parent_path();
  if (!fs::is_directory(directory, ec))
    throw ArgumentError(fmt::format("{} {}: directory '{}' does not exist", option_, path_, directory.string()));
  std::string pattern = (directory / fmt::format(".{}.hysim-XXXXXX", target.filename().string())).string();
  const int fd = ::mkstemp(pattern.data());
  if (fd < 0)
    throw ArgumentError(fmt::format("{} {}: cannot create a file in '{}': {}", option_, path_, directory.string(), std::strerror(errno)));
  // mkstemp makes the file private (0600); the result should have the permissions of any new file.
  const mode_t mask = ::umask(0);
  ::umask(mask);
  ::fchmod(fd, 0666 & ~mask);
  ::close(fd);
  temporary_ = pattern;
  track(temporary_, true);
}

OutputFile::~OutputFile() {
  if (committed_) return;
  ::unlink(temporary_.c_str());
  track(temporary_, false);
}

void OutputFile::commit(const std::function<void(std::ostream&)>& writer) {
  {
    std::ofstream out(temporary_, std::ios::trunc);
    if (out) writer(out);
    out.flush();
    if (!out) throw std::runtime_error(fmt::format("{} {}: writing failed", option_, path_));
  }
  std::error_code ec;
  fs::rename(temporary_, path_, ec);
  if (ec) throw std::runtime_error(fmt::format("{} {}: cannot rename the temporary file into place: {}", option_, path_, ec.message()));
  committed_ = true;
  track(temporary_, false);
}

void require_distinct_paths(const std::vector<std::pair<std::string, std::string>>& option_paths) {
  std::vector<fs::path> resolved;
  for (const auto& [option, path] : option_paths) {
    std::error_code ec;
    fs::path canonical = fs::weakly_canonical(fs::absolute(path, ec), ec);
    if (ec) canonical = fs::absolute(path).lexically_normal();
    resolved.push_back(canonical);
  }
  for (std::size_t i = 0; i < option_paths.size(); ++i)
    for (std::size_t k = 0; k < i; ++k) {
      std::error_code ec;
      const bool same = resolved[i] == resolved[k] || fs::equivalent(option_paths[i].second, option_paths[k].second, ec);
      if (same)
        throw ArgumentError(fmt::format("{} {} and {} {} name the same file", option_paths[k].first, option_paths[k].second,
                                        option_paths[i].first, option_paths[i].second));
    }
}

}  // namespace hysim::cli
