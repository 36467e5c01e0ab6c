#pragma once
// A plant that differs from the observer's model: each named parameter scaled by (1 + d / 100),
// d drawn per parameter from its own seeded stream (stream_seed(seed, name)), so the draw of
// one parameter does not change when others are added or removed.
//
//   using P = hysim::models::RotorParameters;
//   PerturbationReport report;
//   P plant = perturb(P{}, {{"J_l", &P::J_l, 5.0}, {"T_sl", &P::T_sl, 10.0}}, seed,
//                     Deviation::uniform, &report);
//   std::cerr << report.text();   // J_l: -3.21 % (bound 5 %), T_sl: +7.90 % (bound 10 %)
// Matrix members (the beam's M_r, K_r, B_r) are scaled as a whole:
//   {"K_r", &PaperBeam::K_r, 2.0}
#include <cstdint>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "hysim/core/types.hpp"

namespace hysim::experiments {

/// How a parameter's deviation d is drawn within its bound.
enum class Deviation {
  uniform,  ///< d uniform in [-percent, +percent]
  extreme,  ///< d = +percent or -percent, the sign drawn (the worst case of a bound)
};

/// The relative deviation d (in percent) of parameter `name`; ArgumentError unless
/// 0 <= percent < 100 (a parameter never changes sign).
double draw_deviation_percent(std::uint64_t seed, std::string_view name, double percent, Deviation how);

/// One parameter as perturb() changed it.
struct PerturbedParameter {
  std::string name;                ///< the parameter's name, as in its ParameterBound
  double bound_percent = 0.0;      ///< the bound |d| <= bound_percent it was drawn under
  double deviation_percent = 0.0;  ///< what was applied
};

/// What perturb() applied, one entry per listed parameter in the order of the bounds.
struct PerturbationReport {
  std::vector<PerturbedParameter> parameters;  ///< in the order the bounds were listed
  /// One line per parameter, "name: +1.23 % (bound 5 %)".
  std::string text() const;
};

/// Which member of Params to perturb, by how many percent at most.
template <class Params>
struct ParameterBound {
  std::string name;    ///< names the parameter in the report and its random stream (stream_seed(seed, name))
  std::variant<double Params::*, Matrix Params::*> member;  ///< the member scaled: a number, or a matrix as a whole
  double percent = 0.0;  ///< the bound on |d| in percent, 0 <= percent < 100
};

/// A copy of `nominal` with every listed member scaled; a name listed twice is an ArgumentError.
template <class Params>
Params perturb(const Params& nominal, const std::vector<ParameterBound<Params>>& bounds, std::uint64_t seed,
               Deviation how, PerturbationReport* report = nullptr);

namespace detail {
/// perturb()'s check: ArgumentError naming the first parameter listed twice.
void check_unique_names(const std::vector<std::string>& names);
}

template <class Params>
Params perturb(const Params& nominal, const std::vector<ParameterBound<Params>>& bounds, std::uint64_t seed,
               Deviation how, PerturbationReport* report) {
  std::vector<std::string> names;
  for (const auto& b : bounds) names.push_back(b.name);
  detail::check_unique_names(names);
  Params out = nominal;
  PerturbationReport local;
  for (const auto& b : bounds) {
    const double d = draw_deviation_percent(seed, b.name, b.percent, how);
    const double factor = 1.0 + d / 100.0;
    std::visit([&](auto member) { out.*member = (out.*member) * factor; }, b.member);
    local.parameters.push_back({b.name, b.percent, d});
  }
  if (report) *report = std::move(local);
  return out;
}

}  // namespace hysim::experiments
