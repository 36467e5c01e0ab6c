#pragma once
// A thermostat with hysteresis: temperature x, modes "heating" (xdot = a (T_heater - x)) and
// "cooling" (xdot = a (T_ambient - x)); it switches off when x rises through T_high and on when
// x falls through T_low. The periodic orbit has the period
//   T = (1/a) ln((T_heater - T_low)/(T_heater - T_high)) + (1/a) ln((T_high - T_ambient)/(T_low - T_ambient)).
// The invariants are x <= T_high (heating) and x >= T_low (cooling): make_context(x0) picks the
// mode outside the band [T_low, T_high] and at its ends; inside it both modes are possible (the
// hysteresis is memory the state does not hold), so name the mode there.
//
//   auto thermostat = hysim::models::thermostat({});
//   auto ctx = thermostat.make_context(hysim::Vector::Constant(1, 18.0));            // "heating"
//   auto warm = thermostat.make_context("cooling", hysim::Vector::Constant(1, 20.0));
#include "hysim/core/hybrid_automaton.hpp"

namespace hysim::models {

/// Parameters of thermostat(): the heating rate, the two target temperatures and the hysteresis band.
struct ThermostatParameters {
  double rate = 0.5;          ///< a, 1/s
  double heater = 30.0;       ///< temperature the heater drives towards
  double ambient = 10.0;      ///< temperature the room cools towards
  double switch_off = 22.0;   ///< T_high
  double switch_on = 18.0;    ///< T_low
};

/// The automaton (modes "heating" and "cooling"). Throws ModelError if rate <= 0 or unless
/// ambient < switch_on < switch_off < heater.
HybridAutomaton thermostat(const ThermostatParameters& parameters = {});
/// The analytic period of the limit cycle.
double thermostat_period(const ThermostatParameters& parameters);

}  // namespace hysim::models
