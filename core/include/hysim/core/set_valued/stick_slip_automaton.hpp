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
// The automaton has input_dim() == 0: the input signal u(t) is captured at build time (guards see
// no input otherwise). It assumes D u(t) is constant in time (true for D = 0 or a constant u), since
// lambda_req ignores d(Du)/dt.
//
//   HybridAutomaton ha = make_stick_slip_automaton(belt.system, belt.map.component_ptr(0), constant_input(belt.u));
//   Context ctx = ha.make_context("stick", x0);
//   simulate_event_driven(ha, ctx, options, arc);
#include <memory>

#include "hysim/core/constant_input.hpp"
#include "hysim/core/context.hpp"
#include "hysim/core/hybrid_automaton.hpp"
#include "hysim/core/lure_system.hpp"
#include "hysim/core/set_valued/scalar_set_valued_map.hpp"

namespace hysim {

/// Throws ModelError if the system is invalid, l != 1, rho does not have exactly one set-valued
/// point with a bounded set, or H G <= 0 (the multiplier must act against v for stick to exist).
HybridAutomaton make_stick_slip_automaton(const LureSystem& system, std::shared_ptr<const ScalarSetValuedMap> rho,
                                          InputSignal input = {});

/// The mode a state starts in: stick if v = s exactly (|v - s| <= tolerance) and lambda_req inside
/// rho(s), otherwise the slip mode on v's side (at v = s with lambda_req outside: the side it leaves to).
std::string stick_slip_initial_mode(const LureSystem& system, const ScalarSetValuedMap& rho, const Vector& x0,
                                    const Vector& u0, double tolerance = 0.0);

}  // namespace hysim
