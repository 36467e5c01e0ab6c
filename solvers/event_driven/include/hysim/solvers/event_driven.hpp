#pragma once
// Event-driven simulation of a HybridAutomaton with SUNDIALS CVODE and its root-finding.
//
//   EventDrivenOptions opt;  opt.t_end = 5.0;  opt.rtol = 1e-10;
//   HybridArc arc;
//   Context ctx = ball.make_context("flight", x0);
//   EventDrivenSummary s = simulate_event_driven(ball, ctx, opt, arc);
//   fmt::print("{}\n", s.brief_report());
//
// The same run resumed piece by piece (as Drake's Simulator::AdvanceTo), e.g. to read the state
// or change the input between pieces; CVODE keeps its history between calls:
//
//   EventDrivenSimulator sim(ball, ball.make_context("flight", x0), opt);   // opt.t_end: horizon
//   for (int k = 1; k <= 100; ++k) sim.advance_to(0.05 * k);
//   sim.context().state();  sim.arc();  sim.summary();
//
// Guard sampling and the crossing-detection guarantee. Each mode q has a guard sampling interval
//   h_q = the smallest of: Transition::time_scale over the guarded transitions leaving q, and, if
//         the automaton has inputs (input_dim() > 0), the context's input time scale
//         (Context::set_input(u, time_scale)); values 0 ("not declared") are left out.
// While q is active with h_q > 0, CVODE's step is at most h_q (and options.max_step) and every
// guard is sampled inside each step at points at most h_q apart (more than interior_guard_checks
// if needed). Guarantee: if a guard component is on its non-firing side throughout some interval
// longer than h_q and afterwards on its firing side throughout an interval longer than h_q, in
// one flow of q, then a crossing of it between those two intervals is located and the jump
// happens no later than the end of the second interval (unless another transition fires first).
// Without a declared h_q nothing is promised about windows shorter than a CVODE step: CVODE
// chooses its steps from the flow alone, so a guard that varies with t while x is still can be
// missed entirely. At each flow start with h_q = 0, every guard of q is therefore probed at
// (t_s, x) and (t_s + 1e-4 max(1, |t_s|), x); a guard that changes gets one warning in
// EventDrivenSummary::warnings (and brief_report). The probe cannot see an input that changes
// only later (a step in u at t = 5): declare the time scale of every input a guard reads.
//
// Time-triggered transitions (Transition::period > 0) fire exactly at t = phase + k period
// (computed as such, never accumulated), for every integer k with that time in a flow of their
// source mode (a flow starting at such a time included), without a guard or root-finding: the
// instance is CVODE's stop time. Time-triggered transitions of one name (a sampler in every
// mode, or one lifted to many product modes) share one clock: each instance fires once, in
// whichever mode is active then. The event log names them like guarded transitions.
//
// One run, as pseudocode (x- / x+ are the state just before / after a jump):
//
//   validate(options); check ctx belongs to the automaton
//   x0 outside the invariant of ctx.mode() (beyond invariant_tolerance) -> stop (left_invariant), no step
//   start_of_flow (at t0 and after every jump, time t_s):
//     h = h_q (above); t_timed = earliest instance phase + k period >= t_s, not fired yet, of the
//       time-triggered transitions of q (+inf if none); if h = 0: probe the guards for time
//       dependence (warning, see above)
//     for each guard component g_i of the active mode:
//       pending (crossed together with the jump just taken, same transition name):
//         on its post-crossing side beyond guard_zero_band -> fires now, at t_s
//       |g_i| <= guard_zero_band ("on the guard"): masked. CVODE sees exactly 0 (inactive); at
//         the dense-output samples of the following steps hysim watches the real value:
//           it reaches the firing side beyond the band -> the transition fires: at t_s if
//             that shows in the flow's first step, else where g entered its firing side in
//             that step (at the step's start if it was there already; time never goes back
//             past samples already written). Falling: g < 0, rising: g > 0; `either` has no
//             firing side and never fires from a mask.
//           it moves to the other side beyond the band -> unmasked, an ordinary guard from then on
//     a time-triggered instance due at t_s is a crossing at t_s, like a pending one
//     if crossings at t_s: jump (below) without stepping
//     CVodeReInit(t_s, x), root directions of the mode, its Jacobian (or difference quotients),
//       stop time min(t_end, t_timed), max step min(options.max_step, h) (0s left out)
//   loop (advance_to(target); simulate_event_driven is one call with target = t_end):
//     a crossing found already (in a step that reaches past an earlier call's target) at
//       t_c <= target: jump at t_c. Past target: stop at target (below)
//     the rest of CVODE's last step, if it ends at t_b <= target: output samples up to t_b,
//       t = t_b, invariant check. If t_b > target: stop at target (below)
//     t = t_timed (CVODE stopped there): the due time-triggered transitions are crossings at t,
//       and so is every unmasked rising / falling guard component with |g(t)| <= guard_zero_band
//       not yet on its firing side (a state event at the instant within rounding)
//     t >= target (within 4 ulp): end of the call; at target = t_end the run ends
//     take one CVODE step [t_a, t_b] (CV_ONE_STEP; t_b may pass target, never the stop time),
//       or stop at a root t_r located by CVODE
//     sample every guard at max(interior_guard_checks, ceil((t_b - t_a) / h) - 1) dense-output
//       points inside the step and at its end (CVODE sees sign changes only between step ends:
//       two crossings in one step cancel), except (adaptive_guard_checks) in a step with
//       t_b - t_a <= h (or h = 0), no root found by CVODE and no masked guard, where every guard
//       component g keeps one strict sign at t_a and t_b with
//         min(|g(t_a)|, |g(t_b)|) > 8 * |g''| (t_b - t_a)^2 / 8     (safety factor 8),
//       g'' the divided difference of g at the last three step ends of the flow (from its second
//       step on): a pair of crossings needs g to leave its chord by more than min |g(ends)|, a g
//       with second derivative g'' leaves it by at most |g''| (t_b - t_a)^2 / 8. The step
//       end values are CVODE's own root-function evaluations. The guarantee above needs only the
//       step ends (the step is at most h), so it holds either way; the interior points are a
//       heuristic for modes without a declared h, and so is this test: a guard whose curvature
//       grows more than 8-fold from one step to the next can hide a pair (set
//       adaptive_guard_checks = false to sample every step)
//     the first sub-interval with a crossing in a transition's direction is searched: each
//       crossing in it is located on the dense output (Illinois) to the event time tolerance
//       (event_time_tolerance, or 100 ulp of (|t| + |h|) like CVODE); the earliest wins
//     output samples at requested times in (t_a, t_event) or (t_a, t_b] from the dense output
//     if a crossing: jump at t_e:
//       crossings in the same sub-interval within twice the tolerance of t_e are simultaneous,
//       and so is a time-triggered instance at t_b = t_timed within that tolerance of t_e (then
//       all of them are at t_timed exactly): the transition with the highest priority fires
//       (ties: declaration order; time-triggered and guarded transitions alike); a
//       time-triggered instance not taken is due again in the target mode if that mode has it;
//       the other crossings stay pending and are re-examined by start_of_flow in the target
//       mode, where a guard is
//       identified by its transition's name (so a component's transition lifted to many product
//       modes is one guard); two guards hit at once give two jumps at the same t (j and j + 1).
//       A crossing just past the sub-interval's end is found after the restart, as a separate
//       jump a few ulp later.
//       x- = x(t_e), x+ = reset(t_e, x-), mode = target, j += 1; samples (t_e, j, q-, x-) and
//       (t_e, j+1, q+, x+) and an event record are added to the arc
//       if zeno_events jumps fall within zeno_window -> stop (zeno)
//       goto start_of_flow
//     check the state is finite, and the active mode's invariant >= -invariant_tolerance
//   until target, t_end, max_jumps, max_steps, or a failure
//   stop at target inside the last step: output samples up to target, x = dense output at
//     target, t = target; CVODE's history and the rest of the step are kept for the next call
//   end of every call: a sample (t, j, q, x) unless the arc ends with it; the context is updated
//
// A run cut into pieces takes the same CVODE steps, finds the same events and ends in the same
// state as one call (to rounding of the dense output); its arc has one more sample per piece.
//
// A guard already strictly past zero at t0 (g > 0 for a rising guard) does not fire: a
// transition needs a crossing, or a start on the guard moving into it.
//
// Failures of the run (not of the call) come back in the summary with the SUNDIALS flag name
// and the time. Misuse (bad options, a context from another automaton) throws ArgumentError.
#include <functional>
#include <optional>
#include <memory>
#include <string>
#include <vector>

#include "hysim/core/context.hpp"
#include "hysim/core/hybrid_arc.hpp"
#include "hysim/core/hybrid_automaton.hpp"
#include "hysim/core/termination.hpp"

namespace hysim {

/// CVODE's linear multistep family: bdf, backward differentiation formulas (CV_BDF, for stiff flows), or adams,
/// Adams-Moulton (CV_ADAMS, for non-stiff flows).
enum class MultistepMethod { bdf, adams };
/// "bdf" or "adams".
std::string_view to_string(MultistepMethod method);

/// The in-step guard samples simulate_event_driven takes when EventDrivenOptions leaves
/// interior_guard_checks unset.
inline constexpr int kDefaultInteriorGuardChecks = 4;

/// Settings of an event-driven run: horizon, CVODE's method and tolerances, output, guard sampling and stop criteria.
struct EventDrivenOptions {
  double t_end = 1.0;  ///< the horizon: the run ends there, CVODE never steps past it; finite, not before the start time
  MultistepMethod method = MultistepMethod::bdf;  ///< CVODE's multistep family
  double rtol = 1e-8;   ///< CVODE's relative tolerance, in (0, 1)
  double atol = 1e-10;  ///< CVODE's absolute tolerance (the same for every state entry), > 0
  double max_step = 0.0;  ///< 0: no limit
  long max_steps = 50000000;  ///< CVODE steps in the whole run before it stops as a solver failure
  /// Output grid: samples every output_interval from t0 (0: only the initial, event and final
  /// samples). Explicit output_times are used in addition.
  double output_interval = 0.0;
  std::vector<double> output_times = {};  ///< extra sample times, finite, any order; those outside (t0, t_end] are ignored
  bool record_every_step = false;  ///< also store every internal CVODE step end
  /// Dense-output points per step at which every guard is sampled, to catch pairs of crossings
  /// that CVODE cannot see (its check is between step ends only). 0 disables it. Unset: the
  /// solver's own default, kDefaultInteriorGuardChecks for simulate_event_driven and none for
  /// ContactEventDriven (which has no in-step scan and refuses a value > 0).
  std::optional<int> interior_guard_checks = std::nullopt;
  /// Skip the interior points of a step whose ends show every guard clear of zero by more than
  /// its curvature allows (the sufficiency test in the pseudocode below); false: sample every step.
  bool adaptive_guard_checks = true;
  /// |g| at or below this counts as "on the guard" at the start of a flow.
  double guard_zero_band = 1e-14;
  double event_time_tolerance = 0.0;  ///< 0: CVODE's own (about 100 ulp of t)
  long max_jumps = 1000000;  ///< the run stops when this many jumps have happened (0: before the first)
  /// Zeno / chattering: stop when zeno_events jumps happen within zeno_window time units.
  int zeno_events = 30;
  double zeno_window = 1e-6;  ///< the time span of the Zeno test (zeno_events jumps within it stop the run), >= 0
  /// How far below 0 an invariant component may go before the run stops with left_invariant (also at x0), >= 0.
  double invariant_tolerance = 1e-9;
  /// Called about every progress_interval_s seconds of wall time during a long run (never for a
  /// run shorter than that): simulated time reached, jumps so far, CVODE steps so far.
  std::function<void(double t, long jumps, long steps)> progress = {};
  double progress_interval_s = 2.0;  ///< wall-clock seconds between progress calls, > 0

  /// Empty string when valid, otherwise what is wrong (all problems, one per line).
  std::string validate() const;
};

/// What an event-driven run (or one advance_to call) did: why it ended, where, and its CVODE and event counts.
struct EventDrivenSummary {
  Termination termination = Termination::not_run;  ///< why the run (or call) ended
  /// The termination in words: the limit reached, the failing SUNDIALS flag or the Zeno cycle, with the time.
  std::string message = "simulate_event_driven was never called";
  double t_final = 0.0;  ///< the time the run (or call) ended at
  long steps = 0;              ///< CVODE internal steps
  long rhs_evaluations = 0;       ///< flow evaluations by CVODE
  long jacobian_evaluations = 0;  ///< Jacobian evaluations by CVODE (analytic or by difference quotients)
  long root_function_calls = 0;  ///< guard evaluations by CVODE
  long jumps = 0;  ///< jumps taken (transitions fired)
  long interior_crossings = 0;  ///< crossings found by the in-step dense-output check, not by CVODE
  long steps_without_interior_checks = 0;  ///< steps the sufficiency test let go unsampled inside
  long zeno_stops = 0;  ///< stops for Zeno behaviour (zeno_events jumps within zeno_window; contacts that do not settle)
  MultistepMethod method_used = MultistepMethod::bdf;  ///< options.method of the run
  bool jacobian_used = false;  ///< true if every visited mode had an analytic Jacobian
  double wall_time_s = 0.0;  ///< wall-clock time spent in the run (or call) [s]
  /// Things the run could not vouch for (e.g. a guard that varies with time without a declared
  /// time scale). One line each; also appended to brief_report() and full_report().
  std::vector<std::string> warnings = {};

  /// True if the run reached its end time (or the call its target).
  bool ok() const { return termination == Termination::reached_end_time; }
  /// One line "termination: t = ..., N jumps, M steps (method). message", then one line per warning.
  std::string brief_report() const;
  /// A multi-line table: termination, message, final time, the counts, wall time and warnings.
  std::string full_report() const;
};

/// Advances `ctx` to options.t_end (or until the run stops) and appends samples and events to
/// `arc` (which is reset to this automaton's modes if it is empty or belongs to another system).
/// The same as one EventDrivenSimulator::advance_to(options.t_end).
EventDrivenSummary simulate_event_driven(const HybridAutomaton& automaton, Context& ctx,
                                         const EventDrivenOptions& options, HybridArc& arc);

/// A resumable event-driven run that owns its automaton (a copy), context, options and arc. CVODE
/// keeps its history between advance_to calls and is re-initialised only at jumps (and after
/// mutable_context()), so a run cut into many pieces costs about what one run costs and gives
/// the same arc (plus one sample per piece). options.t_end is the horizon: CVODE never steps past
/// it, and advance_to refuses a later time.
class EventDrivenSimulator {
 public:
  /// Throws ArgumentError for invalid options, a context of another automaton or t_end before
  /// the context's time.
  EventDrivenSimulator(HybridAutomaton automaton, Context context, EventDrivenOptions options);
  ~EventDrivenSimulator();
  /// Moves the run, CVODE's memory included; the moved-from simulator holds none and may only be assigned to or destroyed.
  EventDrivenSimulator(EventDrivenSimulator&&) noexcept;
  /// Moves the run, CVODE's memory included; the moved-from simulator holds none and may only be assigned to or destroyed.
  EventDrivenSimulator& operator=(EventDrivenSimulator&&) noexcept;

  /// Advances to t (context().time() <= t <= options().t_end; otherwise ArgumentError). Returns
  /// what this call did, as MoreauStepper::advance_to does: its steps, evaluations, jumps and wall
  /// time; termination reached_end_time when t was reached (the run is over at t = t_end),
  /// otherwise why the run stopped, with t_final, the message and the run's warnings as they now
  /// are. A stopped run stays stopped (further calls do nothing and return that termination with
  /// zero counts) until mutable_context() is used. summary() is the whole run so far. Rethrows an
  /// exception of a model function. The reference stays valid until the next call.
  const EventDrivenSummary& advance_to(double t);

  /// The run's context: its time, state, mode and input where the last call left it.
  const Context& context() const;
  /// The context to change between calls (state, time, mode, input): the next advance_to
  /// restarts CVODE from it, as at a jump.
  Context& mutable_context();
  /// The samples and events recorded since construction.
  const HybridArc& arc() const;
  /// Room in the arc for this many more samples and events, so that recording them allocates
  /// nothing (the arc grows geometrically otherwise; an event's label is stored once, at its
  /// first firing).
  void reserve_arc(std::size_t samples, std::size_t events);
  /// The whole run so far: counts and wall time summed over every advance_to since construction.
  const EventDrivenSummary& summary() const;
  /// The options the simulator was made with.
  const EventDrivenOptions& options() const;
  /// The simulator's own copy of the automaton.
  const HybridAutomaton& automaton() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace hysim
