#include "hysim/experiments/output_file.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <fstream>
#include <mutex>
#include <ostream>
#include <random>
#include <streambuf>

#include "hysim/core/errors.hpp"

namespace hysim::experiments {
namespace {

namespace fs = std::filesystem;

// Temporaries still to be removed if a signal ends the process: plain char buffers, because the
// handler may only call async-signal-safe functions (unlink, raise).
constexpr std::size_t max_pending = 8;
std::array<std::array<char, 4096>, max_pending> pending_paths{};
volatile std::sig_atomic_t pending_used[max_pending] = {};
std::mutex pending_mutex;

extern "C" void remove_pending_and_exit(int signal_number) {
  for (std::size_t i = 0; i < max_pending; ++i)
    if (pending_used[i]) ::unlink(pending_paths[i].data());
  std::signal(signal_number, SIG_DFL);
  std::raise(signal_number);
}

void track(const std::string& path, bool on) {
  const std::lock_guard lock(pending_mutex);
  for (std::size_t i = 0; i < max_pending; ++i) {
    if (on && !pending_used[i] && path.size() < pending_paths[i].size()) {
      std::memcpy(pending_paths[i].data(), path.c_str(), path.size() + 1);
      pending_used[i] = 1;  // after the copy: the handler never sees half a path
      return;
    }
    if (!on && pending_used[i] && path == pending_paths[i].data()) {
      pending_used[i] = 0;
      return;
    }
  }
}

std::string describe(const std::string& what, const fs::path& path, const fs::path& target) {
  if (target == path) return fmt::format("{} {}", what, path.string());
  return fmt::format("{} {} (a link to {})", what, path.string(), target.string());
}

// The file `path` finally names: the symbolic links of its last component followed, a relative
// link target read from the link's own directory. The directories on the way may be links too;
// they need no resolving, because the temporary and the rename stay inside the target's directory.
fs::path follow_links(const std::string& what, const fs::path& path) {
  constexpr int max_links = 40;  // what the kernel allows before ELOOP
  fs::path p = path;
  for (int links = 0;; ++links) {
    struct stat st {};
    if (::lstat(p.c_str(), &st) != 0 || !S_ISLNK(st.st_mode)) return p;
    if (links == max_links)
      throw ArgumentError(fmt::format("{} {}: more than {} symbolic links in a row (a loop?)", what, path.string(), max_links));
    std::error_code ec;
    const fs::path next = fs::read_symlink(p, ec);
    if (ec) throw ArgumentError(fmt::format("{} {}: cannot read the link {}: {}", what, path.string(), p.string(), ec.message()));
    p = next.is_absolute() ? next : p.parent_path() / next;
  }
}

// An ostream's buffer over a file descriptor opened elsewhere (a FIFO, a device): every byte goes
// out through write(2), retried on EINTR and short writes; a failed write makes the stream bad.
class DescriptorBuffer final : public std::streambuf {
 public:
  explicit DescriptorBuffer(int fd) : fd_(fd) { setp(buffer_.data(), buffer_.data() + buffer_.size()); }
  int error() const { return error_; }

 protected:
  int_type overflow(int_type c) override {
    if (!flush_buffer()) return traits_type::eof();
    if (!traits_type::eq_int_type(c, traits_type::eof())) {
      *pptr() = traits_type::to_char_type(c);
      pbump(1);
    }
    return traits_type::not_eof(c);
  }
  int sync() override { return flush_buffer() ? 0 : -1; }

 private:
  bool flush_buffer() {
    const char* data = pbase();
    std::size_t left = static_cast<std::size_t>(pptr() - pbase());
    while (left > 0) {
      const ssize_t n = ::write(fd_, data, left);
      if (n < 0) {
        if (errno == EINTR) continue;
        error_ = errno;
        return false;
      }
      data += n;
      left -= static_cast<std::size_t>(n);
    }
    setp(buffer_.data(), buffer_.data() + buffer_.size());
    return true;
  }

  int fd_;
  int error_ = 0;
  std::array<char, 1 << 16> buffer_{};
};

// Creates an empty, hidden file next to the target and returns its name. Mode 0666 through the
// umask, as any new file gets (mkstemp's 0600 would need a chmod, and reading the umask means
// setting it, which races with other threads).
std::string reserve_temporary(const fs::path& directory, const std::string& filename, const std::string& described) {
  static constexpr char letters[] = "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789";
  thread_local std::mt19937_64 random{std::random_device{}()};
  for (int attempt = 0; attempt < 100; ++attempt) {
    std::string suffix(6, ' ');
    for (char& c : suffix) c = letters[random() % (sizeof letters - 1)];
    const std::string name = (directory / fmt::format(".{}.hysim-{}", filename, suffix)).string();
    const int fd = ::open(name.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd >= 0) {
      ::close(fd);
      return name;
    }
    if (errno != EEXIST)
      throw ArgumentError(fmt::format("{}: cannot create a file in '{}': {}", described, directory.string(), std::strerror(errno)));
  }
  throw ArgumentError(fmt::format("{}: cannot create a file in '{}': 100 temporary names taken", described, directory.string()));
}

}  // namespace

OutputFile::OutputFile(std::string what, fs::path path) : what_(std::move(what)), path_(std::move(path)) {
  if (path_.empty()) throw ArgumentError(fmt::format("{}: the path is empty", what_));
  target_ = follow_links(what_, path_);
  const std::string described = describe(what_, path_, target_);
  struct stat st {};
  if (::lstat(target_.c_str(), &st) == 0) {
    if (S_ISDIR(st.st_mode)) throw ArgumentError(fmt::format("{}: is a directory", described));
    if (!S_ISREG(st.st_mode)) {
      // A FIFO, a device, a socket: writing through a temporary and a rename would put a regular
      // file in its place, so it is written in place. Opening waits until commit() (a FIFO blocks
      // until its reader comes); whether it may be written is known now.
      if (::access(target_.c_str(), W_OK) != 0)
        throw ArgumentError(fmt::format("{}: cannot be written: {}", described, std::strerror(errno)));
      return;
    }
  } else if (errno != ENOENT) {
    throw ArgumentError(fmt::format("{}: {}", described, std::strerror(errno)));
  }
  if (!target_.has_filename()) throw ArgumentError(fmt::format("{}: names no file", described));
  const fs::path directory = target_.parent_path().empty() ? fs::path(".") : target_.parent_path();
  std::error_code ec;
  if (!fs::is_directory(directory, ec))
    throw ArgumentError(fmt::format("{}: directory '{}' does not exist", described, directory.string()));
  temporary_ = reserve_temporary(directory, target_.filename().string(), described);
  track(temporary_, true);
}

OutputFile::~OutputFile() {
  if (committed_ || in_place()) return;
  ::unlink(temporary_.c_str());
  track(temporary_, false);
}

void OutputFile::commit(const std::function<void(std::ostream&)>& writer) {
  const std::string described = describe(what_, path_, target_);
  if (in_place()) {
    // No O_CREAT: if the FIFO or device went away since the check, this fails instead of leaving a
    // regular file in its place. No O_TRUNC: it means nothing for these files.
    const int fd = ::open(target_.c_str(), O_WRONLY | O_CLOEXEC | O_NOCTTY);
    if (fd < 0) throw std::runtime_error(fmt::format("{}: cannot open it for writing: {}", described, std::strerror(errno)));
    DescriptorBuffer buffer(fd);
    std::ostream out(&buffer);
    try {
      writer(out);
    } catch (...) {
      ::close(fd);
      throw;
    }
    out.flush();
    const bool written = static_cast<bool>(out);
    const int write_error = buffer.error();
    if (::close(fd) != 0 && written)
      throw std::runtime_error(fmt::format("{}: writing failed: {}", described, std::strerror(errno)));
    if (!written)
      throw std::runtime_error(fmt::format("{}: writing failed: {}", described, write_error ? std::strerror(write_error) : "the writer failed"));
    committed_ = true;
    return;
  }
  {
    std::ofstream out(temporary_, std::ios::binary | std::ios::trunc);
    if (out) writer(out);
    out.flush();
    if (!out) throw std::runtime_error(fmt::format("{}: writing failed", described));
  }
  std::error_code ec;
  fs::rename(temporary_, target_, ec);
  if (ec) throw std::runtime_error(fmt::format("{}: cannot rename the temporary file into place: {}", described, ec.message()));
  committed_ = true;
  track(temporary_, false);
}

void OutputFile::commit(std::string_view text) {
  commit([text](std::ostream& out) { out.write(text.data(), static_cast<std::streamsize>(text.size())); });
}

void write_output_file(std::string what, const fs::path& path, std::string_view text) {
  OutputFile file(std::move(what), path);
  file.commit(text);
}

void prepare_output_directory(std::string_view what, const fs::path& directory) {
  if (directory.empty()) throw ArgumentError(fmt::format("{}: the directory is an empty path", what));
  std::error_code ec;
  if (fs::is_directory(directory, ec)) return;
  if (fs::exists(directory, ec))
    throw ArgumentError(fmt::format("{}: '{}' is not a directory", what, directory.string()));
  fs::create_directories(directory, ec);
  if (ec || !fs::is_directory(directory))
    throw ArgumentError(fmt::format("{}: cannot create the directory '{}': {}", what, directory.string(),
                                    ec ? ec.message() : std::string("it is not a directory")));
}

void remove_output_temporaries_on_signals() {
  static const bool installed = [] {
    std::signal(SIGINT, remove_pending_and_exit);
    std::signal(SIGTERM, remove_pending_and_exit);
    std::signal(SIGHUP, remove_pending_and_exit);
    return true;
  }();
  (void)installed;
}

}  // namespace hysim::experiments
