#pragma once
// An output file that a reader never sees half written, and that never replaces what its path
// names with something of another kind. What the path names decides how it is written:
//
//   - nothing, or a regular file: the content goes to a temporary file in the same directory,
//     reserved by the constructor (so an unwritable directory is found before a long run), and
//     commit() renames it over the path. A reader sees the old file or the whole new one; a file
//     never committed (a failed run, an exception, a signal once remove_output_temporaries_on_signals
//     is installed) leaves nothing behind: not the temporary, and an existing file untouched.
//   - a symbolic link (or a chain of them): followed to the file it finally names, which is written
//     as above: the temporary goes next to that target and the rename replaces the target, so the
//     link stays a link (a dangling link gets its target created).
//   - a FIFO, a character or block device, a socket, anything else that is not a regular file:
//     written in place, opened for writing by commit() (a FIFO waits there for its reader) with no
//     temporary and no rename, so `--out /dev/null` and a named pipe work and stay what they are.
//
//   OutputFile out("--out", "arc.csv");     // ArgumentError: empty path, a directory, no such directory, not writable
//   ... run ...
//   out.commit([&](std::ostream& o) { write_samples_csv(o, arc, states); });
//   write_output_file("the log", "log.csv", text);   // the same in one call, for content already in hand
#include <filesystem>
#include <functional>
#include <iosfwd>
#include <string>
#include <string_view>

namespace hysim::experiments {

/// One output file written atomically (temporary file, then rename) or, for a FIFO or a device, in place.
class OutputFile {
 public:
  /// `what` names the file in every message (an option such as "--out", or "the log"). Throws
  /// ArgumentError naming `what` and the path for an empty path, a directory, a missing directory,
  /// a loop of symbolic links, or a file or directory that cannot be written.
  OutputFile(std::string what, std::filesystem::path path);
  ~OutputFile();
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;

  /// The path as given.
  const std::filesystem::path& path() const { return path_; }
  /// The file that is written: the path with its symbolic links followed.
  const std::filesystem::path& target() const { return target_; }
  /// True when the target is not a regular file (a FIFO, a device, ...) and is written in place.
  bool in_place() const { return temporary_.empty(); }

  /// Writes through `writer` and puts the result in place (rename, or the in-place write).
  /// Throws std::runtime_error naming `what` and the path if opening, writing or renaming fails
  /// (the temporary is removed; a file in place may hold part of the content).
  void commit(const std::function<void(std::ostream&)>& writer);
  /// The same with content already in hand: writes `text` as it is.
  void commit(std::string_view text);

 private:
  std::string what_;
  std::filesystem::path path_;
  std::filesystem::path target_;
  std::string temporary_;  ///< empty: written in place
  bool committed_ = false;
};

/// OutputFile(what, path).commit(text).
void write_output_file(std::string what, const std::filesystem::path& path, std::string_view text);

/// The one rule for output directories: an option that names a directory to write into (`--out
/// DIR` of `observe`, `reproduce`, the benchmarks) gets it created, with its parents, when it is
/// missing; an option that names a file needs the file's directory to exist (OutputFile), because
/// a missing one there is more often a typo than a wish. ArgumentError naming `what` when the
/// directory cannot be created or the path is something else.
void prepare_output_directory(std::string_view what, const std::filesystem::path& directory);

/// Installs handlers for SIGINT, SIGTERM and SIGHUP that remove the temporaries of every
/// OutputFile still alive and then end the process as the signal would have. For programs (the
/// hysim command line tool calls it first thing); the library never installs handlers itself.
void remove_output_temporaries_on_signals();

}  // namespace hysim::experiments
