#pragma once
// Event-driven simulation (CVODE with root-finding) of a LinearMechanicalSystem with impacts:
// the event-driven counterpart of the Moreau–Jean stepper (moreau_jean.hpp), with impacts as
// jumps, persistent contacts as per-contact phases, and the accumulation of impacts (Zeno)
// completed rather than stopped at.
//
//   EventDrivenOptions options;  options.t_end = 12.0;
//   ImpactEventDriven solver(ball.system, options);                // checks model and options once
//   ImpactState s = solver.make_state(ball.q0, ball.v0);
//   HybridArc arc;
//   EventDrivenSummary summary = solver.run(s, arc);
//   solver.accumulations();                                        // t_inf of each completed Zeno
//
// Flow, with C the contacts in the phase "contact" (held, g_C = 0 and U_C = 0):
//   q' = v,   M v' = f0 + F u - C v - K q + W_C lambda_C,   W_C^T v' = 0
// so lambda_C = -(W_C^T M^{-1} W_C)^{-1} W_C^T a_free, a_free = M^{-1}(f0 + F u - C v - K q).
// Root functions, one per contact (a fixed layout): a free contact's gap g_i (falling), a held
// contact's force lambda_i (falling).
//
// Events, at a root or a Zeno completion:
//   impact: a free contact's gap reaches 0 with U_i < 0. The impact problem takes every contact
//     at g = 0 that is held or approaching, and solves Newton's law on all of them at once,
//     0 <= U+ + e U-  ⊥  P >= 0,  U+ = U- + W^T M^{-1} W P   (LcpSolver: simultaneous impacts are
//     one problem). v+ = v- + M^{-1} W P. A contact that leaves with U+ > 0 is free again: the
//     event "impact" ("<contact>:impact" for more than one contact), x- and x+ the states before
//     and after. One that ends with U+ = 0 is a candidate to stay.
//   phase changes: the candidates, and the held contacts when a force reaches 0, are sorted by the
//     contact problem at the acceleration level, 0 <= W^T v'  ⊥  lambda >= 0: lambda_i > 0 holds
//     contact i ("free->contact"), lambda_i = 0 releases it ("contact->free"). A contact along one
//     coordinate that is held has that coordinate put on the gap exactly, q_j = -g0_i / w_ij, and
//     its velocity v_j = 0: a resting ball is at h = 0, v = 0 exactly.
//   Zeno completion: when the impacts of one contact accumulate geometrically, each triple of
//     successive impacts t_{k-2}, t_{k-1}, t_k predicts the accumulation time
//     t_inf = t_k + (t_k - t_{k-1}) rho / (1 - rho),  rho = (t_k - t_{k-1}) / (t_{k-1} - t_{k-2}) < 1.
//     The estimate is checked: the predictions of the last ImpactOptions::zeno_impacts impacts
//     must agree to zeno_time_tolerance (relative to max(1, |t_inf|)), and the approach speeds
//     must decay with the same ratio (to 1e-3). The spread of the predictions is reported; the
//     estimate is as good as the impact times it comes from, so it follows CVODE's tolerances
//     (measured on the ball, e = 0.8: t_inf off by 7e-7 at the default rtol 1e-8, atol 1e-10, with a
//     spread of 4e-7; by 2e-10 at rtol 1e-10, atol 1e-14; e = 0.9: 7e-10). It is used only when
//     the free motion pushes the contact in (a_n = -w_i^T a_free > 0) and the first bounce it
//     would skip, (rho U_k)^2 / (2 a_n), is at most zeno_skip_height: the skipped motion is that
//     small, and the accumulation record says how small. Then the state is projected onto U_i = 0
//     and integrated with the contact held to t_inf, where the event "free->contact" is recorded;
//     no samples are written inside (t_k, t_inf), whose bounces were not simulated. For the ball
//     the state after t_inf is h = 0, v = 0 exactly. accumulations() reports each one (t_inf, the
//     impacts before it, rho, the skipped height). ImpactOptions::complete_zeno = false stops the
//     run instead (Termination::zeno), as simulate_event_driven does on the bouncing-ball automaton.
//
// Zeno stops still apply (EventDrivenOptions::zeno_events within zeno_window): an accumulation
// that is not geometric, or not of one contact, ends the run with a message.
//
// In-step scan: a gap or a held force can dip below zero and come back within one CVODE step
// (a short lift, a light touch), which leaves no sign change at the step ends for CVODE to see.
// Each step's dense output is sampled at interior_guard_checks points (unset: 4; 0: none) and the
// first falling crossing is located by bisection on it and handled as a root
// (EventDrivenSummary::interior_crossings counts them). A dip shorter than the spacing of the
// samples can still be missed: bound max_step, or declare the input's time scale.
//
// Options carried out as by ContactEventDriven: t_end, method, rtol, atol, max_step, max_steps,
// max_jumps, output_interval / output_times, record_every_step, progress, zeno_events /
// zeno_window, and interior_guard_checks (above). Refused at construction: event_time_tolerance
// > 0, guard_zero_band and invariant_tolerance other than their defaults.
//
// Allocation: the step loop (RHS, roots, Jacobian, impacts, releases, restarts) allocates nothing
// once the solver has run, except the first use of a mode or label in an arc, the arc's own growth
// (reserve it, for an arc of the system's state dimension), an event after which contacts are
// held (their operators are formed again, small matrices), a Zeno completion and the message of a
// stop other than at t_end (tests/mechanics/impact_allocation_test.cpp: held at the start, then
// impacts only).
//
// Errors: ModelError for an invalid system (LinearMechanicalSystem::validate); ArgumentError for
// refused options, a state of the wrong size, non-finite or penetrating (make_state). A contact
// problem that fails (LcpSolver status other than solved) ends the run with
// Termination::solver_failure and a message naming the time and the contacts.
#include <memory>
#include <vector>

#include "hysim/core/hybrid_arc.hpp"
#include "hysim/core/input.hpp"
#include "hysim/core/mechanics/contact_phase.hpp"
#include "hysim/core/mechanics/linear_mechanical_system.hpp"
#include "hysim/solvers/event_driven.hpp"

namespace hysim {

/// Settings of ImpactEventDriven beyond EventDrivenOptions: Zeno completion and the limit on held contacts.
struct ImpactOptions {
  bool complete_zeno = true;          ///< false: stop at an accumulation (Termination::zeno)
  int zeno_impacts = 6;               ///< impacts of one contact whose predictions of t_inf must agree, >= 4
  double zeno_time_tolerance = 1e-6;  ///< how well (relative to max(1, |t_inf|)), in (0, 1e-2)
  /// The highest bounce a completion may skip, in the gaps' unit (1e-5: 10 um for a model in m);
  /// 0 never completes.
  double zeno_skip_height = 1e-5;
  /// Stop (Termination::contact_limit) once more than this many contacts are held at once; 0: no
  /// limit. A run with many persistent contacts is cheaper by Moreau–Jean: the hybrid strategy
  /// hands it over there.
  int max_held_contacts = 0;

  /// Empty string when valid, otherwise what is wrong (one line per problem).
  std::string validate() const;
};

/// The run-time state: positions, velocities and the phase of each contact.
struct ImpactState {
  double t = 0.0;  ///< the time of the state
  /// q: the positions, n entries.
  Vector q, v;  ///< v: the velocities, n entries
  std::vector<ContactPhase> phases;  ///< ContactPhase::contact: held
  int jump_index = 0;  ///< j of hybrid time: the arc's jump counter, one more after each event
  InputSignal input = {};  ///< u(t) for the term F u, writes system.input_dim() entries; empty: u = 0
  double input_time_scale = 0.0;  ///< input.hpp: when declared, CVODE's step is at most this

  Vector x() const;  ///< [q; v]
};

/// One completed accumulation of impacts.
struct ZenoAccumulation {
  int contact = 0;  ///< index of the contact whose impacts accumulated
  double t_inf = 0.0;        ///< the estimated accumulation time, where the contact is held from
  double t_last_impact = 0.0;  ///< t_k, the last simulated impact before t_inf
  long impacts = 0;          ///< impacts of this contact before t_inf
  double ratio = 0.0;        ///< rho, the ratio of successive intervals
  double skipped_height = 0.0;  ///< the first bounce that was not simulated: (rho U_k)^2 / (2 a_n)
  double spread = 0.0;          ///< max - min of the agreeing predictions of t_inf
};

/// The event-driven solver for a LinearMechanicalSystem with frictionless impacts: CVODE between events, Newton's law at
/// impacts, held contacts as phases and Zeno accumulations completed.
class ImpactEventDriven {
 public:
  /// Throws ModelError as system.validate(), ArgumentError for invalid options or a system with
  /// Coulomb friction (Moreau–Jean simulates friction; this solver does not).
  ImpactEventDriven(const LinearMechanicalSystem& system, EventDrivenOptions options, ImpactOptions impact_options = {});
  ~ImpactEventDriven();
  /// Moves the solver, CVODE's memory included; the moved-from solver holds none and may only be assigned to or destroyed.
  ImpactEventDriven(ImpactEventDriven&&) noexcept;
  /// Moves the solver, CVODE's memory included; the moved-from solver holds none and may only be assigned to or destroyed.
  ImpactEventDriven& operator=(ImpactEventDriven&&) noexcept;

  /// The state at (t0, q0, v0): a contact at g = 0 with U = 0 is held if the contact problem at
  /// the acceleration level gives it a positive force. Throws ArgumentError as make_moreau_jean_state.
  ImpactState make_state(const Vector& q0, const Vector& v0, double t0 = 0.0, InputSignal input = {},
                         double input_time_scale = 0.0) const;
  /// Runs the state to options.t_end, appending to the arc.
  EventDrivenSummary run(ImpactState& state, HybridArc& arc);
  /// The accumulations the last run completed.
  const std::vector<ZenoAccumulation>& accumulations() const;
  /// Impacts (rebounds) of the last run.
  long impacts() const;

  /// The solver's own copy of the system it was made for.
  const LinearMechanicalSystem& system() const;
  /// The options the solver was made with.
  const EventDrivenOptions& options() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace hysim
