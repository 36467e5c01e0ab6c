#pragma once
// Moreau-type time-stepping for the Lur'e inclusion
//
//   xdot in A x + B u(t) - G rho(H x + D u),   rho maximal monotone (a DiagonalMap),
//
// theta-method in the linear part, fully implicit in the set-valued part. One step of size h:
//
//   (I - h theta A) x_{k+1} = (I + h (1 - theta) A) x_k + h B (theta u_{k+1} + (1 - theta) u_k) - h G lambda_{k+1}
//   lambda_{k+1} in rho(v_{k+1}),   v_{k+1} = H x_{k+1} + D u_{k+1}
//
// For theta < 1 each component whose set values are bounded (friction, relays, single-valued
// maps) is split, rho_i = sigma_i + phi_i (ThetaSplitMap: sigma_i the jumps, phi_i continuous), and
// only sigma_i stays fully implicit; phi_i goes by the theta-rule with the linear part:
//
//   ... - h G ((1 - theta) phi(v_k) + lambda_{k+1}),   lambda_{k+1} in sigma(v_{k+1}) + theta phi(v_{k+1})
//
// A fully implicit multiplier makes any theta first order; with the split, theta = 1/2 is second
// order between switches, and a switch into or out of stick located to O(h) costs O(h^2) (the
// velocity is continuous there). A slip reversal (v through 0 without sticking) is not: the
// friction force jumps inside the step, and the step applies its end value throughout, an O(h)
// error in the velocity, so after a reversal theta = 1/2 is first order. Measured
// (paradigm_agreement_test): order 2.07 on the rotor (no reversals), 1.07 on forced friction at
// Fc = 0.4 (many), 1.0 for theta = 1. Stick phases stay exact: sigma_i sticks where rho_i does.
// MoreauState::lambda is reported as the multiplier of rho itself (lambda_{k+1} +
// (1 - theta) phi(v_{k+1}), an element of rho(v_{k+1})). For theta = 1 the split changes nothing.
// Normal cones (unbounded set values) are not split and stay fully implicit.
// MoreauOptions::law = MoreauLaw::implicit turns the split off: the whole law stays at the step
// end, lambda_{k+1} in rho(v_{k+1}), for every theta (the scheme Siconos runs by default, first
// order whatever theta), so a run reproduces such a reference step for step.
//
// With W = (I - h theta A)^{-1} (factorized once per step size) this is x_{k+1} = x_free - h W G lambda,
// v = v_free - M lambda, M = h H W G: the one-step generalized equation  v_free in v + M rho(v).
//   l = 1:  v = (I + M rho)^{-1}(v_free), the resolvent of the map (exact for piecewise-linear maps).
//   l > 1, M lower (or upper) triangular (decoupled contacts, a plant + observer stacking, whose
//           W is block triangular): forward (backward) substitution, one scalar resolvent per
//           component, v_i = (I + M_ii rho_i)^{-1}(v_free_i - sum_{j<i} M_ij lambda_j), exact. The
//           structure is detected once per step size, off-triangle entries below 1e-14 max|M| being zero.
//   l > 1, otherwise: semismooth Newton on  Phi(lambda)_i = v_i - (I + g_i rho_i)^{-1}(v_i + g_i lambda_i),
//           v = v_free - M lambda, g_i = M_ii, with a backtracking line search from the previous
//           multiplier; its residual is reported.
// The dense step (operator, prediction, step problem, stuck rows) is core's MoreauStepOperator and
// MoreauStepSolver (core/set_valued/moreau_step_problem.hpp), which SampledLureObserver runs too.
//
// Phases are per component: component i is in region_i = rho_i.region(v_i) (ScalarSetValuedMap::
// region), "stick" on a set-valued point (its multiplier inside a set value) or on a branch
// ("slip+", "slip-"). MoreauState::regions holds them; nothing enumerates the product of the
// components' regions, so a map with 64 friction contacts runs like one with 2. A phase change of
// component i between steps k and k+1 is reported at t_{k+1} (x- = x+ = x_{k+1}) with the label
//   l = 1:  "<from>-><to>"       ("slip+->stick"), the labels of make_stick_slip_automaton(),
//   l > 1:  "c<i>:<from>-><to>"  ("c3:slip+->stick"), one event per changed component, in order,
// so event logs of the two paradigms compare label for label. The transition time is known to
// within one step h.
//
// Reversal rule. A velocity that passes through a set-valued point within one step can end that
// step exactly on the point (the resolvent returns s when w hits the segment), which would read as
// a stick of one step. So: when component i arrives at a set-valued point from the branch on one
// side, the change is held back one step (MoreauState::pending); if the next step puts it on the
// branch on the other side, ONE event "<below>-><above>" (e.g. "slip+->slip-") is reported at the
// arrival time t_{k+1} with x_{k+1}; otherwise "<branch>->stick" is reported at t_{k+1} and, if the
// next step left the point back to the same side, a second change at t_{k+2}. A genuine stick
// shorter than one step between opposite branches is thus a reversal: the scheme cannot tell them
// apart and the two differ by less than h. advance_to() settles a held-back change as a stick when
// it ends (so its final phase is true); step() leaves it pending for the next step.
//
// Stuck components are exact: the resolvent returns s itself, and when a row of H has a single
// non-zero entry the corresponding state entry is set so that H x + D u = s holds in floating point
// (an implicit scheme has no chattering; rounding would otherwise leave |v| ~ 1e-17).
//
// Recording is the caller's choice, through a MoreauSink (below):
//   ArcRecorder      fills a HybridArc: every k-th step, or events only (bounded memory);
//   CsvStreamRecorder writes samples (every k-th step) and events to streams as they happen;
//   your own sink    any class deriving from MoreauSink (on_step / on_phase_change).
// The HybridArc& overloads are shorthands for an ArcRecorder with options.record_every.
//
//   MoreauOptions opt;  opt.h = 1e-3;  opt.t_end = 10.0;
//   const LureInclusion relay{.system = relay_system, .map = SignMap(-1, 1)};
//   MoreauState state = make_moreau_state(relay, x0);
//   HybridArc arc;
//   MoreauSummary s = simulate_moreau(relay, state, opt, arc);
//   fmt::print("{}\n", s.brief_report());
//
// Online use (an observer stepped at its sample rate; nothing is recorded, nothing allocated):
//   MoreauStepper stepper(inclusion, opt);               // validates and factorizes once
//   MoreauState s = make_moreau_state(inclusion, x0);
//   for (;;) { stepper.step(s, u_now, u_next); use(s.x); }  // or stepper.step(s) with s.input
//
// Linear algebra (MoreauOptions::linear_algebra). The dense path forms W, the propagator
// W (I + h (1 - theta) A) and M once per step size: a step costs O(n^2), a Newton iteration
// O(l^3). The sparse path (large sparse systems: chains, meshes) never forms W: x_free comes from a
// band LU of I - h theta A (reverse Cuthill-McKee order), and the same semismooth Newton runs in
// (x, lambda) on the augmented system [[I - h theta A, h G], [(I - S) H, -S diag(M)]] (S: the
// resolvent derivatives), refactorized only when S changes; for a chain of N masses with a
// contact each a step is O(N). Both paths give the same iterates up to rounding (states agree to
// ~1e-12, phase logs label for label). `automatic` picks the sparse path when n >= 32, A has at
// most 10 % non-zero entries and the band of the reordered augmented system takes at most a
// quarter of its dense storage. The sparse step loop allocates nothing either (band storage is
// sized once; Eigen's SparseLU is not used because its factorize and solve allocate per call).
//
//   MoreauOptions opt;  opt.linear_algebra = MoreauLinearAlgebra::sparse;   // force it (any system)
//
// Misuse throws: invalid options or state (ArgumentError), an inconsistent system or a map that is
// not monotone (ModelError: the message gives the slope found and says a loop transformation is
// needed, see loop_transformation.hpp). The step loop allocates nothing beyond what its sink
// stores (an ArcRecorder: the arc's samples, reserved up front, and the first use of each event
// label and of each visited phase combination).
#include <functional>
#include <iosfwd>
#include <memory>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "hysim/core/input.hpp"
#include "hysim/core/context.hpp"
#include "hysim/core/hybrid_arc.hpp"
#include "hysim/core/lure_inclusion.hpp"
#include "hysim/core/set_valued/monotonicity.hpp"
#include "hysim/core/termination.hpp"

namespace hysim {

/// Which linear algebra the step uses (see "Linear algebra" above).
enum class MoreauLinearAlgebra { automatic, dense, sparse };

/// Where theta < 1 puts the set-valued law (see the split above): `split` applies the theta-rule
/// to each bounded component's continuous part and keeps its jumps implicit; `implicit` keeps the
/// whole law at the step end. For theta = 1 the two are the same scheme.
enum class MoreauLaw { split, implicit };
/// "split" or "implicit".
std::string_view to_string(MoreauLaw law);

/// Settings of the Moreau scheme: horizon, step size, theta, where the law goes, Newton limits, linear algebra, progress.
struct MoreauOptions {
  double t_end = 1.0;  ///< where simulate_moreau ends (finite); MoreauStepper's calls take their own end time
  double h = 1e-3;             ///< step size; the last step is shortened to land on t_end
  double theta = 1.0;          ///< in [1/2, 1]: 1 is backward Euler, 1/2 the trapezoidal rule (linear and smooth parts)
  MoreauLaw law = MoreauLaw::split;  ///< theta < 1: split the law (default) or keep it all implicit
  /// For the HybridArc& overloads: store every record_every-th step (phase changes and the ends of
  /// each advance_to always); 0 stores events only (memory bounded by the number of events).
  int record_every = 1;
  long max_steps = 100000000;  ///< refuse runs that would need more steps than this
  int newton_max_iterations = 50;  ///< l > 1 only
  double newton_tolerance = 1e-12;  ///< l > 1: |Phi|_inf <= tol (1 + |v_free|_inf)
  MoreauLinearAlgebra linear_algebra = MoreauLinearAlgebra::automatic;  ///< dense W, or band solves for large sparse systems
  MonotonicityScan monotonicity = {};  ///< how rho is checked before the run
  /// Called about every progress_interval_s seconds of wall time during a long advance_to (never
  /// for a run shorter than that): simulated time reached, jumps (phase changes) so far, steps so far.
  std::function<void(double t, long jumps, long steps)> progress = {};
  double progress_interval_s = 2.0;  ///< wall-clock seconds between progress calls, > 0

  /// Empty when valid, otherwise every problem, one per line.
  std::string validate() const;
};

/// The run-time state: everything that changes during a run. The system and the map stay const.
struct MoreauState {
  double t = 0.0;  ///< the time of the state
  Vector x;        ///< the state, n entries
  Vector lambda;             ///< the last multiplier (lambda_k in rho(v_k))
  std::vector<int> regions;  ///< the reported phase: regions[i] = region of component i (see the reversal rule)
  int jump_index = 0;        ///< phase changes reported so far (one per component change)
  InputSignal input = {};    ///< u(t); empty means u = 0
  /// The input contract's time scale (input.hpp): 0 not declared; else advance_to refuses a step
  /// h longer than it (a fixed step cannot resolve an input that changes within it).
  double input_time_scale = 0.0;
  /// Held-back arrivals at a set-valued point (the reversal rule): pending_point[i] is the region
  /// of the point component i reached on the step ending at pending_t (state pending_x), -1 if none.
  std::vector<int> pending_point;
  double pending_t = 0.0;  ///< the step end at which the held-back arrivals happened (meaningful while any_pending())
  Vector pending_x;        ///< the state at pending_t, where a held-back change is reported

  /// True if some component has a held-back arrival (pending_point[i] >= 0).
  bool any_pending() const;
};

/// A state at (t0, x0) with lambda the least-norm selection of rho(v0), v0 = H x0 + D u(t0), and the
/// regions of v0. For l = 1 with v0 on a set-valued point, the phase and lambda come from the
/// multiplier that would hold v still, H (A x0 + B u) / (H G): stick if it lies in rho(v0), else the
/// slip phase on the side it pushes to (as stick_slip_initial_mode() does for the automaton). Throws
/// ArgumentError on a dimension mismatch, non-finite x0 / t0 or an input time scale the contract
/// refuses (check_input_time_scale), ModelError as inclusion.validate().
MoreauState make_moreau_state(const LureInclusion& inclusion, const Vector& x0, double t0 = 0.0,
                              InputSignal input = {}, double input_time_scale = 0.0);

/// One reported phase change of one component (see the reversal rule for its time).
struct MoreauPhaseChange {
  double t = 0.0;      ///< the time it is reported at: the end t_{k+1} of the step where the component changed region
  int component = 0;   ///< i, the component that changed, in 0..l-1
  int from = 0;  ///< region before (ScalarSetValuedMap::region)
  int to = 0;    ///< region after
  int jump_index = 0;  ///< j before the change; after it, j + 1
  Eigen::Map<const Vector> x{nullptr, 0};  ///< the state at t (x- = x+)
};

/// Where a run reports. All calls come from the step loop: a sink that must stay allocation-free
/// must not allocate in them. `state` is the state after the step (its regions are the reported
/// phases; during on_phase_change they already include this change).
class MoreauSink {
 public:
  virtual ~MoreauSink() = default;
  /// Once at the start of each advance_to, with the state it starts from.
  virtual void on_start(const MoreauState& /*state*/) {}
  /// After every step, after the phase changes it reports. `last` is true for the final step of an advance_to.
  virtual void on_step(const MoreauState& state, bool last) = 0;
  /// Once per reported phase change, before the on_step of the step that reports it. `change.x`
  /// points into the state and is valid only during the call.
  virtual void on_phase_change(const MoreauPhaseChange& change, const MoreauState& state) = 0;
};

/// A sink that ignores everything (the recorder of step()).
class NullSink final : public MoreauSink {
 public:
  void on_step(const MoreauState&, bool) override {}
  void on_phase_change(const MoreauPhaseChange&, const MoreauState&) override {}
};

/// Fills a HybridArc: a sample every `every`-th step (0: none) and at the ends of each advance_to,
/// two samples and an event per phase change. Modes are phase combinations named on first visit
/// (DiagonalMap::phase_name, e.g. "slip+,stick"), so ModeIds are in order of first visit; mode_regions()
/// gives each one's regions. An arc from an earlier run of the same map is appended to.
///
///   HybridArc arc;
///   ArcRecorder events_only(arc, rho, 2, /*every=*/0);
///   stepper.advance_to(99.0, state, events_only);   // memory ~ number of events
class ArcRecorder final : public MoreauSink {
 public:
  /// Throws ArgumentError if every < 0, state_dim < 1, or `arc` holds another system's samples.
  ArcRecorder(HybridArc& arc, const DiagonalMap& rho, int state_dim, int every = 1);

  void on_start(const MoreauState& state) override;
  void on_step(const MoreauState& state, bool last) override;
  void on_phase_change(const MoreauPhaseChange& change, const MoreauState& state) override;

  /// Reserves room for `steps` more steps (what this recorder will keep of them) and `events` events.
  void reserve(long steps, long events);
  /// The arc being filled (the one passed to the constructor).
  HybridArc& arc() { return arc_; }
  /// The regions of mode q of the arc (q < arc().mode_names().size()).
  const std::vector<int>& mode_regions(ModeId q) const { return mode_regions_.at(q); }
  /// True if some component of mode q sticks.
  bool is_stick_mode(ModeId q) const;

 private:
  ModeId mode_of(const std::vector<int>& regions);

  HybridArc& arc_;
  const DiagonalMap& rho_;
  int every_;
  long steps_since_sample_ = 0;
  std::unordered_map<std::string, ModeId> modes_;  // phase name -> ModeId
  std::vector<std::vector<int>> mode_regions_;
  std::string name_buffer_;
  std::vector<std::size_t> labels_;  // per (component, from, to): arc label index + 1, 0 unknown
  int max_regions_ = 0;
  ModeId mode_ = 0;
};

/// Streams samples (every `every`-th step and the ends, as CSV rows t,j,mode,x0..) and events
/// (t,j,label,x0..) to two streams while the run goes; memory stays constant. Pass the
/// same stream twice to interleave, or a null pointer to skip either.
class CsvStreamRecorder final : public MoreauSink {
 public:
  /// Either stream may be null; the streams and `rho` must outlive the recorder. Throws ArgumentError if every < 0 or
  /// state_dim < 1.
  CsvStreamRecorder(std::ostream* samples, std::ostream* events, const DiagonalMap& rho, int state_dim, int every = 1);
  void on_start(const MoreauState& state) override;
  void on_step(const MoreauState& state, bool last) override;
  void on_phase_change(const MoreauPhaseChange& change, const MoreauState& state) override;

 private:
  void write_row(std::ostream& out, double t, int j, const MoreauState& state, ConstVectorRef x);

  std::ostream* samples_;
  std::ostream* events_;
  const DiagonalMap& rho_;
  int state_dim_;
  int every_;
  long steps_since_sample_ = 0;
  bool header_written_ = false;
  std::string name_, row_;
};

/// What a Moreau run (or one advance_to call) did: why it ended, where, its step, phase-change and Newton counts.
struct MoreauSummary {
  Termination termination = Termination::not_run;  ///< why the run ended
  std::string message = "simulate_moreau was never called";  ///< the termination in words ("reached t_end" or what failed)
  double t_final = 0.0;  ///< the time of the state at the end
  long steps = 0;        ///< steps completed (a failed step is not counted)
  long jumps = 0;                ///< phase changes, one per component change: the arc's jump count j
  long stick_steps = 0;          ///< steps that ended with at least one component stuck
  double max_step_residual = 0.0;  ///< max over steps of |v - v_free + M lambda| + dist(lambda, rho(v))
  long newton_iterations = 0;    ///< total semismooth Newton iterations (0 when M is triangular: substitution)
  double h_used = 0.0;       ///< options.h
  double theta_used = 1.0;   ///< options.theta
  MoreauLaw law_used = MoreauLaw::split;  ///< options.law
  double wall_time_s = 0.0;  ///< wall-clock time of the run (or call) [s]

  /// True if the run reached its end time.
  bool ok() const { return termination == Termination::reached_end_time; }
  /// One line: theta, h, the termination and message, and the counts.
  std::string brief_report() const;
  /// One line per figure.
  std::string full_report() const;
};

/// What one step did (step(), step_to()).
struct MoreauStepReport {
  bool ok = true;            ///< false: the Newton solve failed or the state became non-finite (state unchanged then)
  int iterations = 0;        ///< semismooth Newton iterations (coupled M), 1 for a substitution (l = 1, triangular M)
  double residual = 0.0;     ///< as MoreauSummary::max_step_residual, for this step
  int jumps = 0;             ///< phase changes reported by this step
};

/// Which linear algebra a MoreauStepper chose (MoreauStepper::linear_algebra()), for diagnostics.
struct MoreauLinearAlgebraInfo {
  bool sparse = false;             ///< the sparse path (band solves) rather than dense W
  int lower_bandwidth = 0;         ///< sparse: of the reordered Newton system [[I - h theta A, h G], [H, I]]
  int upper_bandwidth = 0;         ///< sparse: the upper bandwidth of that system
  long newton_factorizations = 0;  ///< sparse, l > 1: factorizations of the Newton system so far (one per new active set)
};

/// Runs state to options.t_end: MoreauStepper(inclusion, options).advance_to(options.t_end, ...).
MoreauSummary simulate_moreau(const LureInclusion& inclusion, MoreauState& state, const MoreauOptions& options,
                              HybridArc& arc);
/// The same, reporting to `sink` instead of filling an arc.
MoreauSummary simulate_moreau(const LureInclusion& inclusion, MoreauState& state, const MoreauOptions& options,
                              MoreauSink& sink);

/// The same scheme, set up once for many runs, for a run in pieces (co-simulation, restarts) or
/// for online stepping: the constructor validates the options and the inclusion, refuses a
/// non-monotone map and factorizes the step; advance_to() and step() then only step
/// (options.t_end is not used by them).
///
///   MoreauStepper stepper(inclusion, options);
///   for (double t = 0.1; t <= 10.0; t += 0.1) stepper.advance_to(t, state, arc);  // one arc, appended
class MoreauStepper {
 public:
  /// Keeps a copy of `inclusion`. Throws ArgumentError for invalid options, ModelError as inclusion.validate() and for a
  /// map that is not monotone.
  MoreauStepper(const LureInclusion& inclusion, const MoreauOptions& options);
  ~MoreauStepper();
  /// Moves the stepper and its factorizations; the moved-from stepper holds none and may only be assigned to or destroyed.
  MoreauStepper(MoreauStepper&&) noexcept;
  /// Moves the stepper and its factorizations; the moved-from stepper holds none and may only be assigned to or destroyed.
  MoreauStepper& operator=(MoreauStepper&&) noexcept;

  /// Advances `state` to t_end (>= state.t), reporting to `sink`. Returns what this call did (its
  /// steps, phase changes, Newton iterations, largest residual, wall time; t_final and the
  /// termination at its end), as EventDrivenSimulator::advance_to does; the stepper keeps no
  /// record of earlier calls (the run's state is the caller's MoreauState). Throws ArgumentError
  /// for a state of the wrong size, non-finite, or past t_end, and for options().h longer than
  /// the state's declared input_time_scale.
  MoreauSummary advance_to(double t_end, MoreauState& state, MoreauSink& sink);
  /// The same into `arc` (an ArcRecorder with options().record_every, reserved for the run).
  MoreauSummary advance_to(double t_end, MoreauState& state, HybridArc& arc);

  /// One step of size options().h from state.t, with u from state.input. Allocation-free; records
  /// nothing (phase tracking and the reversal rule still apply to state.regions / jump_index).
  /// The state must be sized for this system (as make_moreau_state() makes it); not checked here.
  /// Like advance_to, every single step refuses (ArgumentError) a step longer than the state's
  /// declared input time scale (input.hpp).
  MoreauStepReport step(MoreauState& state);
  /// The same with the input given: u_now = u(state.t), u_next = u(state.t + h) (size input_dim).
  MoreauStepReport step(MoreauState& state, ConstVectorRef u_now, ConstVectorRef u_next);
  /// One step landing on t_next > state.t (a step size other than h factorizes once per new size).
  MoreauStepReport step_to(double t_next, MoreauState& state);

  /// The stepper's own copy of the inclusion.
  const LureInclusion& inclusion() const { return inclusion_; }
  /// The options the stepper was made with.
  const MoreauOptions& options() const;
  /// Which path was chosen (dense or sparse), with the band widths and Newton factorizations of the sparse one.
  MoreauLinearAlgebraInfo linear_algebra() const;

 private:
  struct Impl;
  LureInclusion inclusion_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace hysim
