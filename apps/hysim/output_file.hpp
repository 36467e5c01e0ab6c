#pragma once
// An output file written atomically. The constructor checks the path before any work is done and
// reserves a temporary file next to it (so an unwritable directory is found before a long run);
// commit() writes the content to the temporary file and renames it over the path. A file that is
// never committed (a failed run, an exception, SIGINT/SIGTERM) leaves nothing behind: not the
// temporary, not a partial file, and an existing file at the path is untouched.
//
//   OutputFile out("--out", "arc.csv");          // throws ArgumentError: empty path, a directory, no such directory, not writable
//   ... run ...
//   out.commit([&](std::ostream& o) { write_samples_csv(o, arc, states); });
#include <functional>
#include <iosfwd>
#include <string>
#include <vector>

namespace hysim::cli {

class OutputFile {
 public:
  OutputFile(std::string option, std::string path);
  ~OutputFile();
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;

  const std::string& path() const { return path_; }
  /// Writes through `writer` and renames into place. Throws std::runtime_error if writing fails
  /// (the temporary is removed).
  void commit(const std::function<void(std::ostream&)>& writer);

 private:
  std::string option_;
  std::string path_;
  std::string temporary_;
  bool committed_ = false;
};

/// Throws ArgumentError if two of the (option, path) pairs name the same file, also through
/// different spellings ("a.csv", "./a.csv", "d/../a.csv") or links.
void require_distinct_paths(const std::vector<std::pair<std::string, std::string>>& option_paths);

}  // namespace hysim::cli
