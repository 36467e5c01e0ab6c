#pragma once
// How both observer designs (PWL: mu, Lur'e: nu) pursue a DesignObjective, given how to solve
// their own LMIs once:
//  - max_decay: the largest alpha (in balanced time units) for which the LMIs with mu I replaced
//    by alpha P are feasible. Feasibility is monotone in alpha, so alpha is bracketed by growing it
//    fourfold, then bisected geometrically to 0.1 %.
//  - max_mu: one solve with the rate a variable.
//  - min_gain and feasibility: one solve at a fixed rate (min_gain without one: half of the
//    largest, found by a max_mu solve first). The solver's point is feasible only to its tolerance,
//    which the re-check in the original coordinates can see as a slightly smaller rate where the
//    rate's block is small against the others, so the rate is asked for with 2 % to spare and, if
//    the re-checked rate still falls short, again with more (four solves at most); a shortfall
//    that remains is said in the message.
#include <fmt/format.h>

#include <cmath>
#include <string_view>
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

/// The objectives other than max_decay. `solve_max_rate()` solves with the rate a variable;
/// `solve_at_rate(r)` with the rate fixed at r for `objective`; `rate_of(design)` is the rate its
/// re-checked certificate supports; `rate_name` ("mu", "nu") and `requested` (the options' rate,
/// 0 for min_gain: half of the largest) as the user gave them.
template <class Design, class SolveMaxRate, class SolveAtRate, class RateOf>
Design solve_for_rate_objective(DesignObjective objective, double requested, std::string_view rate_name,
                                SolveMaxRate&& solve_max_rate, SolveAtRate&& solve_at_rate, RateOf&& rate_of) {
  if (objective == DesignObjective::max_mu) return solve_max_rate();
  double spent_s = 0.0;
  if (objective == DesignObjective::min_gain && requested == 0.0) {
    Design fastest = solve_max_rate();
    if (!fastest.ok()) return fastest;
    requested = 0.5 * rate_of(fastest);
    spent_s = fastest.solve_time_s;
  }
  Design design;
  double spare = 1.02;
  for (int attempt = 0; attempt < 4; ++attempt) {
    design = solve_at_rate(requested * spare);
    spent_s += design.solve_time_s;
    if (!design.ok() || rate_of(design) >= requested || requested == 0.0) break;
    spare *= 1.5 * requested / rate_of(design);
  }
  design.solve_time_s = spent_s;
  if (design.ok() && rate_of(design) < requested)
    design.message += fmt::format(" (requested {} = {:.6g}; the certificate supports only {:.6g})", rate_name, requested,
                                  rate_of(design));
  return design;
}

}  // namespace hysim::detail
