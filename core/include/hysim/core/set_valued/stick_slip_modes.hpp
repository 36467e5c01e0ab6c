#pragma once
// The three modes and six transitions of a stick/slip automaton (stick_slip_automaton.hpp gives
// the mathematics), written once for every description that has one: a Lur'e plant
// (make_stick_slip_automaton) and the Lur'e observer (lure_observer_automaton), whose v_hat and
// required multiplier read the input (u, y, ydot). What differs between them is supplied by a
// StickSlipParts type; everything else — mode and transition names, guards, the projection onto
// v = s, the invariants that give the initial mode — is here:
//
//   p.v(x, u)                    v = H x + D u
//   p.free_flow(x, u, xdot)      xdot = the flow without the multiplier (A x + B u)
//   p.required_multiplier(x, u)  lambda_req: the multiplier that keeps v constant
//   p.G, p.HG                    the multiplier's column (G.col(0)) and H G > 0
//   p.point                      s, rho(s) = [lo, hi] and the map (its branches and region names)
//   optional p.stick_flow(x, u, xdot)   the stick flow (default: free flow - G lambda_req)
//   optional p.free_jacobian(J), p.subtract_branch_slope(slope, J), p.stick_jacobian(J)
//                                the flows' Jacobians (absent: solvers use difference quotients)
//
// Each part is called through a shared_ptr<const P> captured by the closures, so the arithmetic
// is the part's own, inlined: a plant whose stick flow is a projector keeps it.
//
//   auto parts = std::make_shared<const MyParts>(...);
//   HybridAutomaton::Builder builder(n, m);
//   add_stick_slip_modes(builder, parts);
//   HybridAutomaton ha = builder.build();   // modes "slip+", "stick", "slip-"
#include <algorithm>
#include <concepts>
#include <memory>
#include <string>
#include <string_view>
#include <utility>

#include "hysim/core/hybrid_automaton.hpp"
#include "hysim/core/set_valued/diagonal_map.hpp"
#include "hysim/core/set_valued/scalar_set_valued_map.hpp"

namespace hysim {

/// The one set-valued point s of a stick/slip map and its bounded set rho(s) = [lo, hi].
struct StickSlipPoint {
  /// The stick/slip map, shared with the closures of the modes (its branches, slopes and region names).
  std::shared_ptr<const ScalarSetValuedMap> map;
  /// The map's only set-valued point (v = s in stick).
  double s = 0.0, lo = 0.0, hi = 0.0;
  /// \var lo
  /// Lower end of rho(s) (finite): the multiplier at which stick breaks into slip-.
  /// \var hi
  /// Upper end of rho(s) (finite): the multiplier at which stick breaks into slip+.

  /// Regions of the map (ScalarSetValuedMap::region): slip- below s, stick at s, slip+ above.
  static constexpr int slip_minus = 0, stick = 1, slip_plus = 2;
  /// \var stick
  /// Region of the point s itself (the stick mode).
  /// \var slip_plus
  /// Region of the branch above s (the slip+ mode).

  /// The branch above s, continued by its limit hi at and below s (and symmetrically below s):
  /// continuous, so a guard crossing slightly beyond s is located smoothly.
  double upper_branch(double v) const { return v > s ? map->value(v).lower : hi; }
  /// The branch below s, continued by its limit lo at and above s (the slip- flow's multiplier).
  double lower_branch(double v) const { return v < s ? map->value(v).lower : lo; }
};

/// The point of `map`, checked: ModelError, starting with `who` and ending with `advice` (if not
/// empty), if the map is null, has no or several set-valued points, or an unbounded set there.
StickSlipPoint stick_slip_point(std::shared_ptr<const ScalarSetValuedMap> map, std::string_view who,
                                std::string_view advice = {});

/// What add_stick_slip_modes() needs of a description: v, the required multiplier, the free flow, G, H G and the point.
template <class P>
concept StickSlipParts = requires(const P& p, ConstVectorRef x, ConstVectorRef u, VectorRef xdot) {
  { p.v(x, u) } -> std::convertible_to<double>;
  { p.required_multiplier(x, u) } -> std::convertible_to<double>;
  p.free_flow(x, u, xdot);
  { p.G.col(0) };
  { p.HG } -> std::convertible_to<double>;
  { p.point } -> std::convertible_to<const StickSlipPoint&>;
};

/// The optional Jacobian parts of a StickSlipParts type; without them solvers use difference quotients.
template <class P>
concept StickSlipJacobians = requires(const P& p, double slope, MatrixRef J) {
  p.free_jacobian(J);
  p.subtract_branch_slope(slope, J);
  p.stick_jacobian(J);
};

/// Adds the modes slip+, stick, slip- (named by the map's region_name) and the six transitions
/// (named as DiagonalMap::event_label names a change of the map's region) to `builder`.
template <StickSlipParts P>
void add_stick_slip_modes(HybridAutomaton::Builder& builder, std::shared_ptr<const P> d) {
  const StickSlipPoint& point = d->point;
  const ScalarSetValuedMap& map = *point.map;
  const std::string slip_plus = map.region_name(StickSlipPoint::slip_plus), stick = map.region_name(StickSlipPoint::stick),
                    slip_minus = map.region_name(StickSlipPoint::slip_minus);
  const DiagonalMap names(point.map);
  const auto label = [&names](int from, int to) { return names.event_label(0, from, to); };

  Mode plus{.name = slip_plus,
            .flow = [d](double, ConstVectorRef x, ConstVectorRef u, VectorRef xdot) {
              d->free_flow(x, u, xdot);
              xdot -= d->G.col(0) * d->point.upper_branch(d->v(x, u));
            },
            .invariant = [d](double, ConstVectorRef x, ConstVectorRef u, VectorRef c) { c[0] = d->v(x, u) - d->point.s; },
            .invariant_dim = 1};
  // v = s, and the multiplier that holds it inside rho(s) = [lo, hi]
  Mode stuck{.name = stick,
             .invariant = [d](double, ConstVectorRef x, ConstVectorRef u, VectorRef c) {
               const double v = d->v(x, u), lambda = d->required_multiplier(x, u);
               c[0] = v - d->point.s;
               c[1] = d->point.s - v;
               c[2] = d->point.hi - lambda;
               c[3] = lambda - d->point.lo;
             },
             .invariant_dim = 4};
  if constexpr (requires(ConstVectorRef x, ConstVectorRef u, VectorRef xdot) { d->stick_flow(x, u, xdot); }) {
    stuck.flow = [d](double, ConstVectorRef x, ConstVectorRef u, VectorRef xdot) { d->stick_flow(x, u, xdot); };
  } else {
    stuck.flow = [d](double, ConstVectorRef x, ConstVectorRef u, VectorRef xdot) {
      const double w = d->required_multiplier(x, u);
      d->free_flow(x, u, xdot);
      xdot -= d->G.col(0) * w;
    };
  }
  Mode minus{.name = slip_minus,
             .flow = [d](double, ConstVectorRef x, ConstVectorRef u, VectorRef xdot) {
               d->free_flow(x, u, xdot);
               xdot -= d->G.col(0) * d->point.lower_branch(d->v(x, u));
             },
             .invariant = [d](double, ConstVectorRef x, ConstVectorRef u, VectorRef c) { c[0] = d->point.s - d->v(x, u); },
             .invariant_dim = 1};
  if constexpr (StickSlipJacobians<P>) {
    plus.jacobian = [d](double, ConstVectorRef x, ConstVectorRef u, MatrixRef J) {
      const double v = d->v(x, u);
      d->free_jacobian(J);
      if (v > d->point.s) d->subtract_branch_slope(d->point.map->branch_slope(v), J);
    };
    stuck.jacobian = [d](double, ConstVectorRef, ConstVectorRef, MatrixRef J) { d->stick_jacobian(J); };
    minus.jacobian = [d](double, ConstVectorRef x, ConstVectorRef u, MatrixRef J) {
      const double v = d->v(x, u);
      d->free_jacobian(J);
      if (v < d->point.s) d->subtract_branch_slope(d->point.map->branch_slope(v), J);
    };
  }
  builder.add_mode(std::move(plus));
  builder.add_mode(std::move(stuck));
  builder.add_mode(std::move(minus));

  // Entering stick projects x along G onto v = s, so the stuck velocity is exact from the jump on.
  const ResetMap project_onto_stick = [d](double, ConstVectorRef x_minus, ConstVectorRef u, VectorRef x_plus) {
    x_plus = x_minus - d->G.col(0) * ((d->v(x_minus, u) - d->point.s) / d->HG);
  };
  const auto guard = [d](auto g_of) {
    return [d, g_of](double, ConstVectorRef x, ConstVectorRef u, VectorRef g) {
      g[0] = g_of(d->v(x, u) - d->point.s, d->required_multiplier(x, u));
    };
  };
  const double lo = point.lo, hi = point.hi;
  constexpr int P_ = StickSlipPoint::slip_plus, S_ = StickSlipPoint::stick, M_ = StickSlipPoint::slip_minus;
  builder.add_transition({.name = label(P_, S_), .from = slip_plus, .to = stick,
                          .guard = guard([lo](double dv, double lambda) { return std::max(dv, lo - lambda); }),
                          .direction = CrossingDirection::falling, .reset = project_onto_stick});
  builder.add_transition({.name = label(P_, M_), .from = slip_plus, .to = slip_minus,
                          .guard = guard([lo](double dv, double lambda) { return std::max(dv, lambda - lo); }),
                          .direction = CrossingDirection::falling});
  builder.add_transition({.name = label(M_, S_), .from = slip_minus, .to = stick,
                          .guard = guard([hi](double dv, double lambda) { return std::max(-dv, lambda - hi); }),
                          .direction = CrossingDirection::falling, .reset = project_onto_stick});
  builder.add_transition({.name = label(M_, P_), .from = slip_minus, .to = slip_plus,
                          .guard = guard([hi](double dv, double lambda) { return std::max(-dv, hi - lambda); }),
                          .direction = CrossingDirection::falling});
  builder.add_transition({.name = label(S_, P_), .from = stick, .to = slip_plus,
                          .guard = guard([hi](double, double lambda) { return lambda - hi; }),
                          .direction = CrossingDirection::rising});
  builder.add_transition({.name = label(S_, M_), .from = stick, .to = slip_minus,
                          .guard = guard([lo](double, double lambda) { return lambda - lo; }),
                          .direction = CrossingDirection::falling});
}

}  // namespace hysim
