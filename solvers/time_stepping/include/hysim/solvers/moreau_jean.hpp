#pragma once
// Moreau–Jean time-stepping for a LinearMechanicalSystem (core/mechanics): the velocity-level
// scheme, theta-method on the smooth forces and the positions, Newton's impact law on the
// velocities of the active contacts at the step end. One step of size h from (q_k, v_k):
//
//   Mhat (v_{k+1} - v_k) = h (f0 + F ubar - C v_k - K q_k - h theta K v_k) + W_a P,
//   Mhat = M + h theta C + h^2 theta^2 K,    ubar = theta u(t_{k+1}) + (1 - theta) u(t_k),
//   q_{k+1} = q_k + h ((1 - theta) v_k + theta v_{k+1}),
//   0 <= U_{k+1} + e U_k  ⊥  P >= 0   on the active contacts a,   U = W_a^T v,
//
// a contact i being active when its predicted gap g_i(q_k) + gamma h U_k^i <= 0 (gamma = 1/2 by
// default, as Siconos' MoreauJeanOSI). P is the impulse of the step (a force times h during a
// persistent contact, an impact impulse otherwise). With v_free = v_{k+1} at P = 0 the step is the
// LCP  w = D P + b,  D = W_a^T Mhat^{-1} W_a,  b = W_a^T v_free + e U_k  (LcpSolver, lcp.hpp):
// one contact or uncoupled contacts are solved in closed form, coupled ones by principal
// pivoting. Every contact solve is checked (status and residual); one that fails ends the run
// with Termination::solver_failure and a message naming the step, the time and the contacts.
//
// The law on a separating contact (MoreauJeanOptions::law). A contact can have its predicted
// gap closed while it separates (penetrated by O(h), U_k > 0). With theta = 1/2 the work of the
// contact impulse over a step is P (U_k + U_{k+1}) / 2, which Newton's law U_{k+1} = -e U_k makes
// P (1 - e) U_k / 2: dissipative for an approaching contact, an energy gain for a separating one
// (measured on the ball at e = 0.5, h = 1e-3: 2.6e-6 J in one step, in the micro-bounces at rest).
//   MoreauJeanLaw::dissipative (default): coefficient e_i for U_k^i <= 0 and 1 for U_k^i > 0, so
//     the impulse never does positive work: with theta = 1/2, no damping and a constant force the
//     energy never increases from step to step (the tests check e = 0, 0.5, 0.9, 1). A separating
//     contact that the impulse turns back (U_{k+1} = -U_k) stays "free" and reports no event; the
//     next step's impact damps it by e_i, so micro-bounces die out and the contact comes to rest.
//     (Excluding separating contacts from the active set instead would also do no positive work,
//     but leaves a resting body chattering at |U| = h |a| / (1 + e) for ever: tried and measured.)
//   MoreauJeanLaw::newton: e_i U_k^i for every active contact, as Siconos' MoreauJeanOSI with
//     NewtonImpactNSL, to reproduce its steps.
//
// Coulomb friction (LinearMechanicalSystem::friction, Wt): when an active contact has mu > 0 the
// step's problem adds, per such contact, the tangential impulse P_T = b+ - b- and the sliding
// speed l (0 <= U_T + l ⊥ b+ >= 0, 0 <= l - U_T ⊥ b- >= 0, 0 <= mu P_N - b+ - b- ⊥ l >= 0,
// U_T = Wt_i^T v_{k+1}): Coulomb's law at the velocity level, exact for planar contacts, solved
// by Lemke's method (lemke.hpp; the matrix is copositive-plus, not symmetric). A held contact
// with friction is "contact" while it sticks (U_T = 0 to rounding) and "slip" while it slides;
// the phase changes are events "contact->slip", "slip->contact", "free->slip", "slip->free".
// The rolling disk's slip-to-roll transition and a block's stopping distance are tested against
// their closed forms.
//
// Properties the tests check: impacts accumulate at a finite time (Zeno) without the scheme
// noticing: it passes t_inf and the ball rests; penetration is O(h); with theta = 1/2 and no
// damping the energy never increases (e <= 1); momentum of free bodies is exact.
//
// Phases per contact, for the hybrid arc and the event log:
//   "free"     the contact is inactive, or active with P = 0;
//   "contact"  active with P > 0 and U_{k+1} = 0 (a persistent contact: resting, a stop held) —
//              to rounding, or below 1e-3 of what one step of the forces gives the contact
//              (h a_n): a rebound that lands within the step is not resolved, it is rest;
//              a gap along one coordinate (a column of W with one non-zero entry) then has that
//              velocity set to 0 exactly, so a resting body is at rest, not at |v| ~ 1e-17
//              (under the dissipative law; MoreauJeanLaw::newton leaves the state as Siconos does);
//   an impact  active with P > 0 and U_{k+1} > 0 (a rebound): a jump that leaves the phase
//              "free", labelled "impact" (one contact) or "<contact>:impact".
// Phase changes are events "free->contact" / "contact->free" ("<contact>:free->contact" for more
// than one contact). An event's x- is (q_{k+1}, v_k), the state after the step with the velocity
// before it, and x+ is (q_{k+1}, v_{k+1}); its time is t_{k+1}. Further events of the same step
// have x- = x+ = (q_{k+1}, v_{k+1}). Arc modes are the phase combinations, named on first visit
// (contact_phase.hpp: "free", "contact" for one contact; "free", "contact:c0+c4" for more).
//
//   MoreauJeanOptions opt;  opt.h = 1e-3;  opt.t_end = 10.0;
//   MoreauJeanState s = make_moreau_jean_state(ball, q0, v0);
//   HybridArc arc;
//   MoreauJeanSummary summary = simulate_moreau_jean(ball, s, opt, arc);
//   fmt::print("{}\n", summary.brief_report());
//
// The step loop allocates nothing beyond what the arc stores (samples reserved up front; the
// first use of each event label and phase combination).
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "hysim/core/hybrid_arc.hpp"
#include "hysim/core/input.hpp"
#include "hysim/core/mechanics/contact_phase.hpp"
#include "hysim/core/mechanics/lagrangian_system.hpp"
#include "hysim/core/mechanics/linear_mechanical_system.hpp"
#include "hysim/core/termination.hpp"

namespace hysim {

/// The impact law's coefficient on an active separating contact (see above).
enum class MoreauJeanLaw { dissipative, newton };
/// "dissipative" or "newton".
std::string_view to_string(MoreauJeanLaw law);

/// Settings of the Moreau–Jean scheme: horizon, step size, theta and gamma, the impact law, recording, LCP tolerance, progress.
struct MoreauJeanOptions {
  double t_end = 1.0;    ///< where simulate_moreau_jean ends (finite); MoreauJeanStepper::advance_to takes its own
  double h = 1e-3;       ///< step size; the last step is shortened to land on t_end
  double theta = 0.5;    ///< in [1/2, 1], on the smooth forces and the position update
  double gamma = 0.5;    ///< in [0, 1]: contact i is active when g_i + gamma h U_i <= 0
  MoreauJeanLaw law = MoreauJeanLaw::dissipative;  ///< the coefficient on an active separating contact (see above)
  int record_every = 1;  ///< store every k-th step (events and the ends always); 0: events only
  long max_steps = 100000000;  ///< advance_to refuses (ArgumentError) a span that needs more steps of h than this, >= 1
  double lcp_tolerance = 1e-10;  ///< relative residual a contact solve must reach
  /// Called about every progress_interval_s of wall time during a long run: time, jumps, steps.
  std::function<void(double t, long jumps, long steps)> progress = {};
  double progress_interval_s = 2.0;  ///< wall-clock seconds between progress calls, > 0

  /// Empty when valid, otherwise every problem, one per line.
  std::string validate() const;
};

/// The run-time state; the system stays const.
struct MoreauJeanState {
  double t = 0.0;  ///< the time of the state
  /// q: the positions, dofs entries.
  Vector q, v;  ///< v: the velocities, dofs entries
  Vector impulse;                    ///< P of the last step, per contact (0 when inactive)
  Vector tangential_impulse;         ///< P_T of the last step, per contact (0 without friction)
  std::vector<ContactPhase> phases;  ///< the phase of each contact after the last step
  int jump_index = 0;                ///< impacts and phase changes so far
  InputSignal input = {};            ///< u(t); empty means u = 0
  double input_time_scale = 0.0;     ///< input.hpp's contract: a step h longer than it is refused

  Vector x() const;  ///< [q; v]
};

/// The state at (t0, q0, v0): every contact free. Throws ArgumentError for a dimension mismatch,
/// non-finite entries, a state that penetrates a contact by more than 1e-9 (relative to the
/// largest |g0|, at least 1e-9 absolutely) or an input time scale the contract refuses;
/// ModelError as system.validate().
MoreauJeanState make_moreau_jean_state(const LinearMechanicalSystem& system, const Vector& q0, const Vector& v0, double t0 = 0.0,
                                       InputSignal input = {}, double input_time_scale = 0.0);

/// What a Moreau–Jean run (one advance_to) did: why it ended, where, its step, impact and contact counts.
struct MoreauJeanSummary {
  Termination termination = Termination::not_run;  ///< why the run ended
  std::string message = "simulate_moreau_jean was never called";  ///< the termination in words ("reached t_end" or the failure)
  double t_final = 0.0;  ///< the time of the state at the end
  long steps = 0;        ///< steps completed (a failed step is not counted)
  long impacts = 0;            ///< impact events (rebounds)
  long phase_changes = 0;      ///< free <-> contact events
  long contact_steps = 0;      ///< steps with at least one contact active
  long lcp_pivots = 0;         ///< total basis changes of the coupled contact solves
  double max_lcp_residual = 0.0;  ///< the largest relative residual of a coupled (pivoting) contact solve; 0 if none ran
  double min_gap = 0.0;        ///< the least gap over the recorded steps: -(deepest penetration), or the least clearance
  /// h_used: options.h; theta_used and gamma_used on the same line are options.theta and options.gamma.
  double h_used = 0.0, theta_used = 0.5, gamma_used = 0.5;  ///< options.gamma
  /// \var theta_used
  /// options.theta (declared with h_used and gamma_used above).
  MoreauJeanLaw law_used = MoreauJeanLaw::dissipative;  ///< options.law
  double wall_time_s = 0.0;  ///< wall-clock time of the run [s]

  /// True if the run reached its end time.
  bool ok() const { return termination == Termination::reached_end_time; }
  /// One line: theta, gamma, h, the termination and message, and the counts.
  std::string brief_report() const;
};

/// What one step did.
struct MoreauJeanStepReport {
  bool ok = true;           ///< false: the contact solve failed (state unchanged); message says why
  int active = 0;           ///< contacts active in this step
  int pivots = 0;           ///< basis changes of the contact solve (0 for the closed-form, uncoupled one)
  double residual = 0.0;    ///< the contact solve's relative complementarity residual (0 for the closed-form one)
  int jumps = 0;            ///< impacts and phase changes of this step
};

/// The scheme set up once: validates and factorizes Mhat for the step size. advance_to() runs a
/// state on (appending to an arc, which may be from an earlier advance_to of the same system);
/// step() takes one step and records nothing (online use).
class MoreauJeanStepper {
 public:
  /// Throws ArgumentError for invalid options, ModelError as system.validate().
  MoreauJeanStepper(const LinearMechanicalSystem& system, const MoreauJeanOptions& options);
  /// A nonlinear Lagrangian system (lagrangian_system.hpp): each step first writes its
  /// linearisation into system() (M and f at the theta-point by the explicit midpoint rule, W and
  /// the gaps' linearisation at q_k), then runs as for the linear description. Throws as above and
  /// ModelError as system.validate().
  MoreauJeanStepper(const LagrangianSystem& system, const MoreauJeanOptions& options);
  ~MoreauJeanStepper();
  /// Moves the stepper and its factorization; the moved-from stepper holds none and may only be assigned to or destroyed.
  MoreauJeanStepper(MoreauJeanStepper&&) noexcept;
  /// Moves the stepper and its factorization; the moved-from stepper holds none and may only be assigned to or destroyed.
  MoreauJeanStepper& operator=(MoreauJeanStepper&&) noexcept;

  /// Advances `state` to t_end (finite, >= state.t) in steps of h, the last one landing on t_end, appending to `arc`.
  /// Throws ArgumentError for a state of another system, a bad t_end, more than max_steps steps or h longer than the
  /// state's declared input time scale; a failed step ends the run, its termination and message in the summary.
  MoreauJeanSummary advance_to(double t_end, MoreauJeanState& state, HybridArc& arc);
  /// One step of size h from state.t; records nothing. Throws ArgumentError as advance_to for the state and input.
  MoreauJeanStepReport step(MoreauJeanState& state);
  /// Why the last failed step failed ("" after a good one).
  const std::string& last_failure() const;

  /// The linear system the steps run: the one given, or a Lagrangian system's linearisation at the
  /// last step's start.
  const LinearMechanicalSystem& system() const;
  /// True if the stepper was made from a LagrangianSystem (system() is then its latest linearisation).
  bool is_lagrangian() const;
  /// The options the stepper was made with.
  const MoreauJeanOptions& options() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// MoreauJeanStepper(system, options).advance_to(options.t_end, state, arc).
MoreauJeanSummary simulate_moreau_jean(const LinearMechanicalSystem& system, MoreauJeanState& state, const MoreauJeanOptions& options,
                                       HybridArc& arc);
/// The same for a nonlinear Lagrangian system: MoreauJeanStepper(system, options).advance_to(options.t_end, state, arc).
MoreauJeanSummary simulate_moreau_jean(const LagrangianSystem& system, MoreauJeanState& state, const MoreauJeanOptions& options,
                                       HybridArc& arc);

/// The state of a Lagrangian system at (t0, q0, v0), every contact free: checks every function
/// there (LagrangianSystem::check_at) and refuses a start that penetrates a contact by more than
/// 1e-9 (ArgumentError).
MoreauJeanState make_moreau_jean_state(const LagrangianSystem& system, const Vector& q0, const Vector& v0, double t0 = 0.0);

}  // namespace hysim
