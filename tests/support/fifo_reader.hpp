#pragma once
// Reads a FIFO on a thread of its own while something else (hysim, an OutputFile) writes it, so the
// writer's open never waits forever and the test never hangs.
//
// The FIFO is opened by the constructor, non-blocking (so without a writer yet): a writer's open
// then finds its reader at once. Reading ends at the writer's close (end of file after data) or,
// as a hang guard only, `patience` after writer_done() if no writer ever came (a writer that
// replaced the FIFO instead of writing it). No assertion depends on the time this takes.
//
//   FifoReader reader(dir / "out.fifo");
//   const Run run = run_hysim({... "--out", (dir / "out.fifo").string()});
//   reader.writer_done();
//   CHECK(reader.text() == expected);   // joins the reader
//   CHECK(reader.writer_connected());
#include <fcntl.h>
#include <poll.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <thread>

namespace hysim::test {

class FifoReader {
 public:
  explicit FifoReader(const std::filesystem::path& fifo, std::chrono::seconds patience = std::chrono::seconds(20))
      : fd_(::open(fifo.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC)), patience_(patience) {
    if (fd_ < 0) throw std::runtime_error("FifoReader: cannot open " + fifo.string() + ": " + std::strerror(errno));
    thread_ = std::thread([this] { read_all(); });
  }
  ~FifoReader() {
    writer_done();
    if (thread_.joinable()) thread_.join();
    ::close(fd_);
  }
  FifoReader(const FifoReader&) = delete;
  FifoReader& operator=(const FifoReader&) = delete;

  /// The writer has ended (its process exited, its commit returned): from now on, a reader still
  /// waiting for it waits `patience` more at most.
  void writer_done() { writer_ended_.store(true); }
  /// Joins the reader and returns what it read.
  std::string text() {
    writer_done();
    if (thread_.joinable()) thread_.join();
    return text_;
  }
  /// A writer wrote something into the FIFO.
  bool writer_connected() const { return connected_.load(); }

 private:
  void read_all() {
    auto give_up = std::chrono::steady_clock::time_point::max();
    char buffer[4096];
    for (;;) {
      pollfd p{fd_, POLLIN, 0};
      ::poll(&p, 1, 100);
      const ssize_t n = ::read(fd_, buffer, sizeof buffer);
      if (n > 0) {
        connected_.store(true);
        text_.append(buffer, static_cast<std::size_t>(n));
        continue;
      }
      // n == 0: no writer has the FIFO open. After data that is the writer's close; before any,
      // the writer has not come yet (poll may return at once then, so pace the loop).
      if (n == 0 && connected_.load()) return;
      if (n == 0) std::this_thread::sleep_for(std::chrono::milliseconds(10));
      if (writer_ended_.load()) {
        if (give_up == std::chrono::steady_clock::time_point::max()) give_up = std::chrono::steady_clock::now() + patience_;
        if (std::chrono::steady_clock::now() > give_up) return;
      }
    }
  }

  int fd_;
  std::chrono::seconds patience_;
  std::thread thread_;
  std::atomic<bool> writer_ended_{false}, connected_{false};
  std::string text_;
};

}  // namespace hysim::test
