// Sweeps: the same file for every thread count, a valid prefix after kill -9 or Ctrl-C, and an
// interrupted sweep resumed into the same file an uninterrupted run writes.
#include <catch2/catch.hpp>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "hysim/experiments/csv_table.hpp"
#include "hysim/experiments/seeding.hpp"
#include "hysim/experiments/sweep.hpp"
#include "hysim/experiments/results_file.hpp"

using namespace hysim;
using namespace hysim::experiments;
namespace fs = std::filesystem;

namespace {

// A point's row: a few seeded normal draws, so that a wrong seed or a swapped row shows.
ResultRow noisy_row(const SweepPoint& p) {
  GaussianStream g(p.seed);
  double sum = 0.0;
  for (int k = 0; k < 1000; ++k) sum += g.next();
  return {exact_number(0.1 * static_cast<double>(p.index)), exact_number(sum), "ok, \"quoted\""};
}

SweepSpec spec_with(std::size_t points) {
  return {.points = points, .seed = 2008, .columns = {"mu", "sum", "note"}, .compute = noisy_row};
}

fs::path scratch(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("hysim_sweep_test_" + std::to_string(::getpid()) + "_" + name);
  fs::remove(p);
  return p;
}

std::string contents(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

SweepOptions quiet(const fs::path& results, unsigned threads) {
  return {.results = results, .threads = threads, .existing = ExistingResults::resume,
          .progress = ProgressStyle::none, .progress_stream = nullptr, .stop_on_sigint = false};
}

// Rows in the file, after checking it is a valid prefix: header, then points 0, 1, ... in order.
std::size_t valid_prefix_rows(const fs::path& p, const SweepSpec& spec) {
  const CsvTable t = read_csv_table(p);
  REQUIRE_FALSE(t.records.empty());
  CHECK(t.records[0].fields == spec.header());
  for (std::size_t i = 1; i < t.records.size(); ++i) {
    REQUIRE(t.records[i].fields.size() == spec.header().size());
    CHECK(t.records[i].fields[0] == std::to_string(i - 1));
    const ResultRow expected = noisy_row({i - 1, point_seed(spec.seed, i - 1)});
    CHECK(std::vector<std::string>(t.records[i].fields.begin() + 2, t.records[i].fields.end()) == expected);
  }
  return t.records.size() - 1;
}

// Forks a child that runs a sweep of 40 points; once `rows` rows are in the file, sends it `sig`.
// Points from `rows` + 3 on wait until the sweep has seen the interrupt (SIGKILL ends the child
// while they wait), so the sweep cannot finish before the signal, however fast or slow the
// machine is.
int run_and_signal(const fs::path& results, std::size_t rows, int sig, bool sigint_handler) {
  const std::size_t gated_from = rows + 3;
  const pid_t child = ::fork();
  REQUIRE(child >= 0);
  if (child == 0) {
    SweepOptions o = quiet(results, 2);
    o.stop_on_sigint = sigint_handler;
    SweepSpec spec = spec_with(40);
    spec.compute = [gated_from](const SweepPoint& p) {
      if (p.index >= gated_from)
        while (!SigintGuard::interrupted()) std::this_thread::sleep_for(std::chrono::milliseconds(1));
      return noisy_row(p);
    };
    int code = 1;
    try {
      code = run_sweep(spec, o).interrupted ? 3 : 0;
    } catch (...) {
    }
    ::_exit(code);
  }
  // Waits for the rows; the deadline is a hang guard only (the rows before the gate take
  // milliseconds), and reaching it fails the test.
  const auto hang_guard = std::chrono::steady_clock::now() + std::chrono::seconds(300);
  bool ready = false;
  while (!ready && std::chrono::steady_clock::now() < hang_guard) {
    if (fs::exists(results)) {
      const std::string text = contents(results);
      ready = static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n')) >= rows + 1;
    }
    if (!ready) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  CHECK(ready);
  ::kill(child, sig);
  int status = 0;
  ::waitpid(child, &status, 0);
  return status;
}

}  // namespace

TEST_CASE("A sweep writes the same file on 1, 2 and 4 threads, each row its point's own computation") {
  const SweepSpec spec = spec_with(37);
  std::string reference;
  for (const unsigned threads : {1u, 2u, 4u}) {
    const fs::path p = scratch("threads" + std::to_string(threads));
    const SweepSummary s = run_sweep(spec, quiet(p, threads));
    CHECK(s.workers == threads);
    CHECK(s.computed == 37);
    CHECK(s.complete());
    CHECK(valid_prefix_rows(p, spec) == 37);
    if (reference.empty()) {
      reference = contents(p);
    } else {
      CHECK(contents(p) == reference);
    }
    fs::remove(p);
  }
}

TEST_CASE("A sweep killed with SIGKILL leaves a valid prefix, and resuming it gives the uninterrupted file") {
  const fs::path full = scratch("full");
  run_sweep(spec_with(40), quiet(full, 1));
  const fs::path killed = scratch("killed");
  const int status = run_and_signal(killed, 5, SIGKILL, false);
  CHECK(WIFSIGNALED(status));
  const std::size_t rows = valid_prefix_rows(killed, spec_with(40));
  CHECK(rows >= 5);
  CHECK(rows < 40);
  const SweepSummary s = run_sweep(spec_with(40), quiet(killed, 2));
  CHECK(s.resumed == rows);
  CHECK(s.computed == 40 - rows);
  CHECK(contents(killed) == contents(full));
  fs::remove(full);
  fs::remove(killed);
}

TEST_CASE("Ctrl-C stops a sweep cleanly: the points done are kept and a resumed run completes the same file") {
  const fs::path full = scratch("full_int");
  run_sweep(spec_with(40), quiet(full, 3));
  const fs::path interrupted = scratch("interrupted");
  const int status = run_and_signal(interrupted, 3, SIGINT, true);
  REQUIRE(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 3);  // run_sweep returned with interrupted = true
  const std::size_t rows = valid_prefix_rows(interrupted, spec_with(40));
  CHECK(rows >= 3);
  CHECK(rows < 40);
  run_sweep(spec_with(40), quiet(interrupted, 1));
  CHECK(contents(interrupted) == contents(full));
  fs::remove(full);
  fs::remove(interrupted);
}

TEST_CASE("A results file whose last line was cut off mid-write is resumed without it") {
  const fs::path full = scratch("full_cut");
  run_sweep(spec_with(12), quiet(full, 2));
  const std::string text = contents(full);
  const fs::path cut = scratch("cut");
  {
    std::ofstream out(cut, std::ios::binary);
    out << text.substr(0, text.size() / 2);  // some rows, then half a row
  }
  const SweepSummary s = run_sweep(spec_with(12), quiet(cut, 2));
  CHECK(s.resumed > 0);
  CHECK(s.resumed < 12);
  CHECK(contents(cut) == text);
  fs::remove(full);
  fs::remove(cut);
}

TEST_CASE("Resuming refuses another sweep's file, naming the line, and overwrite and fail do what they say") {
  const fs::path p = scratch("other");
  run_sweep(spec_with(5), quiet(p, 1));
  SweepSpec other_seed = spec_with(5);
  other_seed.seed = 1;
  try {
    run_sweep(other_seed, quiet(p, 1));
    FAIL("resumed a file of another seed");
  } catch (const LogError& e) {
    CHECK(e.line() == 2);
    CHECK_THAT(e.what(), Catch::Contains("line 2") && Catch::Contains("another sweep seed"));
  }
  SweepSpec other_columns = spec_with(5);
  other_columns.columns[1] = "total";
  CHECK_THROWS_WITH(run_sweep(other_columns, quiet(p, 1)), Catch::Contains("line 1: the header"));
  SweepSpec fewer = spec_with(3);
  CHECK_THROWS_WITH(run_sweep(fewer, quiet(p, 1)), Catch::Contains("holds 5 points, this sweep has 3"));
  // A complete file resumes to nothing to do.
  CHECK(run_sweep(spec_with(5), quiet(p, 2)).computed == 0);

  SweepOptions o = quiet(p, 1);
  o.existing = ExistingResults::fail;
  CHECK_THROWS_WITH(run_sweep(other_seed, o), Catch::Contains("exists"));
  o.existing = ExistingResults::overwrite;
  CHECK(run_sweep(other_seed, o).computed == 5);
  fs::remove(p);
}

TEST_CASE("Resuming refuses rows computed with other settings and names the setting with both values and the line") {
  const fs::path p = scratch("settings");
  SweepSpec spec = spec_with(5);
  spec.settings = {{"t_end_s", "1"}, {"noise_std", "0.1"}};
  run_sweep(spec, quiet(p, 2));
  const CsvTable written = read_csv_table(p);
  REQUIRE(written.records.size() == 6);
  CHECK(written.records[0].fields == std::vector<std::string>{"index", "seed", "mu", "sum", "note", "t_end_s", "noise_std"});
  for (std::size_t r = 1; r < written.records.size(); ++r) {
    const std::vector<std::string>& f = written.records[r].fields;
    REQUIRE(f.size() == 7);
    CHECK(std::vector<std::string>(f.begin() + 2, f.begin() + 5) == noisy_row({r - 1, point_seed(spec.seed, r - 1)}));
    CHECK(f[5] == "1");
    CHECK(f[6] == "0.1");
  }
  const std::string text = contents(p);

  SweepSpec noisier = spec;
  noisier.settings[1].value = "0.2";
  try {
    run_sweep(noisier, quiet(p, 2));
    FAIL("resumed rows computed with another noise");
  } catch (const LogError& e) {
    CHECK(e.line() == 2);
    CHECK(e.column() == 7);
    CHECK_THAT(e.what(), Catch::Contains("line 2") && Catch::Contains("noise_std = 0.1") &&
                             Catch::Contains("this sweep has noise_std = 0.2"));
  }
  CHECK(contents(p) == text);  // refused before anything is written
  // A file without the settings is another sweep's too (its header differs).
  CHECK_THROWS_WITH(run_sweep(spec_with(5), quiet(p, 1)), Catch::Contains("line 1: the header"));
  // The same settings: resumed, nothing to compute.
  CHECK(run_sweep(spec, quiet(p, 2)).computed == 0);
  CHECK(contents(p) == text);

  SweepSpec clash = spec_with(2);
  clash.settings = {{"mu", "1"}};
  CHECK_THROWS_WITH(run_sweep(clash, quiet(scratch("clash"), 1)), Catch::Contains("'mu' appears twice"));
  clash.settings = {{"", "1"}};
  CHECK_THROWS_WITH(run_sweep(clash, quiet(scratch("clash"), 1)), Catch::Contains("setting 0 is named ''"));
  clash.settings = {{"seed", "1"}};
  CHECK_THROWS_WITH(run_sweep(clash, quiet(scratch("clash"), 1)), Catch::Contains("'seed'"));
  fs::remove(p);
}

TEST_CASE("A point that throws stops the sweep, keeps the points before it, and is named") {
  const fs::path p = scratch("throws");
  SweepSpec spec = spec_with(30);
  spec.compute = [](const SweepPoint& point) -> ResultRow {
    if (point.index == 7) throw std::runtime_error("the LMI is infeasible");
    return noisy_row(point);
  };
  CHECK_THROWS_WITH(run_sweep(spec, quiet(p, 4)),
                    Catch::Contains("sweep point 7") && Catch::Contains("the LMI is infeasible"));
  CHECK(valid_prefix_rows(p, spec_with(30)) == 7);

  SweepSpec narrow = spec_with(3);
  narrow.compute = [](const SweepPoint&) { return ResultRow{"1"}; };
  CHECK_THROWS_WITH(run_sweep(narrow, {.results = scratch("narrow"), .threads = 1, .existing = ExistingResults::overwrite,
                                       .progress = ProgressStyle::none, .progress_stream = nullptr,
                                       .stop_on_sigint = false}),
                    Catch::Contains("sweep point 0 returned 1 fields for the 3 columns"));
  fs::remove(p);
  fs::remove(scratch("narrow"));
}

TEST_CASE("Progress: plain lines off a terminal, a bar on one") {
  std::ostringstream lines, bar;
  const fs::path p = scratch("progress");
  SweepOptions o = quiet(p, 2);
  o.progress = ProgressStyle::lines;
  o.progress_stream = &lines;
  run_sweep(spec_with(10), o);
  CHECK_THAT(lines.str(), Catch::Contains("sweep: 10 points, 0 already done\n") &&
                              Catch::Contains("sweep: 10/10 points (100%)"));
  CHECK(lines.str().find('\r') == std::string::npos);
  o.existing = ExistingResults::overwrite;
  o.progress = ProgressStyle::bar;
  o.progress_stream = &bar;
  run_sweep(spec_with(10), o);
  CHECK_THAT(bar.str(), Catch::Contains("\r[") && Catch::Contains("10/10"));
  fs::remove(p);
}

TEST_CASE("Bad sweep specs and options are rejected up front") {
  CHECK_THROWS_WITH(run_sweep(spec_with(0), quiet(scratch("x"), 1)), Catch::Contains("no points"));
  SweepSpec s = spec_with(2);
  s.columns = {"seed"};
  CHECK_THROWS_WITH(run_sweep(s, quiet(scratch("x"), 1)), Catch::Contains("'seed'"));
  CHECK_THROWS_WITH(run_sweep(spec_with(2), quiet("", 1)), Catch::Contains("no results file"));
}
