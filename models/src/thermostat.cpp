#include "hysim/models/thermostat.hpp"

#include <fmt/format.h>

#include <cmath>

#include "hysim/core/errors.hpp"

namespace hysim::models {

HybridAutomaton thermostat(const ThermostatParameters& p) {
  if (!(p.rate > 0.0)) throw ModelError(fmt::format("thermostat: rate must be > 0, got {}", p.rate));
  if (!(p.ambient < p.switch_on && p.switch_on < p.switch_off && p.switch_off < p.heater))
    throw ModelError(fmt::format(
        "thermostat: need ambient < switch_on < switch_off < heater, got {} < {} < {} < {}", p.ambient, p.switch_on,
        p.switch_off, p.heater));
  HybridAutomaton::Builder b(/*state_dim=*/1);
  // The heater is on at most up to switch_off and off at least down to switch_on: the invariants
  // let make_context(x0) pick the mode outside the hysteresis band, where only one is possible;
  // inside it both hold, and the caller names the mode.
  b.add_mode({.name = "heating",
              .flow = [p](double, ConstVectorRef x, ConstVectorRef, VectorRef dx) { dx[0] = p.rate * (p.heater - x[0]); },
              .invariant = [p](double, ConstVectorRef x, ConstVectorRef, VectorRef c) { c[0] = p.switch_off - x[0]; },
              .invariant_dim = 1});
  b.add_mode({.name = "cooling",
              .flow = [p](double, ConstVectorRef x, ConstVectorRef, VectorRef dx) { dx[0] = p.rate * (p.ambient - x[0]); },
              .invariant = [p](double, ConstVectorRef x, ConstVectorRef, VectorRef c) { c[0] = x[0] - p.switch_on; },
              .invariant_dim = 1});
  b.add_transition({.name = "too_warm", .from = "heating", .to = "cooling",
                    .guard = [p](double, ConstVectorRef x, ConstVectorRef, VectorRef g) { g[0] = x[0] - p.switch_off; },
                    .direction = CrossingDirection::rising});
  b.add_transition({.name = "too_cold", .from = "cooling", .to = "heating",
                    .guard = [p](double, ConstVectorRef x, ConstVectorRef, VectorRef g) { g[0] = x[0] - p.switch_on; },
                    .direction = CrossingDirection::falling});
  return b.build();
}

double thermostat_period(const ThermostatParameters& p) {
  return std::log((p.heater - p.switch_on) / (p.heater - p.switch_off)) / p.rate +
         std::log((p.switch_off - p.ambient) / (p.switch_on - p.ambient)) / p.rate;
}

}  // namespace hysim::models
