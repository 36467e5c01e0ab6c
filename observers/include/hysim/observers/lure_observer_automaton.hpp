#pragma once
// The Lur'e observer (10) for the event-driven paradigm: an automaton with input (u, y, ydot),
// m + 2 p entries, output xhat, to be coupled (couple()) after the plant's stick/slip automaton.
//
// What is supported, by the map rho of the observer:
//  - single-valued (no set-valued point in any component, e.g. Saturation, DeadZone, any l):
//    one mode "observer", the ODE xhat' = (A - L C) xhat + [B L] (u, y) - G rho(v_hat);
//  - l = 1 with exactly one set-valued point s and a bounded set rho(s) = [lo, hi] (dry friction,
//    after loop transformation): the modes "slip+", "stick", "slip-" of v_hat = (H - K C) xhat +
//    D u + K y, built by the same add_stick_slip_modes() as make_stick_slip_automaton() builds a
//    plant's (stick_slip_modes.hpp). In stick, v_hat is held at s by the multiplier
//        w_req = ((H - K C) xhat' _free + K ydot) / ((H - K C) G),
//    which is why the input carries ydot = C xdot of the plant (it is not used when K = 0);
//    couple_lure_plant_and_observer() supplies it from the plant's own flow. D u must be
//    constant in time (as for the plant's automaton). Entering stick projects xhat along G onto
//    v_hat = s; the transition names are those of the plant's automaton ("slip+->stick", ...).
//    The modes declare their regions as invariants (v_hat >= s, v_hat = s with w_req in rho(s),
//    v_hat <= s), so make_context picks the initial mode from (xhat0, u, y, ydot) by the plant's
//    rule, and in a coupled product from the plant's state too.
// Everything else (l > 1 with a set-valued component, several set-valued points, an unbounded
// set, (H - K C) G <= 0) is refused with a ModelError that says so: use plant_and_observer()
// with the Moreau stepper, or SampledLureObserver, which handle any maximal monotone map.
//
//   LureObserver observer(loop.inclusion, L, K);
//   HybridAutomaton plant = make_stick_slip_automaton(rotor.inclusion());   // u from the context
//   CoupledAutomaton both = couple_lure_plant_and_observer(plant, observer);   // modes "stick|slip+", ...
//   Context ctx = both.automaton.make_context(z0, 0.0, constant_input(u));   // modes of plant and observer from z0

#include "hysim/core/coupling.hpp"
#include "hysim/core/hybrid_automaton.hpp"
#include "hysim/observers/lure_observer.hpp"

namespace hysim {

/// Throws ModelError for the unsupported cases listed above, naming the reason.
HybridAutomaton lure_observer_automaton(const LureObserver& observer);

/// The plant automaton (state x, output y = C x with p = observer's p; any input) followed by the
/// observer automaton, wired (u, y, ydot) with u the external input (m entries) and ydot = C f_q(x)
/// from the plant's active mode's flow. Throws ModelError if the plant's state or output dimension
/// differs from the observer's n or p. The layout names the parts "plant" and "observer".
CoupledAutomaton couple_lure_plant_and_observer(const HybridAutomaton& plant, const LureObserver& observer);

}  // namespace hysim
