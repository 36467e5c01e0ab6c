#include "hysim/experiments/parameter_perturbation.hpp"

#include <fmt/format.h>

#include <cmath>

#include "hysim/core/errors.hpp"
#include "hysim/experiments/seeding.hpp"

namespace hysim::experiments {

double draw_deviation_percent(std::uint64_t seed, std::string_view name, double percent, Deviation how) {
  if (!(std::isfinite(percent) && percent >= 0.0 && percent < 100.0)) {
    throw ArgumentError(fmt::format("perturbation of '{}': {} % is not in [0, 100)", name, percent));
  }
  GaussianStream stream(stream_seed(seed, name));
  const double u = stream.uniform();  // [0, 1)
  return how == Deviation::uniform ? percent * (2.0 * u - 1.0) : (u < 0.5 ? -percent : percent);
}

std::string PerturbationReport::text() const {
  std::string out;
  for (const PerturbedParameter& p : parameters) {
    out += fmt::format("{}: {:+.3f} % (bound {} %)\n", p.name, p.deviation_percent, p.bound_percent);
  }
  return out;
}

namespace detail {
void check_unique_names(const std::vector<std::string>& names) {
  for (std::size_t i = 0; i < names.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      if (names[i] == names[j]) {
        throw ArgumentError(fmt::format("perturbation: parameter '{}' is listed twice", names[i]));
      }
    }
  }
}
}  // namespace detail

}  // namespace hysim::experiments
