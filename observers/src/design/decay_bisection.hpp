#pragma once
// The max_decay objective of both observer designs: the largest alpha (in balanced time units) for
// which the LMIs with mu I replaced by alpha P are feasible. Feasibility is monotone in alpha, so
// alpha is bracketed by growing it fourfold, then bisected geometrically to 0.1 %.
#include <fmt/format.h>

#include <cmath>
#include <utility>

#include "hysim/observers/observer_design.hpp"

namespace hysim::detail {

/// `attempt(alpha_balanced)` solves the feasibility problem and returns a design; `omega` converts
/// balanced rates to 1/s for the message.
template <class Design, class Attempt>
Design maximise_decay_by_bisection(Attempt&& attempt, double omega) {
  double total_time = 0.0;
  int solves = 0;
  auto solve = [&](double alpha) {
    Design d = attempt(alpha);
    total_time += d.solve_time_s;
    ++solves;
    return d;
  };
  Design best = solve(0.0);
  if (!best.ok()) {
    best.solve_time_s = total_time;
    return best;
  }
  double lo = 0.0, hi = 1.0;
  for (int k = 0; k < 40; ++k, hi *= 4.0) {
    Design d = solve(hi);
    if (!d.ok()) break;
    best = std::move(d);
    lo = hi;
  }
  while (hi - lo > 1e-3 * hi && solves < 80) {
    const double mid = lo > 0.0 ? std::sqrt(lo * hi) : 0.5 * hi;
    if (lo == 0.0 && hi < 1e-12) break;
    Design d = solve(mid);
    if (d.ok()) {
      best = std::move(d);
      lo = mid;
    } else {
      hi = mid;
    }
  }
  best.objective = DesignObjective::max_decay;
  best.solve_time_s = total_time;
  best.message += fmt::format(" (bisection over alpha: {} SDP solves, alpha in [{:.6g}, {:.6g}] 1/s)", solves,
                              lo * omega, hi * omega);
  return best;
}

}  // namespace hysim::detail
