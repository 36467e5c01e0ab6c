#include <fmt/format.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <iostream>

#include "hysim/experiments/results_file.hpp"

namespace hysim::experiments {
namespace {

std::string clock_text(double seconds) {
  const auto s = static_cast<long>(seconds + 0.5);
  return fmt::format("{}:{:02}", s / 60, s % 60);
}

}  // namespace

double monotonic_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

Progress::Progress(std::size_t total, std::size_t already_done, ProgressStyle style, std::ostream* stream)
    : total_(total), start_done_(already_done), style_(style), out_(stream ? *stream : std::cerr),
      t0_(monotonic_seconds()) {
  if (style_ == ProgressStyle::automatic) {
    const bool terminal = (stream == nullptr || stream == &std::cerr) && ::isatty(STDERR_FILENO) == 1;
    style_ = terminal ? ProgressStyle::bar : ProgressStyle::lines;
  }
  last_decile_ = total_ ? already_done * 10 / total_ : 0;
  if (style_ == ProgressStyle::lines) {
    out_ << fmt::format("sweep: {} points, {} already done\n", total_, already_done) << std::flush;
  } else if (style_ == ProgressStyle::bar) {
    draw(already_done);
  }
}

void Progress::draw(std::size_t done) {
  constexpr std::size_t width = 30;
  const std::size_t filled = total_ ? done * width / total_ : width;
  const double elapsed = monotonic_seconds() - t0_;
  const std::size_t fresh = done - start_done_;
  const std::string left =
      fresh > 0
          ? fmt::format("~{} left", clock_text(elapsed / static_cast<double>(fresh) * static_cast<double>(total_ - done)))
          : std::string();
  out_ << fmt::format("\r[{}{}] {}/{} {} elapsed {}   ", std::string(filled, '#'), std::string(width - filled, ' '),
                      done, total_, clock_text(elapsed), left)
       << std::flush;
}

void Progress::advance(std::size_t done) {
  if (style_ == ProgressStyle::bar) {
    draw(done);
  } else if (style_ == ProgressStyle::lines) {
    const std::size_t decile = done * 10 / total_;
    if (decile > last_decile_ || done == total_) {
      last_decile_ = decile;
      out_ << fmt::format("sweep: {}/{} points ({}%), {:.1f} s\n", done, total_, done * 100 / total_,
                          monotonic_seconds() - t0_)
           << std::flush;
    }
  }
}

void Progress::finish(bool interrupted) {
  if (style_ == ProgressStyle::bar) {
    out_ << '\n';
  }
  if (style_ != ProgressStyle::none && interrupted) {
    out_ << "sweep: interrupted; the points done are kept, run again to resume\n";
  }
  out_ << std::flush;
}

}  // namespace hysim::experiments
