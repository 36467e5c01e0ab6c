#pragma once
// Event-driven simulation (CVODE with root-finding) of a Lur'e inclusion with l set-valued
// contacts, one stick/slip phase per contact, composed on the fly:
//
//   xdot in A x + B u(t) - G rho(v),   v = H x + D u,   rho = rho_1 x ... x rho_l (a DiagonalMap),
//
// the event-driven counterpart of MoreauStepper for l > 1. The active "mode" is the vector of
// per-contact regions r_i = rho_i.region(v_i) (ScalarSetValuedMap::region: even = a branch,
// odd = a set-valued point). It is held as a vector and never enumerated (64 Coulomb contacts
// have 3^64 phase combinations); only the region vectors a run visits are named.
//
//   EventDrivenOptions options;  options.t_end = 10.0;  options.max_step = 0.05;
//   ContactEventDriven solver(chain.inclusion, options);           // checks model and options once
//   ContactState s = solver.make_state(x0, 0.0, forcing, 0.5);     // regions from the state; u = sin(2 t)
//   HybridArc arc;
//   EventDrivenSummary summary = solver.run(s, arc);               // to options.t_end
//   arc.event_label(0);                                             // "c0:stick->slip+"
//
// Flow in a region vector. F = the slipping contacts, S = the stuck ones.
//   slipping i: lambda_i = rho_i(v_i) on its branch, continued beyond the branch's end points by
//     the end of the set value there (so the root is located on a continuous flow), as
//     make_stick_slip_automaton() continues slip+ by hi below s;
//   stuck i: v_i stays at its point s_i; lambda_S is the unique solution of H_S xdot = 0:
//     (H_S G_S) lambda_S = H_S (A x + B u - G_F lambda_F).
//   If H G is diagonal (contacts acting on separate velocities, every chain of masses) this is a
//   division; otherwise H_S G_S is LU-factorized once per stuck set S and cached (the cache key
//   is the set; a region vector changes only at events, so the RHS only looks the factor up).
//   The Jacobian is exact: J = P_S (A - sum_F rho_i'(v_i) G_i H_i), P_S = I - G_S (H_S G_S)^-1 H_S.
//
// Root functions: two per contact, always 2 l (so CVODE's root memory is set up once):
//   slipping i on a branch between points s_lo < s_hi: v_i - s_lo (falling), v_i - s_hi (rising)
//     (a missing end point gives a constant 1, which never fires);
//   stuck i at s with rho_i(s) = [lo, hi]: lambda_i - lo (falling), lambda_i - hi (rising).
//
// Events. At a root only the contacts whose roots fired change region, in index order:
//   stuck i, lambda_i leaves [lo, hi]:  -> the branch on that side ("c<i>:stick->slip+");
//   slipping i reaches a point s from above (below): x is projected along G_i onto v_i = s (this
//     moves other v_j by (H G)_ji / (H G)_ii times the root tolerance, 0 for a diagonal H G) and
//     the multiplier lambda_i that would hold it there (with every other contact's current
//     region) is computed; if lambda_i >= lo (<= hi) the contact sticks ("c<i>:slip+->stick"),
//     otherwise even the extreme friction cannot stop it and it passes through the point to the
//     branch beyond ("c<i>:slip+->slip-", one event, no projection). This is the reversal rule of
//     make_stick_slip_automaton() (its guards max(v - s, lo - lambda_req) ...) per contact.
// Then, at the same t, every stuck contact is re-checked: the jump of lambda_F at a stick changes
// the multipliers of the other stuck contacts, and one that now needs lambda_j outside its set
// value is released to that side (another event at the same t, j + 1). This repeats until the
// region vector is consistent (at most 2 l + 2 rounds, else the run stops as zeno). CVODE then
// restarts. Labels are "c<i>:<from>-><to>" for l > 1 and "<from>-><to>" for l = 1 (names from
// ScalarSetValuedMap::region_name), the labels of MoreauStepper and of the l = 1 automaton, so
// event logs of the paradigms compare label for label. Every event adds the samples
// (t, j, q-, x-), (t, j + 1, q+, x+) and an event record to the arc; arc modes are region vectors,
// named by DiagonalMap::phase_name on first visit ("stick,slip+,stick").
//
// Safety net: at every CVODE step end the solver checks that each slipping v_i lies on its
// branch and each stuck lambda_i in its set value (to 1e-10 relative). CVODE misses a root that is
// exactly zero at a restart and moves to its firing side at once (a grazing release); such a
// contact is handled at that step end, as if its root had fired there, and counted in
// EventDrivenSummary::interior_crossings.
//
// Limits, as the l = 1 automaton's: two crossings of one root inside one CVODE step are not seen
// (CVODE compares step ends; declare ContactState::input_time_scale or bound options.max_step
// when a multiplier depends on a fast input); d(D u)/dt is ignored, so D != 0 needs a constant
// input (the input contract, input.hpp: constant_input(u) or no signal), which make_state and
// run() check.
//
// Why a solver of its own and not a HybridAutomaton for simulate_event_driven: the automaton and
// its engine index everything by an enumerated ModeId (transitions_from, guard_dim per mode,
// initial-mode search over all modes, coupling's product), so modes generated on demand would
// reach through the whole engine. Here the root functions have one fixed layout (2 per contact)
// whatever the region vector, so nothing per mode needs to exist before it is visited. What the
// two solvers share is written once: the CVODE wrapper, the options, summary and arc types, the
// output grid, the Zeno ring and how a run stops and reports (solvers/event_driven/src/).
//
// Options (EventDrivenOptions). Carried out as by simulate_event_driven: t_end, method, rtol,
// atol, max_step, max_steps, max_jumps, output_interval and output_times (samples from the dense
// output; at an event time the event's own samples stand for them), record_every_step, progress
// / progress_interval_s, zeno_events / zeno_window (counted in event instants: the events of one
// instant count once). adaptive_guard_checks has nothing to skip, as in simulate_event_driven
// with interior_guard_checks = 0. Refused with an ArgumentError at construction, since this
// solver cannot carry them out: interior_guard_checks > 0 (unset, the default, asks for none),
// event_time_tolerance > 0 (CVODE locates the roots to its own tolerance), and guard_zero_band or
// invariant_tolerance other than their defaults (there is no zero band and no mode invariant
// here: a root on zero at a restart is the safety net's, and leaving a region is a root).
//
// Allocation: the solver owns one CVODE integrator for its lifetime (created at the first run).
// After that, the step loop (RHS, roots, Jacobian, event handling, restarts) allocates nothing
// except: the first visit of a region vector (its name, its key in the mode table), the first
// factorization of a stuck set (general H G only), the first use of an event label by the
// solver, the first use of a mode or label in a given arc (HybridArc::add_mode / add_label), the
// arc's own growth (reserve it), a longer output grid than any earlier run's, the message of a
// stop other than at t_end, and per run the returned summary's message string.
// tests/event_driven/contact_allocation_test.cpp checks that a warm run allocates only that.
//
// Errors: ModelError at construction for an invalid inclusion (LureInclusion::validate), a set value
// that is unbounded, (H G)_ii <= 0 for a contact with a set-valued point, a singular H_S G_S
// (when first met; the message names the contacts). ArgumentError for invalid or refused
// options, a time-varying input with D != 0, a state of the wrong size, non-finite x0 / t0, an
// input time scale the contract refuses (check_input_time_scale),
// regions out of range or inconsistent with v, and a non-finite input u(t) (thrown from run() at
// the time it is met). Run failures (CVODE) come back in the summary, as with
// simulate_event_driven.
#include <memory>
#include <vector>

#include "hysim/core/context.hpp"
#include "hysim/core/hybrid_arc.hpp"
#include "hysim/core/lure_inclusion.hpp"
#include "hysim/solvers/event_driven.hpp"

namespace hysim {

/// The run-time state of a contact simulation.
struct ContactState {
  double t = 0.0;  ///< the time of the state
  Vector x;        ///< the state of the inclusion, n entries
  std::vector<int> regions;  ///< regions[i]: region of contact i (ScalarSetValuedMap::region numbering)
  int jump_index = 0;  ///< j of hybrid time: the arc's jump counter, one more after each event
  InputSignal input = {};  ///< u(t); empty: u = 0
  /// The input contract's time scale (input.hpp): 0 not declared, else the time over which u(t)
  /// changes appreciably (1/omega for sin(omega t)). When declared, CVODE's step is at most this
  /// (and options.max_step), so a stuck contact's multiplier, which follows u(t) while x may
  /// stand still, is not stepped over.
  double input_time_scale = 0.0;
};

/// Counters of one run that a summary of simulate_event_driven has no place for.
struct ContactRunStats {
  long region_vectors_visited = 0;  ///< distinct region vectors the solver has named so far (all runs)
  long stuck_set_factorizations = 0;  ///< LU factorizations so far (general H G only)
};

/// The event-driven solver for a Lur'e inclusion with l scalar set-valued contacts: CVODE in each region vector, events
/// where a contact sticks, slips or reverses.
class ContactEventDriven {
 public:
  /// Checks the model and the options (see Options and Errors above).
  ContactEventDriven(const LureInclusion& inclusion, EventDrivenOptions options);
  ~ContactEventDriven();
  /// Moves the solver, CVODE's memory included; the moved-from solver holds none and may only be assigned to or destroyed.
  ContactEventDriven(ContactEventDriven&&) noexcept;
  /// Moves the solver, CVODE's memory included; the moved-from solver holds none and may only be assigned to or destroyed.
  ContactEventDriven& operator=(ContactEventDriven&&) noexcept;

  /// A state at (t0, x0): contacts with v_i on a set-valued point start stuck unless the
  /// multiplier that would hold them lies outside the set value, then they start on the branch it
  /// pushes to — ScalarSetValuedMap::phase_region, the rule make_moreau_state and the stick/slip
  /// automaton's initial mode follow too — released one contact at a time until the stuck set's
  /// multipliers all lie in their sets.
  ContactState make_state(const Vector& x0, double t0 = 0.0, InputSignal input = {}, double input_time_scale = 0.0) const;

  /// Runs `state` to options().t_end, appending to `arc` (reset to this system if it is empty or
  /// of another state dimension; an arc of an earlier run, cleared or not, is appended to).
  EventDrivenSummary run(ContactState& state, HybridArc& arc);

  /// Region vectors named and stuck sets factorized, counted over every run of this solver so far.
  const ContactRunStats& stats() const;
  /// The options the solver was made with.
  const EventDrivenOptions& options() const;
  /// The solver's own copy of the inclusion it was made for.
  const LureInclusion& inclusion() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// One run: ContactEventDriven(inclusion, options).run(state, arc).
EventDrivenSummary simulate_contacts_event_driven(const LureInclusion& inclusion, ContactState& state,
                                                  const EventDrivenOptions& options, HybridArc& arc);

}  // namespace hysim
