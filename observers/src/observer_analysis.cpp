#include "hysim/observers/observer_analysis.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <string_view>

#include "hysim/core/errors.hpp"

namespace hysim {
namespace {

std::string_view field(std::string_view name, std::size_t component, char separator) {
  for (std::size_t k = 0; k < component; ++k) {
    const std::size_t at = name.find(separator);
    if (at == std::string_view::npos)
      throw ArgumentError(fmt::format("component_switches: mode '{}' has no component {} (separator '{}')", name,
                                      component, separator));
    name.remove_prefix(at + 1);
  }
  return name.substr(0, name.find(separator));
}

}  // namespace

std::vector<std::pair<std::string, double>> mode_times(const HybridArc& arc) {
  std::vector<std::pair<std::string, double>> times;
  for (const std::string& name : arc.mode_names()) times.emplace_back(name, 0.0);
  for (std::size_t i = 1; i < arc.size(); ++i) times.at(arc.mode(i)).second += arc.time(i) - arc.time(i - 1);
  return times;
}

long component_switches(const HybridArc& arc, std::size_t component, char separator) {
  long count = 0;
  const auto& names = arc.mode_names();
  for (const EventRecord& e : arc.events())
    if (field(names.at(e.from), component, separator) != field(names.at(e.to), component, separator)) ++count;
  return count;
}

double settling_time(const std::vector<double>& t, const std::vector<double>& signal, double fraction) {
  if (t.size() != signal.size())
    throw ArgumentError(fmt::format("settling_time: {} times but {} values", t.size(), signal.size()));
  if (!(fraction > 0.0 && fraction < 1.0))
    throw ArgumentError(fmt::format("settling_time: fraction must be in (0, 1), got {}", fraction));
  if (t.empty()) return std::numeric_limits<double>::quiet_NaN();
  double peak = 0.0;
  for (double s : signal) peak = std::max(peak, std::abs(s));
  double settled = t.front();
  for (std::size_t i = 0; i < t.size(); ++i)
    if (std::abs(signal[i]) > fraction * peak) settled = t[i];
  return settled;
}

}  // namespace hysim
