#include "hysim/experiments/csv_table.hpp"

#include <csv.h>
#include <fmt/format.h>

#include <array>
#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>

namespace hysim::experiments {
namespace {

// The callbacks' view of the parse: the record being assembled and where it started.
struct ParseState {
  CsvTable* table = nullptr;
  std::vector<std::string> fields;
  std::size_t current_line = 0;  // the physical line being fed
  std::size_t record_line = 0;   // where the open record started (0 = no record open)
};

void on_field(void* data, std::size_t size, void* user) {
  auto* state = static_cast<ParseState*>(user);
  state->fields.emplace_back(static_cast<const char*>(data), data ? size : 0);
}

void on_record_end(int /*terminator*/, void* user) {
  auto* state = static_cast<ParseState*>(user);
  state->table->records.push_back({state->record_line, std::move(state->fields)});
  state->fields.clear();
  state->record_line = 0;
}

bool is_blank(std::string_view line) {
  return line.find_first_not_of(" \t\r\n") == std::string_view::npos;
}

class Parser {
 public:
  Parser() {
    if (csv_init(&parser_, CSV_STRICT | CSV_STRICT_FINI | CSV_APPEND_NULL) != 0) {
      throw std::bad_alloc();
    }
  }
  ~Parser() { csv_free(&parser_); }
  Parser(const Parser&) = delete;
  Parser& operator=(const Parser&) = delete;
  csv_parser* get() { return &parser_; }

 private:
  csv_parser parser_{};
};

}  // namespace

CsvTable parse_csv(std::string_view text, const std::string& source, CutOffEnd cut_off) {
  CsvTable table;
  table.source = source;
  ParseState state;
  state.table = &table;
  Parser parser;

  // Fed one physical line at a time, so that each callback knows the line it happens on.
  std::size_t begin = 0;
  while (begin < text.size()) {
    std::size_t end = text.find('\n', begin);
    end = (end == std::string_view::npos) ? text.size() : end + 1;
    const std::string_view line = text.substr(begin, end - begin);
    ++state.current_line;
    if (state.record_line == 0) {
      if (is_blank(line)) {
        table.blank_lines.push_back(state.current_line);
        begin = end;
        continue;
      }
      state.record_line = state.current_line;
    }
    if (csv_parse(parser.get(), line.data(), line.size(), on_field, on_record_end, &state) != line.size()) {
      throw LogError(fmt::format("{}: line {}: malformed CSV ({}); a quote inside a field must be doubled",
                                 source, state.current_line, csv_strerror(csv_error(parser.get()))),
                     state.current_line);
    }
    begin = end;
  }
  if (state.record_line != 0) {
    table.ends_without_newline = true;
    const std::size_t open_line = state.record_line;
    if (cut_off == CutOffEnd::drop) {
      table.cut_off_line = open_line;
      return table;
    }
    if (csv_fini(parser.get(), on_field, on_record_end, &state) != 0) {
      throw LogError(fmt::format("{}: line {}: a quoted field opened here is never closed", source, open_line),
                     open_line);
    }
  }
  return table;
}

CsvTable read_csv_table(const std::filesystem::path& path, CutOffEnd cut_off) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw LogError(fmt::format("{}: cannot open the file", path.string()), 0);
  }
  std::ostringstream buffer;
  buffer << in.rdbuf();
  return parse_csv(buffer.str(), path.string(), cut_off);
}

std::string csv_field(std::string_view text) {
  const bool needs_quotes = text.find_first_of(",\"\r\n") != std::string_view::npos ||
                            (!text.empty() && (text.front() == ' ' || text.back() == ' ' ||
                                               text.front() == '\t' || text.back() == '\t'));
  if (!needs_quotes) {
    return std::string(text);
  }
  std::string out(2 * text.size() + 2, '\0');
  out.resize(csv_write(out.data(), out.size(), text.data(), text.size()));
  return out;
}

std::string csv_line(const std::vector<std::string>& fields) {
  std::string out;
  for (std::size_t i = 0; i < fields.size(); ++i) {
    if (i > 0) {
      out += ',';
    }
    out += csv_field(fields[i]);
  }
  out += '\n';
  return out;
}

std::string exact_number(double value) {
  if (std::isnan(value)) {
    return "nan";
  }
  if (std::isinf(value)) {
    return value > 0 ? "inf" : "-inf";
  }
  std::array<char, 32> buffer{};
  const auto result = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value);
  return std::string(buffer.data(), result.ptr);
}

}  // namespace hysim::experiments
