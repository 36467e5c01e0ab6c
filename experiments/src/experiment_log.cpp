#include "hysim/experiments/experiment_log.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <optional>

#include "hysim/experiments/output_file.hpp"

namespace hysim::experiments {
namespace {

std::string_view trim(std::string_view s) {
  const auto first = s.find_first_not_of(" \t\r");
  if (first == std::string_view::npos) {
    return {};
  }
  const auto last = s.find_last_not_of(" \t\r");
  return s.substr(first, last - first + 1);
}

std::optional<double> parse_number(std::string_view text) {
  text = trim(text);
  if (!text.empty() && text.front() == '+') {
    text.remove_prefix(1);
  }
  double value = 0.0;
  const auto result = std::from_chars(text.data(), text.data() + text.size(), value);
  if (text.empty() || result.ec != std::errc() || result.ptr != text.data() + text.size()) {
    return std::nullopt;
  }
  return value;
}

std::string lowered_without_spaces(std::string_view s) {
  std::string out;
  for (const char c : s) {
    if (!std::isspace(static_cast<unsigned char>(c))) {
      out += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    }
  }
  return out;
}

struct Role {
  std::string name;     // the spec's column name
  std::string purpose;  // "time", "input", "output", "validation"
  std::size_t index = 0;  // 0-based column in the file
};

// The header: checks it and maps every role of the spec to its column.
std::vector<Role> map_header(const CsvRecord& header, const LogColumns& columns, const std::string& source,
                             std::vector<std::string>& ignored) {
  std::vector<std::string> names;
  for (const std::string& field : header.fields) {
    names.emplace_back(trim(field));
  }
  if (std::all_of(names.begin(), names.end(), [](const std::string& n) { return parse_number(n).has_value(); })) {
    throw LogError(fmt::format("{}: line {} holds numbers ({}), not a header: the first line must name the columns",
                               source, header.line, fmt::join(names, ", ")),
                   header.line);
  }
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (names[i].empty()) {
      throw LogError(fmt::format("{}: line {}, column {}: empty column name in the header", source, header.line, i + 1),
                     header.line, i + 1);
    }
    for (std::size_t j = 0; j < i; ++j) {
      if (names[j] == names[i]) {
        throw LogError(fmt::format("{}: line {}, column {}: column name '{}' appears twice in the header (columns {} "
                                   "and {})",
                                   source, header.line, i + 1, names[i], j + 1, i + 1),
                       header.line, i + 1);
      }
    }
  }

  std::vector<Role> roles;
  auto add = [&](const std::string& name, const char* purpose) {
    for (const Role& r : roles) {
      if (r.name == name) {
        throw ArgumentError(fmt::format("log spec: column '{}' is named as {} and as {}", name, r.purpose, purpose));
      }
    }
    const auto it = std::find(names.begin(), names.end(), name);
    if (it == names.end()) {
      std::string hint;
      for (const std::string& n : names) {
        if (lowered_without_spaces(n) == lowered_without_spaces(name)) {
          hint = fmt::format(" (did you mean '{}'?)", n);
        }
      }
      throw LogError(fmt::format("{}: line {}: the header has no column '{}' (wanted as {}){}; it has: {}", source,
                                 header.line, name, purpose, hint, fmt::join(names, ", ")),
                     header.line);
    }
    roles.push_back({name, purpose, static_cast<std::size_t>(it - names.begin())});
  };
  add(columns.time, "time");
  for (const auto& n : columns.inputs) add(n, "input");
  for (const auto& n : columns.outputs) add(n, "output");
  for (const auto& n : columns.validation) add(n, "validation");

  for (std::size_t i = 0; i < names.size(); ++i) {
    if (std::none_of(roles.begin(), roles.end(), [i](const Role& r) { return r.index == i; })) {
      ignored.push_back(names[i]);
    }
  }
  return roles;
}

double median_of(std::vector<double> values) {
  const std::size_t mid = values.size() / 2;
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(mid), values.end());
  double median = values[mid];
  if (values.size() % 2 == 0) {
    median = 0.5 * (median + *std::max_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(mid)));
  }
  return median;
}

}  // namespace

void LogReadOptions::validate() const {
  if (!(std::isfinite(gap_factor) && std::isfinite(max_gap_factor) && gap_factor > 1.0 &&
        gap_factor <= max_gap_factor)) {
    throw ArgumentError(fmt::format("log options: need 1 < gap_factor <= max_gap_factor (finite), got {} and {}",
                                    gap_factor, max_gap_factor));
  }
}

bool LogSummary::uniform() const { return samples >= 2 && max_step - min_step <= 1e-6 * median_step; }

std::string LogSummary::report() const {
  std::string out = fmt::format("{}: {} samples on lines {}-{}, t = {} .. {} s\n", source, samples, first_line,
                                last_line, t_first, t_last);
  out += fmt::format("  step: median {:.6g} s, min {:.6g} s, max {:.6g} s ({})\n", median_step, min_step, max_step,
                     uniform() ? "uniform" : "non-uniform");
  if (gaps.empty()) {
    out += "  gaps: none\n";
  } else {
    out += fmt::format("  gaps: {} (samples kept as logged)\n", gaps.size());
    for (const LogGap& g : gaps) {
      out += fmt::format("    line {}: t = {} -> {} s, {:.3g}x the median step\n", g.line, g.t_before, g.t_after,
                         g.step_over_median);
    }
  }
  if (!ignored_columns.empty()) {
    out += fmt::format("  columns not used: {}\n", fmt::join(ignored_columns, ", "));
  }
  if (!blank_lines.empty()) {
    out += fmt::format("  blank lines skipped: {}\n", fmt::join(blank_lines, ", "));
  }
  if (ends_without_newline) {
    out += "  the last line has no line end (the log may have been cut off; its last row was complete)\n";
  }
  return out;
}

void ExperimentLog::validate() const {
  const auto n = time.size();
  auto check = [&](const Matrix& m, std::size_t rows, const char* what) {
    if (static_cast<std::size_t>(m.rows()) != rows || m.cols() != n) {
      throw ArgumentError(fmt::format("experiment log: {} is {}x{}, expected {}x{} ({} columns, {} samples)", what,
                                      m.rows(), m.cols(), rows, n, rows, n));
    }
    for (Eigen::Index k = 0; k < m.cols(); ++k) {
      for (Eigen::Index i = 0; i < m.rows(); ++i) {
        if (!std::isfinite(m(i, k))) {
          throw ArgumentError(fmt::format("experiment log: {} row {} sample {} is {}", what, i, k, m(i, k)));
        }
      }
    }
  };
  check(inputs, columns.inputs.size(), "inputs");
  check(outputs, columns.outputs.size(), "outputs");
  check(validation, columns.validation.size(), "validation");
  for (Eigen::Index k = 0; k < n; ++k) {
    if (!std::isfinite(time[k]) || (k > 0 && !(time[k] > time[k - 1]))) {
      throw ArgumentError(fmt::format("experiment log: time[{}] = {} does not follow time[{}] = {}", k, time[k],
                                      k > 0 ? k - 1 : 0, k > 0 ? time[k - 1] : time[k]));
    }
  }
}

ExperimentLog parse_experiment_log(std::string_view text, const LogSpec& spec, const std::string& source) {
  spec.options.validate();
  if (spec.columns.outputs.empty()) {
    throw ArgumentError("log spec: no output column named (the measured y the observer injects)");
  }
  const CsvTable table = parse_csv(text, source);
  if (table.records.empty()) {
    throw LogError(fmt::format("{}: line 1: the file is empty{}; expected a header naming the columns", source,
                               table.blank_lines.empty() ? "" : " (blank lines only)"),
                   1);
  }
  const CsvRecord& header = table.records.front();
  ExperimentLog log;
  log.columns = spec.columns;
  LogSummary& summary = log.summary;
  summary.source = source;
  summary.blank_lines = table.blank_lines;
  summary.ends_without_newline = table.ends_without_newline;
  const std::vector<Role> roles = map_header(header, spec.columns, source, summary.ignored_columns);

  const std::size_t n = table.records.size() - 1;
  if (n < 2) {
    throw LogError(fmt::format("{}: line {}: {} after the header; a log needs at least two samples", source,
                               header.line, n == 0 ? "no data rows" : "only one data row"),
                   header.line);
  }
  const std::size_t width = header.fields.size();
  log.time.resize(static_cast<Eigen::Index>(n));
  log.inputs.resize(static_cast<Eigen::Index>(spec.columns.inputs.size()), static_cast<Eigen::Index>(n));
  log.outputs.resize(static_cast<Eigen::Index>(spec.columns.outputs.size()), static_cast<Eigen::Index>(n));
  log.validation.resize(static_cast<Eigen::Index>(spec.columns.validation.size()), static_cast<Eigen::Index>(n));
  log.lines.resize(n);

  for (std::size_t k = 0; k < n; ++k) {
    const CsvRecord& row = table.records[k + 1];
    log.lines[k] = row.line;
    if (row.fields.size() != width) {
      const bool last = (k + 1 == n);
      throw LogError(fmt::format("{}: line {} has {} field{}, the header on line {} has {}{}", source, row.line,
                                 row.fields.size(), row.fields.size() == 1 ? "" : "s", header.line, width,
                                 last && table.ends_without_newline
                                     ? " (it is the last line and has no line end: the log may have been cut off)"
                                     : ""),
                     row.line);
    }
    std::size_t in = 0, out = 0, val = 0;
    for (const Role& role : roles) {
      const std::string& field = row.fields[role.index];
      const std::string where = fmt::format("{}: line {}, column {} ('{}')", source, row.line, role.index + 1, role.name);
      if (trim(field).empty()) {
        throw LogError(where + ": empty value", row.line, role.index + 1);
      }
      const auto value = parse_number(field);
      if (!value) {
        throw LogError(fmt::format("{}: '{}' is not a number", where, field), row.line, role.index + 1);
      }
      if (!std::isfinite(*value)) {
        throw LogError(fmt::format("{}: '{}' is not a finite number (a dropped sample must be removed or filled "
                                   "in, not logged as NaN / inf)",
                                   where, trim(field)),
                       row.line, role.index + 1);
      }
      const auto kk = static_cast<Eigen::Index>(k);
      if (role.purpose == std::string_view("time")) {
        log.time[kk] = *value;
      } else if (role.purpose == std::string_view("input")) {
        log.inputs(static_cast<Eigen::Index>(in++), kk) = *value;
      } else if (role.purpose == std::string_view("output")) {
        log.outputs(static_cast<Eigen::Index>(out++), kk) = *value;
      } else {
        log.validation(static_cast<Eigen::Index>(val++), kk) = *value;
      }
    }
    if (k > 0) {
      const auto kk = static_cast<Eigen::Index>(k);
      const double before = log.time[kk - 1];
      const double now = log.time[kk];
      if (now == before) {
        throw LogError(fmt::format("{}: line {}: time {} repeats line {}'s (duplicate time stamp)", source, row.line,
                                   now, log.lines[k - 1]),
                       row.line);
      }
      if (now < before) {
        throw LogError(fmt::format("{}: line {}: time {} is earlier than line {}'s {} (time stamps must increase)",
                                   source, row.line, now, log.lines[k - 1], before),
                       row.line);
      }
    }
  }

  std::vector<double> steps(n - 1);
  for (std::size_t k = 1; k < n; ++k) {
    steps[k - 1] = log.time[static_cast<Eigen::Index>(k)] - log.time[static_cast<Eigen::Index>(k - 1)];
  }
  summary.samples = n;
  summary.first_line = log.lines.front();
  summary.last_line = log.lines.back();
  summary.t_first = log.time[0];
  summary.t_last = log.time[static_cast<Eigen::Index>(n - 1)];
  summary.min_step = *std::min_element(steps.begin(), steps.end());
  summary.max_step = *std::max_element(steps.begin(), steps.end());
  summary.median_step = median_of(steps);
  for (std::size_t k = 1; k < n; ++k) {
    const double ratio = steps[k - 1] / summary.median_step;
    if (ratio > spec.options.max_gap_factor) {
      throw LogError(fmt::format("{}: line {}: a gap of {:.6g} s after line {} (t = {}) is {:.3g}x the median step "
                                 "{:.6g} s; gaps up to {}x are accepted (max_gap_factor)",
                                 source, log.lines[k], steps[k - 1], log.lines[k - 1],
                                 log.time[static_cast<Eigen::Index>(k - 1)], ratio, summary.median_step,
                                 spec.options.max_gap_factor),
                     log.lines[k]);
    }
    if (ratio > spec.options.gap_factor) {
      summary.gaps.push_back({log.lines[k], log.time[static_cast<Eigen::Index>(k - 1)],
                              log.time[static_cast<Eigen::Index>(k)], ratio});
    }
  }
  return log;
}

ExperimentLog read_experiment_log(const std::filesystem::path& path, const LogSpec& spec) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw LogError(fmt::format("{}: cannot open the file", path.string()), 0);
  }
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return parse_experiment_log(text, spec, path.string());
}

ExperimentLog log_from_signals(const LogColumns& columns, const Signal& inputs, const Signal& outputs,
                               const Signal& validation) {
  outputs.validate("log_from_signals: outputs");
  auto check = [&](const Signal& s, std::size_t channels, const char* what) {
    if (static_cast<std::size_t>(s.channels()) != channels) {
      throw ArgumentError(fmt::format("log_from_signals: {} has {} channels, the columns name {}", what,
                                      s.channels(), channels));
    }
    if (s.time.size() != outputs.time.size() || (s.time.array() != outputs.time.array()).any()) {
      throw ArgumentError(fmt::format("log_from_signals: {} is not on the outputs' times (sample them together)",
                                      what));
    }
  };
  check(inputs, columns.inputs.size(), "inputs");
  check(outputs, columns.outputs.size(), "outputs");
  check(validation, columns.validation.size(), "validation");
  ExperimentLog log;
  log.columns = columns;
  log.time = outputs.time;
  log.inputs = inputs.values;
  log.outputs = outputs.values;
  log.validation = validation.values;
  log.validate();
  return log;
}

std::string format_experiment_log(const ExperimentLog& log) {
  log.validate();
  std::vector<std::string> fields{log.columns.time};
  for (const auto* names : {&log.columns.inputs, &log.columns.outputs, &log.columns.validation}) {
    fields.insert(fields.end(), names->begin(), names->end());
  }
  std::string out = csv_line(fields);
  for (Eigen::Index k = 0; k < log.time.size(); ++k) {
    fields.clear();
    fields.push_back(exact_number(log.time[k]));
    for (const Matrix* m : {&log.inputs, &log.outputs, &log.validation}) {
      for (Eigen::Index i = 0; i < m->rows(); ++i) {
        fields.push_back(exact_number((*m)(i, k)));
      }
    }
    out += csv_line(fields);
  }
  return out;
}

void write_experiment_log(const std::filesystem::path& path, const ExperimentLog& log) {
  write_output_file("the log", path, format_experiment_log(log));
}

}  // namespace hysim::experiments
