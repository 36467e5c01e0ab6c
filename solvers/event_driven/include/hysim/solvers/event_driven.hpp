#pragma once
// Event-driven simulation of a HybridAutomaton with SUNDIALS CVODE and its root-finding.
//
//   EventDrivenOptions opt;  opt.t_end = 5.0;  opt.rtol = 1e-10;
//   HybridArc arc;
//   Context ctx = ball.make_context("flight", x0);
//   EventDrivenSummary s = simulate_event_driven(ball, ctx, opt, arc);
//   fmt::print("{}\n", s.brief_report());
//
// One run, as pseudocode (x- / x+ are the state just before / after a jump):
//
//   validate(options); check ctx belongs to the automaton
//   x0 outside the invariant of ctx.mode() (beyond invariant_tolerance) -> stop (left_invariant), no step
//   start_of_flow (at t0 and after every jump, time t_s):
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
//     CVodeReInit(t_s, x), root directions of the mode, its Jacobian (or difference quotients)
//   loop:
//     take one CVODE step [t_a, t_b] (CV_ONE_STEP), or stop at a root t_r located by CVODE
//     sample every guard at `interior_guard_checks` dense-output points inside the step and at
//       its end (CVODE sees sign changes only between step ends: two crossings in one step cancel)
//     the first sub-interval with a crossing in a transition's direction is searched: each
//       crossing in it is located on the dense output (Illinois) to the event time tolerance
//       (event_time_tolerance, or 100 ulp of (|t| + |h|) like CVODE); the earliest wins
//     output samples at requested times in (t_a, t_event) or (t_a, t_b] from the dense output
//     if a crossing: jump at t_e:
//       crossings in the same sub-interval within twice the tolerance of t_e are simultaneous:
//       the transition with the highest priority fires (ties: declaration order); the others
//       stay pending and are re-examined by start_of_flow in the target mode, where a guard is
//       identified by its transition's name (so a component's transition lifted to many product
//       modes is one guard); two guards hit at once give two jumps at the same t (j and j + 1).
//       A crossing just past the sub-interval's end is found after the restart, as a separate
//       jump a few ulp later.
//       x- = x(t_e), x+ = reset(t_e, x-), mode = target, j += 1; samples (t_e, j, q-, x-) and
//       (t_e, j+1, q+, x+) and an event record are added to the arc
//       if zeno_events jumps fall within zeno_window -> stop (zeno)
//       goto start_of_flow
//     check the state is finite, and the active mode's invariant >= -invariant_tolerance
//   until t_end, max_jumps, max_steps, or a failure
//
// A guard already strictly past zero at t0 (g > 0 for a rising guard) does not fire: a
// transition needs a crossing, or a start on the guard moving into it.
//
// Failures of the run (not of the call) come back in the summary with the SUNDIALS flag name
// and the time. Misuse (bad options, a context from another automaton) throws ArgumentError.
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "hysim/core/context.hpp"
#include "hysim/core/hybrid_arc.hpp"
#include "hysim/core/hybrid_automaton.hpp"
#include "hysim/core/termination.hpp"

namespace hysim {

enum class MultistepMethod { bdf, adams };
std::string_view to_string(MultistepMethod method);

struct EventDrivenOptions {
  double t_end = 1.0;
  MultistepMethod method = MultistepMethod::bdf;
  double rtol = 1e-8;
  double atol = 1e-10;
  double max_step = 0.0;  ///< 0: no limit
  long max_steps = 50000000;  ///< CVODE steps in the whole run before it stops as a solver failure
  /// Output grid: samples every output_interval from t0 (0: only the initial, event and final
  /// samples). Explicit output_times are used in addition.
  double output_interval = 0.0;
  std::vector<double> output_times = {};
  bool record_every_step = false;  ///< also store every internal CVODE step end
  /// Dense-output points per step at which every guard is sampled, to catch pairs of crossings
  /// that CVODE cannot see (its check is between step ends only). 0 disables it.
  int interior_guard_checks = 4;
  /// |g| at or below this counts as "on the guard" at the start of a flow.
  double guard_zero_band = 1e-14;
  double event_time_tolerance = 0.0;  ///< 0: CVODE's own (about 100 ulp of t)
  long max_jumps = 1000000;  ///< the run stops when this many jumps have happened (0: before the first)
  /// Zeno / chattering: stop when zeno_events jumps happen within zeno_window time units.
  int zeno_events = 30;
  double zeno_window = 1e-6;
  double invariant_tolerance = 1e-9;
  /// Called about every progress_interval_s seconds of wall time during a long run (never for a
  /// run shorter than that): simulated time reached, jumps so far, CVODE steps so far.
  std::function<void(double t, long jumps, long steps)> progress = {};
  double progress_interval_s = 2.0;

  /// Empty string when valid, otherwise what is wrong (all problems, one per line).
  std::string validate() const;
};

struct EventDrivenSummary {
  Termination termination = Termination::not_run;
  std::string message = "simulate_event_driven was never called";
  double t_final = 0.0;
  long steps = 0;              ///< CVODE internal steps
  long rhs_evaluations = 0;
  long jacobian_evaluations = 0;
  long root_function_calls = 0;  ///< guard evaluations by CVODE
  long jumps = 0;
  long interior_crossings = 0;  ///< crossings found by the in-step dense-output check, not by CVODE
  long zeno_stops = 0;
  MultistepMethod method_used = MultistepMethod::bdf;
  bool jacobian_used = false;  ///< true if every visited mode had an analytic Jacobian
  double wall_time_s = 0.0;

  bool ok() const { return termination == Termination::reached_end_time; }
  std::string brief_report() const;
  std::string full_report() const;
};

/// Advances `ctx` to options.t_end (or until the run stops) and appends samples and events to
/// `arc` (which is reset to this automaton's modes if it is empty or belongs to another system).
EventDrivenSummary simulate_event_driven(const HybridAutomaton& automaton, Context& ctx,
                                         const EventDrivenOptions& options, HybridArc& arc);

}  // namespace hysim
