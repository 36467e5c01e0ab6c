// Experiment logs: every defect a real log has gets a LogError naming its line (and column); what
// can be handled is handled and reported in the summary; writing and reading back is exact.
#include <catch2/catch.hpp>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "hysim/experiments/experiment_log.hpp"

using namespace hysim;
using namespace hysim::experiments;

namespace {

LogSpec beam_spec() {
  LogSpec spec;
  spec.columns = {.time = "t", .inputs = {"u"}, .outputs = {"y1"}, .validation = {"y2"}};
  return spec;
}

// The error a text gives, with its message checked to name `line` (and `column` when > 0).
LogError error_of(const std::string& text, std::size_t line, std::size_t column = 0,
                  const LogSpec& spec = beam_spec()) {
  try {
    parse_experiment_log(text, spec, "lab.csv");
  } catch (const LogError& e) {
    INFO(e.what());
    CHECK(e.line() == line);
    CHECK(e.column() == column);
    CHECK_THAT(e.what(), Catch::Contains("lab.csv") && Catch::Contains("line " + std::to_string(line)));
    if (column > 0) CHECK_THAT(e.what(), Catch::Contains("column " + std::to_string(column)));
    return e;
  }
  FAIL("no LogError for:\n" << text);
  return LogError("", 0);
}

const std::string good_head = "t,u,y1,y2\n0,0,0,0\n0.001,1,2,3\n";

}  // namespace

TEST_CASE("A clean log reads into its signals, column k the sample at time k") {
  const ExperimentLog log = parse_experiment_log("t,u,y1,y2,temp\n0,1,2,3,20\n0.001,4,5,6,20\n0.002,7,8,9,21\n",
                                                 beam_spec(), "lab.csv");
  REQUIRE(log.samples() == 3);
  CHECK(log.time[2] == 0.002);
  CHECK(log.inputs(0, 1) == 4.0);
  CHECK(log.outputs(0, 2) == 8.0);
  CHECK(log.validation(0, 0) == 3.0);
  CHECK(log.lines == std::vector<std::size_t>{2, 3, 4});
  CHECK(log.summary.uniform());
  CHECK(log.summary.median_step == Approx(0.001));
  CHECK(log.summary.ignored_columns == std::vector<std::string>{"temp"});  // reported, not silent
  CHECK_THAT(log.summary.report(), Catch::Contains("columns not used: temp"));
}

TEST_CASE("Quoted fields with commas, quotes and newlines are read as RFC 4180 says") {
  const ExperimentLog log = parse_experiment_log(
      "\"t\",\"u, volts\",\"y1 \"\"mid\"\"\",y2\r\n0,\"1.5\",2,3\r\n0.5,4,5,6\r\n",
      {.columns = {.time = "t", .inputs = {"u, volts"}, .outputs = {"y1 \"mid\""}, .validation = {"y2"}}, .options = {}}, "q.csv");
  CHECK(log.inputs(0, 0) == 1.5);
  CHECK(log.outputs(0, 1) == 5.0);
}

TEST_CASE("Non-uniform steps and small gaps are handled and reported, a long gap is an error naming the line") {
  // Median step 1 ms; the step to t = 0.0065 is 2.5x it (a gap, within max_gap_factor = 10).
  const std::string text = "t,u,y1,y2\n0,0,0,0\n0.001,0,0,0\n0.0021,0,0,0\n0.003,0,0,0\n0.004,0,0,0\n"
                           "0.0065,0,0,0\n0.0075,0,0,0\n";
  const ExperimentLog log = parse_experiment_log(text, beam_spec(), "lab.csv");
  CHECK_FALSE(log.summary.uniform());
  REQUIRE(log.summary.gaps.size() == 1);
  CHECK(log.summary.gaps[0].line == 7);
  CHECK(log.summary.gaps[0].step_over_median == Approx(2.5).epsilon(1e-9));
  CHECK(log.summary.min_step == Approx(0.0009));
  CHECK(log.summary.max_step == Approx(0.0025));
  CHECK_THAT(log.summary.report(), Catch::Contains("line 7"));

  const LogError e = error_of("t,u,y1,y2\n0,0,0,0\n0.001,0,0,0\n0.002,0,0,0\n0.003,0,0,0\n0.5,0,0,0\n", 6);
  CHECK_THAT(e.what(), Catch::Contains("max_gap_factor") && Catch::Contains("after line 5"));
}

TEST_CASE("Log defects: each names the line") {
  SECTION("empty file") {
    CHECK_THAT(error_of("", 1).what(), Catch::Contains("empty"));
    CHECK_THAT(error_of("\n\n", 1).what(), Catch::Contains("blank lines only"));
  }
  SECTION("header only, or a single sample") {
    CHECK_THAT(error_of("t,u,y1,y2\n", 1).what(), Catch::Contains("no data rows"));
    CHECK_THAT(error_of("t,u,y1,y2\n0,1,2,3\n", 1).what(), Catch::Contains("only one data row"));
  }
  SECTION("a header that is data") {
    CHECK_THAT(error_of("0,1,2,3\n0.001,1,2,3\n", 1).what(), Catch::Contains("not a header"));
  }
  SECTION("a missing column, with a did-you-mean for a case difference") {
    const LogError e = error_of("t,u,Y1,y2\n0,1,2,3\n1,1,2,3\n", 1);
    CHECK_THAT(e.what(), Catch::Contains("no column 'y1'") && Catch::Contains("did you mean 'Y1'") &&
                             Catch::Contains("it has: t, u, Y1, y2"));
    CHECK_THAT(error_of("t,u,y1\n0,1,2\n1,1,2\n", 1).what(), Catch::Contains("'y2' (wanted as validation)"));
  }
  SECTION("an empty or repeated column name") {
    CHECK_THAT(error_of("t,u,,y1,y2\n0,1,2,3,4\n1,1,2,3,4\n", 1, 3).what(), Catch::Contains("empty column name"));
    CHECK_THAT(error_of("t,u,y1,y2,u\n0,1,2,3,4\n1,1,2,3,4\n", 1, 5).what(),
               Catch::Contains("'u' appears twice") && Catch::Contains("columns 2 and 5"));
  }
  SECTION("ragged rows, too short and too long") {
    CHECK_THAT(error_of(good_head + "0.002,1,2\n", 4).what(), Catch::Contains("has 3 fields, the header on line 1 has 4"));
    CHECK_THAT(error_of(good_head + "0.002,1,2,3,4\n", 4).what(), Catch::Contains("has 5 fields"));
  }
  SECTION("a last line cut off mid-write") {
    CHECK_THAT(error_of(good_head + "0.002,1,2", 4).what(), Catch::Contains("no line end") && Catch::Contains("cut off"));
  }
  SECTION("NaN and inf, named by line and column") {
    CHECK_THAT(error_of(good_head + "0.002,1,NaN,3\n", 4, 3).what(),
               Catch::Contains("('y1')") && Catch::Contains("not a finite number"));
    CHECK_THAT(error_of(good_head + "0.002,1,2,-inf\n", 4, 4).what(), Catch::Contains("not a finite number"));
  }
  SECTION("empty and non-numeric values") {
    CHECK_THAT(error_of(good_head + "0.002,,2,3\n", 4, 2).what(), Catch::Contains("('u'): empty value"));
    CHECK_THAT(error_of(good_head + "0.002,1,2.5.1,3\n", 4, 3).what(), Catch::Contains("'2.5.1' is not a number"));
    CHECK_THAT(error_of(good_head + "0.002,1,\"3 mm\",3\n", 4, 3).what(), Catch::Contains("'3 mm' is not a number"));
  }
  SECTION("duplicate and out-of-order time stamps") {
    CHECK_THAT(error_of(good_head + "0.001,1,2,3\n", 4).what(),
               Catch::Contains("repeats line 3's") && Catch::Contains("duplicate"));
    CHECK_THAT(error_of(good_head + "0.0005,1,2,3\n", 4).what(),
               Catch::Contains("earlier than line 3's") && Catch::Contains("must increase"));
  }
  SECTION("an unterminated quoted field names the line it opens on") {
    CHECK_THAT(error_of(good_head + "0.002,\"1,2,3\n0.003,1,2,3\n", 4).what(), Catch::Contains("never closed"));
  }
  SECTION("text after a closing quote") {
    CHECK_THAT(error_of(good_head + "0.002,\"1\"x,2,3\n", 4).what(), Catch::Contains("malformed CSV"));
  }
  SECTION("a line number counts the lines of a multi-line quoted field before it") {
    // Line 2 holds a header field over two lines; the row on line 5 is the ragged one.
    CHECK_THAT(error_of("t,u,y1,\"y2\nvalidation\"\n0,1,2,3\n0.001,1,2,3\n0.002,1,2\n", 5,  0,
                        {.columns = {.time = "t", .inputs = {"u"}, .outputs = {"y1"},
                                     .validation = {"y2\nvalidation"}},
                         .options = {}})
                   .what(),
               Catch::Contains("has 3 fields"));
  }
}

TEST_CASE("Blank lines are skipped and listed, never taken for data") {
  const ExperimentLog log = parse_experiment_log("t,u,y1,y2\n0,1,2,3\n\n0.001,1,2,3\n  \n0.002,1,2,3\n", beam_spec(),
                                                 "lab.csv");
  CHECK(log.samples() == 3);
  CHECK(log.lines == std::vector<std::size_t>{2, 4, 6});
  CHECK(log.summary.blank_lines == std::vector<std::size_t>{3, 5});
  CHECK_THAT(log.summary.report(), Catch::Contains("blank lines skipped: 3, 5"));
}

TEST_CASE("A missing file and a bad spec are errors that name them") {
  CHECK_THROWS_WITH(read_experiment_log("/nonexistent/run.csv", beam_spec()), Catch::Contains("/nonexistent/run.csv"));
  CHECK_THROWS_WITH(LogSpec::from_json(R"({"outputs": ["y1"], "inptus": ["u"]})", "spec.json"),
                    Catch::Contains("unknown key \"inptus\""));
  CHECK_THROWS_WITH(LogSpec::from_json(R"({"inputs": ["u"]})", "spec.json"), Catch::Contains("\"outputs\" is required"));
  CHECK_THROWS_WITH(LogSpec::from_json(R"({"outputs": [1]})", "spec.json"), Catch::Contains("\"outputs\""));
  CHECK_THROWS_WITH(LogSpec::from_json(R"({"outputs": "y", "gap_factor": 20})", "spec.json"),
                    Catch::Contains("gap_factor"));
  LogSpec twice = beam_spec();
  twice.columns.validation = {"y1"};
  CHECK_THROWS_WITH(parse_experiment_log(good_head, twice), Catch::Contains("'y1' is named as output and as validation"));
}

TEST_CASE("A spec reads back from its JSON, and a single name may stand for an array") {
  const LogSpec spec = LogSpec::from_json(R"({"time": "time_s", "inputs": "u", "outputs": ["x1"],
                                              "validation": ["x2", "x3"], "max_gap_factor": 4})");
  CHECK(spec.columns.time == "time_s");
  CHECK(spec.columns.inputs == std::vector<std::string>{"u"});
  CHECK(spec.columns.validation == std::vector<std::string>{"x2", "x3"});
  CHECK(spec.options.max_gap_factor == 4.0);
  const LogSpec again = LogSpec::from_json(spec.to_json());
  CHECK(again.columns.validation == spec.columns.validation);
  CHECK(again.options.max_gap_factor == 4.0);
  CHECK(again.options.gap_factor == spec.options.gap_factor);
}

TEST_CASE("Writing a log and reading it back gives the same numbers, bit for bit") {
  ExperimentLog log;
  log.columns = {.time = "t", .inputs = {"u, V"}, .outputs = {"y \"1\""}, .validation = {"x2", "x3"}};
  const Eigen::Index n = 50;
  log.time = Vector::LinSpaced(n, 0.0, 0.049);
  log.inputs = Matrix::Random(1, n);
  log.outputs = Matrix::Random(1, n) * 1e-7;
  log.validation = Matrix::Random(2, n) * 3e5;
  log.validation(1, 7) = -0.0;
  log.validation(0, 9) = 5e-324;  // the smallest subnormal
  const auto path = std::filesystem::temp_directory_path() / "hysim_log_roundtrip.csv";
  write_experiment_log(path, log);
  LogSpec spec{.columns = log.columns, .options = {}};
  const ExperimentLog back = read_experiment_log(path, spec);
  CHECK((back.time.array() == log.time.array()).all());
  CHECK((back.inputs.array() == log.inputs.array()).all());
  CHECK((back.outputs.array() == log.outputs.array()).all());
  CHECK((back.validation.array() == log.validation.array()).all());
  CHECK(std::signbit(back.validation(1, 7)));
  CHECK(back.summary.ignored_columns.empty());
  std::filesystem::remove(path);
}

TEST_CASE("The writer refuses a log whose sizes disagree or whose times do not increase") {
  ExperimentLog log;
  log.columns = {.time = "t", .inputs = {}, .outputs = {"y"}, .validation = {}};
  log.time = Vector::LinSpaced(3, 0.0, 1.0);
  log.inputs = Matrix(0, 3);
  log.outputs = Matrix::Zero(1, 2);
  log.validation = Matrix(0, 3);
  CHECK_THROWS_WITH(format_experiment_log(log), Catch::Contains("outputs is 1x2, expected 1x3"));
  log.outputs = Matrix::Zero(1, 3);
  log.time[2] = 0.5;
  CHECK_THROWS_WITH(format_experiment_log(log), Catch::Contains("time[2]"));
}

TEST_CASE("A log written through a symbolic link replaces its target and keeps the link and a link to the null device is written in place") {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("hysim_log_links_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir / "logs");
  ExperimentLog log;
  log.columns = {.time = "t", .inputs = {}, .outputs = {"y"}, .validation = {}};
  log.time = Vector::LinSpaced(4, 0.0, 0.003);
  log.inputs = Matrix(0, 4);
  log.outputs = Matrix::Random(1, 4);
  log.validation = Matrix(0, 4);
  { std::ofstream(dir / "logs" / "run.csv") << "old\n"; }
  std::filesystem::create_symlink("logs/run.csv", dir / "latest.csv");
  write_experiment_log(dir / "latest.csv", log);
  CHECK(std::filesystem::is_symlink(dir / "latest.csv"));
  std::ifstream in(dir / "logs" / "run.csv", std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  CHECK(text.str() == format_experiment_log(log));

  std::filesystem::create_symlink("/dev/null", dir / "discard.csv");
  write_experiment_log(dir / "discard.csv", log);
  CHECK(std::filesystem::is_symlink(dir / "discard.csv"));
  CHECK(std::filesystem::status("/dev/null").type() == std::filesystem::file_type::character);
  // Nothing else appeared: no temporary and no ".partial" file next to the links or the target.
  std::vector<std::string> entries;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(dir))
    entries.push_back(entry.path().lexically_relative(dir).string());
  std::sort(entries.begin(), entries.end());
  CHECK(entries == std::vector<std::string>{"discard.csv", "latest.csv", "logs", "logs/run.csv"});
  std::filesystem::remove_all(dir);
}
