#pragma once
// Experiment logs: a CSV file with a header naming the columns, one sample per line, read into
// the time, input, measured-output and validation signals an observer runs on.
//
//   LogSpec spec = LogSpec::from_json_file("rotor_log.json");
//   //   {"time": "t", "inputs": ["u"], "outputs": ["x1"], "validation": ["x2", "x3"],
//   //    "gap_factor": 1.5, "max_gap_factor": 10}
//   ExperimentLog log = read_experiment_log("rotor_log.csv", spec);   // throws LogError
//   std::cerr << log.summary.report();        // samples, median step, gaps, ignored columns
//   for (std::size_t k = 0; k < log.samples(); ++k)
//     observer.step(log.time[k], log.outputs.col(k), log.inputs.col(k));
//   write_experiment_log("copy.csv", log);     // the same format, read back bit for bit
//
// What a log may hold, and what becomes of it (nothing is dropped without saying so):
//   - non-uniform steps: accepted; the summary gives min / median / max step;
//   - a step longer than gap_factor x median: a gap, accepted and listed in the summary;
//   - a step longer than max_gap_factor x median: LogError naming the line;
//   - duplicate or decreasing time stamps, NaN / inf, empty or non-numeric values, rows with
//     more or fewer fields than the header, an unterminated quote: LogError naming the line
//     (and the column, by index and name);
//   - an empty file, a header that is data, an empty or repeated column name, a column the
//     spec names that the header lacks (with a did-you-mean for case / space differences),
//     fewer than two samples: LogError naming the line;
//   - blank lines and columns the spec does not name: skipped and listed in the summary.
#include <filesystem>
#include <string>
#include <vector>

#include "hysim/core/types.hpp"
#include "hysim/experiments/csv_table.hpp"
#include "hysim/experiments/signal.hpp"

namespace hysim::experiments {

/// Which column of the log is which signal.
struct LogColumns {
  std::string time = "t";               ///< the time stamps' column (in s)
  std::vector<std::string> inputs;      ///< u, fed to the observer
  std::vector<std::string> outputs;     ///< measured y, injected into the observer
  std::vector<std::string> validation;  ///< signals the estimate is compared with, never injected
};

/// How tolerant reading a log is of long steps: where a gap is reported and where it becomes an error.
struct LogReadOptions {
  double gap_factor = 1.5;       ///< a step > gap_factor x median step is a gap (handled, reported)
  double max_gap_factor = 10.0;  ///< a step > max_gap_factor x median step is an error
  /// Throws ArgumentError unless 1 < gap_factor <= max_gap_factor (finite).
  void validate() const;
};

/// The columns and options, as given on a command line or in a small JSON file.
struct LogSpec {
  LogColumns columns;      ///< which header names are time, inputs, outputs and validation
  LogReadOptions options;  ///< the gap factors

  /// Keys: "time" (string), "inputs", "outputs", "validation" (string or array of strings),
  /// "gap_factor", "max_gap_factor" (numbers). Unknown keys and wrong types are ArgumentErrors
  /// naming the key; "outputs" is required.
  static LogSpec from_json(const std::string& json_text, const std::string& source = "<spec>");
  /// from_json on the file's text, its path naming it in messages; ArgumentError if it cannot be opened.
  static LogSpec from_json_file(const std::filesystem::path& path);
  /// The JSON text from_json reads back into this spec.
  std::string to_json() const;
};

/// A step longer than gap_factor x the median step.
struct LogGap {
  std::size_t line = 0;      ///< the line of the sample after the gap
  double t_before = 0.0;     ///< time of the sample before the gap [s]
  double t_after = 0.0;      ///< time of the sample after it [s]
  double step_over_median = 0.0;  ///< (t_after - t_before) / the median step, > gap_factor
};

/// What reading a log found: its extent, its steps, its gaps and what was skipped (report() prints it).
struct LogSummary {
  std::string source;                    ///< file name (or "<text>") the log was read from
  std::size_t samples = 0;               ///< number of samples (data rows) read
  std::size_t first_line = 0;            ///< line of the first sample
  std::size_t last_line = 0;             ///< line of the last sample
  double t_first = 0.0;                  ///< time of the first sample [s]
  double t_last = 0.0;                   ///< time of the last sample [s]
  double min_step = 0.0;                 ///< shortest step between consecutive samples [s]
  double median_step = 0.0;              ///< median step [s], the yardstick of the gap factors
  double max_step = 0.0;                 ///< longest step [s]
  std::vector<LogGap> gaps;              ///< every step longer than gap_factor x median, in order
  std::vector<std::string> ignored_columns;  ///< in the header, named by no role
  std::vector<std::size_t> blank_lines;  ///< lines holding nothing, skipped
  bool ends_without_newline = false;     ///< the last line has no line end (the log may have been cut off)

  /// Steps equal to within 1e-6 relative (the log is uniformly sampled).
  bool uniform() const;
  /// A few lines for a terminal or a report.
  std::string report() const;
};

/// A log's signals: column k of each matrix is the sample at time[k].
struct ExperimentLog {
  LogColumns columns;  ///< the column names of each signal, in the order of the matrices' rows
  Vector time;        ///< time stamps [s], strictly increasing
  Matrix inputs;      ///< columns.inputs.size() x samples
  Matrix outputs;     ///< columns.outputs.size() x samples
  Matrix validation;  ///< columns.validation.size() x samples (0 rows when there is none)
  std::vector<std::size_t> lines;  ///< source line of each sample (empty for a generated log)
  LogSummary summary;  ///< what reading found (default for log_from_signals; hold_on_uniform_grid keeps the original's)

  std::size_t samples() const { return static_cast<std::size_t>(time.size()); }  ///< number of samples, time.size()
  /// Throws ArgumentError if the sizes disagree with each other or with `columns`, a value is not
  /// finite, or the time stamps do not increase strictly.
  void validate() const;
};

/// Reads a log; every defect listed above is a LogError whose message names the line.
ExperimentLog read_experiment_log(const std::filesystem::path& path, const LogSpec& spec);
/// The same from CSV text (tests, pipes); `source` names it in messages.
ExperimentLog parse_experiment_log(std::string_view text, const LogSpec& spec,
                                   const std::string& source = "<text>");

/// A virtual experiment's log: the three signals on the same times (the sensor grid); `inputs` or
/// `validation` may have no channels. ArgumentError naming the signal whose times or channel count
/// disagree with `columns`.
ExperimentLog log_from_signals(const LogColumns& columns, const Signal& inputs, const Signal& outputs,
                               const Signal& validation);

/// The CSV text: header time, inputs, outputs, validation; numbers in shortest exact form.
std::string format_experiment_log(const ExperimentLog& log);
/// Writes format_experiment_log to `path` as an OutputFile (output_file.hpp): a regular file through
/// a temporary and a rename, so that a reader never sees half a log; a symbolic link's target the
/// same way, the link kept; a FIFO or a device in place. Validates the log first.
void write_experiment_log(const std::filesystem::path& path, const ExperimentLog& log);

}  // namespace hysim::experiments
