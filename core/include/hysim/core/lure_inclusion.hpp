#pragma once
// A Lur'e inclusion: the one description of
//
//   xdot in A x + B u(t) - G rho(H x + D u),   y = C x,
//
// that every paradigm converts — the Moreau stepper (make_moreau_state, MoreauStepper,
// simulate_moreau), the stick/slip automaton (make_stick_slip_automaton), the per-contact
// event-driven solver (ContactEventDriven), the loop transformation (loop_transform) and the
// Lur'e observer (LureObserver) all take a LureInclusion and call validate() once.
//
//   LureInclusion relay{.system = relay_system, .map = SignMap(-1, 1)};   // l = 1
//   relay.validate();      // throws ModelError("LureInclusion: the map has 2 components but ...")
//   MoreauState s = make_moreau_state(relay, x0);
//
// validate() checks what makes the pair an inclusion at all: the system (LureSystem::validate:
// dimensions, NaN/Inf, rank of G) and one map component per column of G. What only some
// paradigms need is theirs to refuse: a monotone map (require_monotone, monotonicity.hpp; a
// Stribeck law is not monotone until loop-transformed), bounded set values and H G > 0 for a
// stuck phase (the stick/slip automaton, ContactEventDriven), a multiplier that opposes v for the
// step size used (the Moreau step).
#include "hysim/core/lure_system.hpp"
#include "hysim/core/set_valued/diagonal_map.hpp"

namespace hysim {

/// A Lur'e inclusion xdot in A x + B u - G rho(H x + D u): its linear part and its set-valued map, which every paradigm converts.
struct LureInclusion {
  LureSystem system = {};  ///< the linear part: A, B, C, G, H and the feedthrough D
  DiagonalMap map = {};  ///< rho = rho_1 x ... x rho_l, one component per column of G

  /// n, the system's state dimension.
  int state_dim() const { return system.state_dim(); }
  /// m, the system's input dimension.
  int input_dim() const { return system.input_dim(); }
  /// p, the system's output dimension.
  int output_dim() const { return system.output_dim(); }
  /// l, the number of multipliers: columns of G, and components the map must have.
  int multiplier_dim() const { return system.multiplier_dim(); }

  /// Throws ModelError naming the first problem: the system's own (LureSystem::validate, whose
  /// messages start "LureSystem:"), an empty map, or a map whose dimension is not the system's l.
  void validate() const;
};

}  // namespace hysim
