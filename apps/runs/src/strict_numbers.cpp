#include "hysim/runs/strict_numbers.hpp"

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <vector>

#include "hysim/core/errors.hpp"

namespace hysim::runs {

double parse_real(std::string_view what, std::string_view text) {
  std::string_view digits = text;
  if (!digits.empty() && digits.front() == '+') digits.remove_prefix(1);  // "+1" is a number; "++1" is not
  double value = 0.0;
  const auto [end, error] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
  if (digits.empty() || digits.front() == '+' || error == std::errc::invalid_argument || end != digits.data() + digits.size())
    throw ArgumentError(fmt::format("{}: '{}' is not a number", what, text));
  if (error == std::errc::result_out_of_range || !std::isfinite(value))
    throw ArgumentError(fmt::format("{}: '{}' is not a finite number", what, text));
  return value;
}

long parse_count(std::string_view what, std::string_view text) {
  long value = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (text.empty() || text.front() == '-' || error != std::errc() || end != text.data() + text.size())
    throw ArgumentError(fmt::format("{}: '{}' is not a whole number >= 0", what, text));
  return value;
}

Vector parse_real_list(std::string_view what, std::string_view text) {
  std::vector<double> values;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = text.find(',', start);
    const std::string_view item = text.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start);
    values.push_back(parse_real(fmt::format("{} (entry {})", what, values.size() + 1), item));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  Vector v(static_cast<Eigen::Index>(values.size()));
  for (std::size_t i = 0; i < values.size(); ++i) v[static_cast<Eigen::Index>(i)] = values[i];
  return v;
}

}  // namespace hysim::runs
