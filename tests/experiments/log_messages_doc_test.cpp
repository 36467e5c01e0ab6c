// docs/experiments.md, "Log defects and their messages": every message of the table as the table
// prints it, for the log `lab.csv` each row describes, and the defaults the text states. The
// figures in the messages (line and column numbers, times, the 497x of a gap, the 10x limit) are
// stated exactly, so they are checked exactly: whole messages where the table gives them whole,
// the quoted part where it abbreviates with "...".
#include <catch2/catch.hpp>

#include <string>

#include "hysim/experiments/experiment_log.hpp"

using namespace hysim::experiments;

namespace {

LogSpec lab_spec() {
  LogSpec spec;
  spec.columns = {.time = "t", .inputs = {"u"}, .outputs = {"y1"}, .validation = {"y2"}};
  return spec;
}

std::string message_of(const std::string& text) {
  try {
    parse_experiment_log(text, lab_spec(), "lab.csv");
  } catch (const LogError& e) {
    return e.what();
  }
  FAIL("no LogError for:\n" << text);
  return {};
}

const std::string documented_head = "t,u,y1,y2\n0,0,0,0\n0.001,1,2,3\n";

}  // namespace

TEST_CASE("docs: each log defect gives the message docs/experiments.md prints for it", "[experiments][log][docs]") {
  CHECK(message_of("") == "lab.csv: line 1: the file is empty; expected a header naming the columns");
  CHECK_THAT(message_of("\n\n"), Catch::StartsWith("lab.csv: line 1: the file is empty (blank lines only); "));
  CHECK(message_of("t,u,y1,y2\n") == "lab.csv: line 1: no data rows after the header; a log needs at least two samples");
  CHECK_THAT(message_of("t,u,y1,y2\n0,1,2,3\n"), Catch::StartsWith("lab.csv: line 1: only one data row"));
  CHECK(message_of("0,1,2,3\n0.001,1,2,3\n") ==
        "lab.csv: line 1 holds numbers (0, 1, 2, 3), not a header: the first line must name the columns");
  CHECK(message_of("t,u,Y1,y2\n0,1,2,3\n1,1,2,3\n") ==
        "lab.csv: line 1: the header has no column 'y1' (wanted as output) (did you mean 'Y1'?); it has: t, u, Y1, y2");
  CHECK(message_of("t,u,,y1,y2\n0,1,2,3,4\n1,1,2,3,4\n") == "lab.csv: line 1, column 3: empty column name in the header");
  CHECK(message_of("t,u,y1,y2,u\n0,1,2,3,4\n1,1,2,3,4\n") ==
        "lab.csv: line 1, column 5: column name 'u' appears twice in the header (columns 2 and 5)");
  CHECK(message_of(documented_head + "0.002,1,2\n0.003,1,2,3\n") == "lab.csv: line 4 has 3 fields, the header on line 1 has 4");
  CHECK_THAT(message_of(documented_head + "0.002,1,2"),
             Catch::EndsWith("has 3 fields, the header on line 1 has 4 (it is the last line and has no line end: the log may have "
                             "been cut off)"));
  CHECK(message_of(documented_head + "0.002,1,NaN,3\n") ==
        "lab.csv: line 4, column 3 ('y1'): 'NaN' is not a finite number (a dropped sample must be removed or filled in, not logged "
        "as NaN / inf)");
  CHECK(message_of(documented_head + "0.002,,2,3\n") == "lab.csv: line 4, column 2 ('u'): empty value");
  CHECK(message_of(documented_head + "0.002,1,2.5.1,3\n") == "lab.csv: line 4, column 3 ('y1'): '2.5.1' is not a number");
  CHECK(message_of(documented_head + "0.001,1,2,3\n") == "lab.csv: line 4: time 0.001 repeats line 3's (duplicate time stamp)");
  CHECK(message_of(documented_head + "0.0005,1,2,3\n") ==
        "lab.csv: line 4: time 0.0005 is earlier than line 3's 0.001 (time stamps must increase)");
  // Median step 1 ms, then 0.497 s: 497x, above max_gap_factor = 10.
  CHECK(message_of("t,u,y1,y2\n0,0,0,0\n0.001,0,0,0\n0.002,0,0,0\n0.003,0,0,0\n0.5,0,0,0\n") ==
        "lab.csv: line 6: a gap of 0.497 s after line 5 (t = 0.003) is 497x the median step 0.001 s; gaps up to 10x are accepted "
        "(max_gap_factor)");
  CHECK(message_of(documented_head + "0.002,\"1,2,3\n0.003,1,2,3\n") == "lab.csv: line 4: a quoted field opened here is never closed");
  CHECK(message_of(documented_head + "0.002,\"1\"x,2,3\n") ==
        "lab.csv: line 4: malformed CSV (error parsing data while strict checking enabled); a quote inside a field must be doubled");
  std::string spec_message;
  try {
    LogSpec::from_json(R"({"outputs": ["y1"], "inptus": ["u"]})", "spec.json");
  } catch (const std::exception& e) {
    spec_message = e.what();
  }
  CHECK(spec_message == "spec.json: unknown key \"inptus\" (known: time, inputs, outputs, validation, gap_factor, max_gap_factor)");
}

TEST_CASE("docs: the gap factors docs/experiments.md states are the defaults, 1.5 handled and 10 refused", "[experiments][log][docs]") {
  const LogReadOptions defaults;
  CHECK(defaults.gap_factor == 1.5);
  CHECK(defaults.max_gap_factor == 10.0);
  // Median step 1 ms: a step of 1.6 ms is a gap (listed), one of 9.9 ms still accepted, 10.1 ms refused.
  const ExperimentLog log = parse_experiment_log("t,u,y1,y2\n0,0,0,0\n0.001,0,0,0\n0.002,0,0,0\n0.003,0,0,0\n0.0046,0,0,0\n0.0056,0,0,0\n"
                                                 "0.0066,0,0,0\n0.0076,0,0,0\n0.0175,0,0,0\n0.0185,0,0,0\n",
                                                 lab_spec(), "lab.csv");
  REQUIRE(log.summary.gaps.size() == 2);
  CHECK(log.summary.gaps[0].line == 6);
  CHECK(log.summary.gaps[1].line == 10);
  CHECK_THAT(message_of("t,u,y1,y2\n0,0,0,0\n0.001,0,0,0\n0.002,0,0,0\n0.003,0,0,0\n0.0131,0,0,0\n0.0141,0,0,0\n"),
             Catch::Contains("gaps up to 10x are accepted"));
}
