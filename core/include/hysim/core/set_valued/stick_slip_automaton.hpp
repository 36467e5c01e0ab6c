#pragma once
// From a Lur'e inclusion  xdot in A x + B u(t) - G rho(H x + D u)  with a scalar rho (l = 1) that is
// set-valued at exactly one point s (dry friction: s = 0, rho(0) = [lo, hi]), build the hybrid
// automaton with an exact stick mode, for an event-driven solver:
//
//   v = H x + D u,   lambda_req(x) = H (A x + B u) / (H G)   (the multiplier that keeps v constant)
//
//   slip+ : xdot = A x + B u - G rho_+(v)       rho_+ the branch above s (continued by hi below s)
//   slip- : xdot = A x + B u - G rho_-(v)       rho_- the branch below s (continued by lo above s)
//   stick : xdot = A x + B u - G lambda_req(x)  v stays at s; the multiplier is monitored
//
//   slip+ -> stick : v falls to s while lambda_req >= lo   guard max(v - s, lo - lambda_req), falling
//   slip+ -> slip- : v falls to s while lambda_req <  lo   guard max(v - s, lambda_req - lo), falling
//   slip- -> stick : v rises to s while lambda_req <= hi   guard max(s - v, lambda_req - hi), falling
//   slip- -> slip+ : v rises to s while lambda_req >  hi   guard max(s - v, hi - lambda_req), falling
//   stick -> slip+ : lambda_req rises above hi             guard lambda_req - hi, rising
//   stick -> slip- : lambda_req falls below lo             guard lambda_req - lo, falling
//
// Entering stick projects x along G onto v = s (x+ = x - G (v - s)/(H G)), so the stuck velocity is
// exact from the jump on. The transition names ("slip+->stick", ...) are the labels the Moreau
// stepper uses for its phase changes, so the event logs of both paradigms can be compared.
//
// The modes declare their regions as invariants: slip+ v - s >= 0, slip- s - v >= 0, stick
// v = s and lo <= lambda_req <= hi. So make_context(x0, t0, input) picks the mode from the state
// by the initial-phase rule every paradigm shares (ScalarSetValuedMap::initial_region: on v = s,
// stick if lambda_req is inside rho(s), else the slip side the flow moves into), and a context
// started in stick with v != s, or with a multiplier outside rho(s), is refused.
//
// The modes, guards, reset and invariants are add_stick_slip_modes() (stick_slip_modes.hpp), the
// one builder the Lur'e observer's automaton uses too; this file supplies the plant's v, free
// flow, lambda_req, stick projector and Jacobians.
//
// The input is the context's: input_dim() == m, and flows and guards read u(t) from their
// arguments, so lambda_req follows a time-varying input. lambda_req ignores d(D u)/dt, so a
// feedthrough D != 0 needs a constant input (the input contract, input.hpp): the automaton is
// built with Builder::require_constant_input, and make_context and the event-driven solvers
// refuse any signal other than constant_input(u) or none with an ArgumentError.
//
//   HybridAutomaton ha = make_stick_slip_automaton(belt.inclusion);   // belt: D = -1
//   Context ctx = ha.make_context(belt.x0, 0.0, belt.input);   // mode from the state
//   simulate_event_driven(ha, ctx, options, arc);
#include "hysim/core/context.hpp"
#include "hysim/core/hybrid_automaton.hpp"
#include "hysim/core/lure_inclusion.hpp"

namespace hysim {

/// Throws ModelError as inclusion.validate() does, and if the map has more than one component
/// (use ContactEventDriven for l > 1), its component does not have exactly one set-valued point
/// with a bounded set, or H G <= 0 (the multiplier must act against v for stick to exist). With
/// D != 0 the automaton needs a constant input (HybridAutomaton::constant_input_reason).
HybridAutomaton make_stick_slip_automaton(const LureInclusion& inclusion);

}  // namespace hysim
