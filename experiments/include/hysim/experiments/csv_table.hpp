#pragma once
// CSV in and out through libcsv (RFC 4180: quoted fields, embedded commas, quotes and newlines,
// CRLF line ends). A CsvTable keeps the physical line each record starts on, so that every
// message about the data can name the line a user sees in an editor.
//
//   const CsvTable table = read_csv_table("run3.csv");        // throws LogError naming the line
//   for (const CsvRecord& r : table.records) use(r.line, r.fields);
//   std::string line = csv_line({"t", "a,b"});                   // "t,\"a,b\"\n"
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "hysim/core/errors.hpp"

namespace hysim::experiments {

/// Malformed data (an experiment log, a results file). The message names the source and the line
/// (and the column where one is at fault); line() and column() give them to code (0 = none).
class LogError : public ArgumentError {
 public:
  /// `message` is the whole text what() returns (the thrower names the source and line in it); `line`, `column` as below.
  LogError(const std::string& message, std::size_t line, std::size_t column = 0)
      : ArgumentError(message), line_(line), column_(column) {}
  /// 1-based physical line of the source the error is about, 0 when it is not about one line.
  std::size_t line() const { return line_; }
  /// 1-based column index, 0 when the error is not about one column.
  std::size_t column() const { return column_; }

 private:
  std::size_t line_;
  std::size_t column_;
};

/// One CSV record (a row, which quoted newlines can spread over several physical lines).
struct CsvRecord {
  std::size_t line = 0;             ///< 1-based physical line the record starts on
  std::vector<std::string> fields;  ///< unquoted field texts
};

/// A parsed CSV text: its records with the lines they start on, its blank lines and whether its last line end is missing.
struct CsvTable {
  std::string source;                ///< file name (or "<text>") for messages
  std::vector<CsvRecord> records;    ///< every non-blank record, the header included
  std::vector<std::size_t> blank_lines;  ///< lines holding nothing (reported, never data)
  bool ends_without_newline = false; ///< the last record has no line end (a cut-off write?)
  std::size_t cut_off_line = 0;      ///< with drop_cut_off_end: where the dropped record began
};

/// What parsing does with a last record that has no line end.
enum class CutOffEnd {
  keep_or_fail,  ///< a last record without line end is kept; an unclosed quote there is an error
  drop,          ///< a last record without its line end is dropped (a write cut off by a kill)
};

/// Parses CSV text. Throws LogError (naming the line) on an unterminated quoted field or on text
/// after a closing quote. `source` names the text in messages.
CsvTable parse_csv(std::string_view text, const std::string& source = "<text>",
                   CutOffEnd cut_off = CutOffEnd::keep_or_fail);
/// Reads and parses a file; a missing or unreadable file is a LogError naming it (line 0).
CsvTable read_csv_table(const std::filesystem::path& path, CutOffEnd cut_off = CutOffEnd::keep_or_fail);

/// One field, quoted only when it must be (it holds a comma, quote, CR, LF, or edge spaces).
std::string csv_field(std::string_view text);
/// One record: the fields joined by commas, each through csv_field, ended by "\n".
std::string csv_line(const std::vector<std::string>& fields);
/// The shortest text that reads back as exactly `value` (std::to_chars); "nan", "inf", "-inf"
/// for the non-finite values.
std::string exact_number(double value);

}  // namespace hysim::experiments
