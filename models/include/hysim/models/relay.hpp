#pragma once
// The relay inclusion  xdot in -a sign(x) + b,  |b| < a: from any x0 the state reaches 0 at
// t* = |x0| / (a - b sign(x0)) and stays there (stick, lambda = b/a inside [-1, 1]).
//
//   InclusionModel relay = relay_model({.a = 2.0, .b = 0.5, .x0 = 1.0});   // reaches 0 at t = 1/1.5
#include "hysim/models/inclusion_model.hpp"

namespace hysim::models {

/// Parameters of relay_model(): gain, drift and initial state of xdot in -a sign(x) + b.
struct RelayParameters {
  double a = 1.0;   ///< relay gain, > 0
  double b = 0.5;   ///< constant drift, |b| < a
  double x0 = 1.0;  ///< initial state x(0), finite
};

/// Lur'e form: A = 0, B = 1 (u = b), G = a, H = 1, rho = sign. Throws ModelError if a <= 0 or |b| >= a.
InclusionModel relay_model(const RelayParameters& parameters = {});

/// The time at which the state of relay_model(parameters) reaches 0.
double relay_arrival_time(const RelayParameters& parameters);

}  // namespace hysim::models
