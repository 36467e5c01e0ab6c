// Output files (hysim/experiments/output_file.hpp): a regular file or nothing through a temporary
// and a rename, never half written and never left behind; a symbolic link followed to its target,
// which is replaced while the link stays; a FIFO or a device written in place and left what it is.
// Every writer of the project goes through it: the CLI's --out files, experiment logs, estimates,
// the rewrite of a cut-off sweep results file.
#include <catch2/catch.hpp>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "../support/fifo_reader.hpp"
#include "hysim/core/errors.hpp"
#include "hysim/experiments/csv_table.hpp"
#include "hysim/experiments/output_file.hpp"
#include "hysim/experiments/sweep.hpp"

using namespace hysim;
using namespace hysim::experiments;
namespace fs = std::filesystem;

namespace {

// A fresh directory for one test case, removed again when the case ends.
struct Scratch {
  explicit Scratch(const std::string& name)
      : dir(fs::temp_directory_path() / ("hysim_output_file_test_" + std::to_string(::getpid()) + "_" + name)) {
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  ~Scratch() {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
  const fs::path dir;
};

std::string text_of(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Every entry under dir, relative, sorted ("a", "sub", "sub/b").
std::vector<std::string> tree(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) names.push_back(entry.path().lexically_relative(dir).string());
  std::sort(names.begin(), names.end());
  return names;
}

}  // namespace

TEST_CASE("OutputFile: a new or regular file is written through a temporary beside it and nothing is left uncommitted") {
  const Scratch scratch("regular");
  const fs::path& dir = scratch.dir;
  {
    OutputFile out("--out", dir / "a.csv");
    CHECK_FALSE(out.in_place());
    CHECK(out.target() == dir / "a.csv");
    const std::vector<std::string> during = tree(dir);
    REQUIRE(during.size() == 1);  // the reserved temporary, hidden, named after the file
    CHECK(during[0].starts_with(".a.csv.hysim-"));
    out.commit("t,x\n0,1\n");
  }
  CHECK(text_of(dir / "a.csv") == "t,x\n0,1\n");
  CHECK(tree(dir) == std::vector<std::string>{"a.csv"});
  // The permissions any new file gets (0666 less the umask), not a temporary's private 0600.
  const mode_t mask = ::umask(0);
  ::umask(mask);
  CHECK(static_cast<mode_t>(fs::status(dir / "a.csv").permissions() & fs::perms::all) == (0666 & ~mask));

  // Not committed (a failed run): the temporary goes, the existing file stays as it was.
  { OutputFile out("--out", dir / "a.csv"); }
  CHECK(tree(dir) == std::vector<std::string>{"a.csv"});
  CHECK(text_of(dir / "a.csv") == "t,x\n0,1\n");
  // A writer that throws: the same.
  {
    OutputFile out("--out", dir / "a.csv");
    CHECK_THROWS_WITH(out.commit([](std::ostream& o) {
      o << "half";
      throw std::runtime_error("the run failed");
    }),
                      "the run failed");
  }
  CHECK(tree(dir) == std::vector<std::string>{"a.csv"});
  CHECK(text_of(dir / "a.csv") == "t,x\n0,1\n");

  write_output_file("the log", dir / "a.csv", "replaced\n");
  CHECK(text_of(dir / "a.csv") == "replaced\n");
  CHECK(fs::symlink_status(dir / "a.csv").type() == fs::file_type::regular);
}

TEST_CASE("OutputFile: a symbolic link is followed to the file it finally names and that file is replaced while the link stays") {
  const Scratch scratch("links");
  const fs::path& dir = scratch.dir;
  fs::create_directories(dir / "results");
  fs::create_directories(dir / "links");
  { std::ofstream(dir / "results" / "run.csv") << "old\n"; }
  fs::create_symlink("../results/run.csv", dir / "links" / "relative.csv");  // read from the link's own directory
  fs::create_symlink(dir / "links" / "relative.csv", dir / "chain.csv");     // a link to a link
  {
    OutputFile out("--out", dir / "chain.csv");
    CHECK_FALSE(out.in_place());
    CHECK(fs::equivalent(out.target(), dir / "results" / "run.csv"));
    // The temporary is next to the target, so the rename stays within its file system and directory.
    const std::vector<std::string> during = tree(dir / "results");
    REQUIRE(during.size() == 2);
    CHECK(during[0].starts_with(".run.csv.hysim-"));
    CHECK(tree(dir / "links") == std::vector<std::string>{"relative.csv"});
    out.commit("new\n");
  }
  CHECK(fs::is_symlink(dir / "chain.csv"));
  CHECK(fs::is_symlink(dir / "links" / "relative.csv"));
  CHECK(fs::read_symlink(dir / "links" / "relative.csv") == "../results/run.csv");
  CHECK(text_of(dir / "results" / "run.csv") == "new\n");
  CHECK(tree(dir / "results") == std::vector<std::string>{"run.csv"});

  // A dangling link: its target is created, the link is kept (and now leads somewhere).
  fs::create_symlink("results/later.csv", dir / "dangling.csv");
  write_output_file("--out", dir / "dangling.csv", "created\n");
  CHECK(fs::is_symlink(dir / "dangling.csv"));
  CHECK(text_of(dir / "results" / "later.csv") == "created\n");

  // Refused before any work: a loop, a link to a directory, a link into a missing directory.
  fs::create_symlink("loop_b", dir / "loop_a");
  fs::create_symlink("loop_a", dir / "loop_b");
  CHECK_THROWS_AS(OutputFile("--out", dir / "loop_a"), ArgumentError);
  CHECK_THROWS_WITH(OutputFile("--out", dir / "loop_a"), Catch::Contains("--out " + (dir / "loop_a").string()) &&
                                                              Catch::Contains("symbolic links"));
  fs::create_directory_symlink("results", dir / "results_link");
  CHECK_THROWS_WITH(OutputFile("--out", dir / "results_link"), Catch::Contains("is a directory") && Catch::Contains("a link to"));
  fs::create_symlink("nowhere/x.csv", dir / "into_nowhere.csv");
  CHECK_THROWS_WITH(OutputFile("--events-out", dir / "into_nowhere.csv"),
                    Catch::Contains("--events-out") && Catch::Contains("does not exist"));
}

TEST_CASE("OutputFile: a FIFO is written in place and its reader gets every byte and it stays a FIFO") {
  const Scratch scratch("fifo");
  const fs::path& dir = scratch.dir;
  REQUIRE(::mkfifo((dir / "out.fifo").c_str(), 0600) == 0);
  std::string text;
  for (int k = 0; k < 20000; ++k) text += std::to_string(k) + ",0.5\n";  // more than a pipe's buffer
  hysim::test::FifoReader reader(dir / "out.fifo");
  {
    OutputFile out("--out", dir / "out.fifo");
    CHECK(out.in_place());
    CHECK(tree(dir) == std::vector<std::string>{"out.fifo"});  // no temporary for a file written in place
    out.commit(text);  // waits for the reader, which is already there
  }
  reader.writer_done();
  CHECK(reader.writer_connected());
  CHECK(reader.text() == text);
  CHECK(fs::symlink_status(dir / "out.fifo").type() == fs::file_type::fifo);
  CHECK(tree(dir) == std::vector<std::string>{"out.fifo"});
}

TEST_CASE("OutputFile: a character device is written in place (also through a link) and stays a device") {
  const Scratch scratch("device");
  const fs::path& dir = scratch.dir;
  struct stat null_device {};
  REQUIRE(::stat("/dev/null", &null_device) == 0);
  REQUIRE(S_ISCHR(null_device.st_mode));
  // Through a link: a writer that replaced what the path names would replace the link here,
  // never the machine's /dev/null; the fixed one writes /dev/null in place.
  fs::create_symlink("/dev/null", dir / "discard.csv");
  std::vector<fs::path> paths{dir / "discard.csv"};
  // As root, a private node of the same device, named directly.
  if (::mknod((dir / "null").c_str(), S_IFCHR | 0666, null_device.st_rdev) == 0) paths.push_back(dir / "null");
  for (const fs::path& path : paths) {
    INFO(path);
    OutputFile out("--events-out", path);
    CHECK(out.in_place());
    out.commit("t,j,from,to\n");
    struct stat after {};
    REQUIRE(::stat(path.c_str(), &after) == 0);
    CHECK(S_ISCHR(after.st_mode));
    CHECK(after.st_rdev == null_device.st_rdev);
  }
  CHECK(fs::is_symlink(dir / "discard.csv"));
  CHECK(fs::status("/dev/null").type() == fs::file_type::character);
  CHECK(tree(dir).size() == paths.size());  // the link (and the node): nothing else
}

TEST_CASE("A cut-off sweep results file behind a link is rewritten into the link's target and the link stays") {
  const Scratch scratch("sweep");
  const fs::path& dir = scratch.dir;
  const SweepSpec spec{.points = 6, .seed = 3, .columns = {"square"}, .compute = [](const SweepPoint& p) -> ResultRow {
                         return {std::to_string(p.index * p.index)};
                       }};
  const SweepOptions options{.results = dir / "link.csv", .threads = 1, .existing = ExistingResults::resume,
                             .progress = ProgressStyle::none, .progress_stream = nullptr, .stop_on_sigint = false};
  run_sweep(spec, {.results = dir / "full.csv", .threads = 1, .existing = ExistingResults::resume,
                   .progress = ProgressStyle::none, .progress_stream = nullptr, .stop_on_sigint = false});
  const std::string full = text_of(dir / "full.csv");
  { std::ofstream(dir / "target.csv", std::ios::binary) << full.substr(0, full.size() - 3); }  // the last row cut off
  fs::create_symlink("target.csv", dir / "link.csv");
  const SweepSummary s = run_sweep(spec, options);
  CHECK(s.resumed == 5);
  CHECK(s.computed == 1);
  CHECK(fs::is_symlink(dir / "link.csv"));
  CHECK(text_of(dir / "target.csv") == full);
  CHECK(tree(dir) == std::vector<std::string>{"full.csv", "link.csv", "target.csv"});
}
