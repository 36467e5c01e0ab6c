#pragma once
// A hybrid automaton: what a hybrid system *is*. It is immutable once built; everything that
// changes during a run (time, state, active mode, jump counter, input signal) lives in a Context.
//
//   HybridAutomaton::Builder b(/*state_dim=*/2);
//   b.add_mode({.name = "flight",
//               .flow = [](double, ConstVectorRef x, ConstVectorRef, VectorRef dx) {
//                 dx[0] = x[1];
//                 dx[1] = -9.81;
//               }});
//   b.add_transition({.name = "impact", .from = "flight", .to = "flight",
//                     .guard = [](double, ConstVectorRef x, ConstVectorRef, VectorRef g) { g[0] = x[0]; },
//                     .direction = CrossingDirection::falling,
//                     .reset = [](double, ConstVectorRef xm, ConstVectorRef, VectorRef xp) {
//                       xp[0] = 0.0;
//                       xp[1] = -0.8 * xm[1];
//                     }});
//   const HybridAutomaton ball = b.build();  // validates; throws ModelError naming the culprit
//
// Semantics (shared by every solver):
//  - In mode q the state flows by xdot = f_q(t, x, u(t)).
//  - A transition from q is a guard g(t, x, u(t)) in R^k. It fires when any component crosses zero
//    in the transition's direction; then x+ = reset(t, x-, u(t)) and the mode becomes the target.
//    Guards, resets and invariants see the input exactly as flows do (a witness of the whole
//    context, as in Drake), so a forced model needs no copy of its input signal.
//  - An invariant c_q(t, x, u(t)) in R^r holds while every component is >= 0; a solver stops a run
//    whose state leaves the invariant of its mode without a transition firing, and refuses to start
//    one outside it. Modes that partition the state space (PWL regions, stick/slip) declare their
//    regions as invariants, which is what lets the initial mode follow from the state:
//  - Initial mode (make_context without a mode, initial_mode()): the modes whose invariant holds at
//    (t0, x0) within kInitialInvariantTolerance. A component on its boundary (|c_i| <= tolerance)
//    is decided by the flow of that mode: it is probed by RK4 over growing times
//    delta = 1e-10 ... 1e-2 (time units) and the first value of c_i beyond noise (1e-12 (1 + |x0|_inf))
//    gives its sign, i.e. the sign of the first non-vanishing Lie derivative of c_i along the flow.
//    A mode whose flow leaves its invariant is not admissible; one that stays on the boundary
//    (an equality, as v = s in stick) is. Exactly one admissible mode: that one; none or several:
//    ArgumentError / ModelError naming the modes and why.
//  - An optional output y = h(t, x, u) (same for all modes, or per mode) is what other components
//    see when automata are coupled.
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "hysim/core/context.hpp"
#include "hysim/core/crossing_direction.hpp"
#include "hysim/core/mode_graph.hpp"
#include "hysim/core/model_function.hpp"
#include "hysim/core/types.hpp"

namespace hysim {

class Context;

// (t, x, u, out): see model_function.hpp for why these are not plain std::function.
/// A mode's flow f_q: flow(t, x, u, xdot) writes xdot = f_q(t, x, u).
using FlowFunction = ModelFunction<model_function_roles::Flow, double, ConstVectorRef, ConstVectorRef, VectorRef>;
/// A mode's flow Jacobian: jacobian(t, x, u, dfdx) writes df_q/dx (state_dim x state_dim).
using FlowJacobian = ModelFunction<model_function_roles::Jacobian, double, ConstVectorRef, ConstVectorRef, MatrixRef>;
/// A transition's guard: guard(t, x, u, g) writes g (Transition::guard_dim components).
using GuardFunction = ModelFunction<model_function_roles::Guard, double, ConstVectorRef, ConstVectorRef, VectorRef>;
/// A transition's reset: reset(t, x_minus, u, x_plus) writes the state after the jump.
using ResetMap = ModelFunction<model_function_roles::Reset, double, ConstVectorRef, ConstVectorRef, VectorRef>;
/// A mode's invariant: invariant(t, x, u, c) writes c (Mode::invariant_dim components, all >= 0 inside).
using InvariantFunction = ModelFunction<model_function_roles::Invariant, double, ConstVectorRef, ConstVectorRef, VectorRef>;
/// An output h: output(t, x, u, y) writes y = h(t, x, u) (HybridAutomaton::output_dim() components).
using OutputFunction = ModelFunction<model_function_roles::Output, double, ConstVectorRef, ConstVectorRef, VectorRef>;

/// One discrete mode: its flow, and optionally the flow's Jacobian df/dx and an invariant.
struct Mode {
  std::string name;                ///< non-empty and unique in the automaton: how transitions, make_context and arcs name it
  FlowFunction flow = {};          ///< f_q: flow(t, x, u, xdot) writes xdot; required
  FlowJacobian jacobian = {};      ///< empty: solvers use difference quotients
  InvariantFunction invariant = {};  ///< empty: the whole state space
  int invariant_dim = 0;           ///< number of components of the invariant function
  OutputFunction output = {};      ///< empty: the automaton's common output (if any)
};

/// One edge of the mode graph.
struct Transition {
  std::string name;  ///< also the guard's name in event logs
  std::string from;           ///< name of the source mode
  std::string to;             ///< name of the target mode (may be `from`: a self-loop, as the bouncing ball's impact)
  GuardFunction guard = {};   ///< guard(t, x, u, g) writes g in R^guard_dim; required unless time-triggered, then empty
  int guard_dim = 1;          ///< number of guard components (>= 1); each one is a root function of the source mode
  CrossingDirection direction = CrossingDirection::either;  ///< which zero crossings of a guard component fire it
  ResetMap reset = {};  ///< empty: identity
  /// When several guards are found crossing at the same time, the transition with the highest
  /// priority fires; equal priorities go by declaration order (earlier first).
  int priority = 0;
  /// For a guard that depends on t explicitly (not only through x and u): the longest interval
  /// on which it may be on its firing side unnoticed. While the source mode is active, solvers
  /// sample the guard at least this often (0: not declared; see also Context::set_input).
  double time_scale = 0.0;
  /// Time-triggered transition (period > 0): fires exactly at t = phase + k period (k integer)
  /// while its source mode is active, without a guard or root-finding (a sampler, a zero-order
  /// hold, a digital observer's update). `guard` must then be empty.
  double period = 0.0;
  double phase = 0.0;  ///< of a time-triggered transition: the offset of its firing times phase + k period (finite)

  /// True for a time-triggered transition (period > 0), which fires on the clock instead of by a guard.
  bool time_triggered() const { return period > 0.0; }
};

/// An immutable hybrid automaton: modes, transitions and an optional output, made by a Builder (see above).
class HybridAutomaton {
 public:
  class Builder;

  /// The dimension n of the state x (>= 1).
  int state_dim() const { return state_dim_; }
  /// The dimension of the input u(t) (0: no input).
  int input_dim() const { return input_dim_; }
  /// The dimension of the output y (0: no output, Builder::set_output not called).
  int output_dim() const { return output_dim_; }

  /// The number of modes; ModeIds run from 0 to mode_count() - 1 in the order they were added.
  std::size_t mode_count() const { return modes_.size(); }
  /// The mode with this ModeId (std::out_of_range for an unknown one).
  const Mode& mode(ModeId id) const { return modes_.at(id); }
  /// Throws ModelError listing the valid names if `name` is not a mode.
  ModeId mode_id(std::string_view name) const;
  /// The mode names, indexed by ModeId (a new vector on each call).
  std::vector<std::string> mode_names() const;

  /// The number of transitions; TransitionIds run from 0 in the order they were added.
  std::size_t transition_count() const { return transitions_.size(); }
  /// The transition with this TransitionId (std::out_of_range for an unknown one).
  const Transition& transition(TransitionId id) const { return transitions_.at(id); }
  /// The ModeId of the transition's source mode (its `from`).
  ModeId transition_source(TransitionId id) const { return sources_.at(id); }
  /// The ModeId of the transition's target mode (its `to`).
  ModeId transition_target(TransitionId id) const { return targets_.at(id); }
  /// The transitions leaving `mode`, highest priority first (the order solvers resolve ties in).
  std::span<const TransitionId> transitions_from(ModeId mode) const { return outgoing_.at(mode); }
  /// Sum of guard_dim over transitions_from(mode): the number of root functions in that mode.
  int guard_dim(ModeId mode) const { return guard_dims_.at(mode); }
  /// The largest guard_dim(mode) over all modes (0 without transitions): the root functions a solver makes room for.
  int max_guard_dim() const { return max_guard_dim_; }

  /// The mode graph: modes are vertices, transitions are edges (vertex/edge index = ModeId/TransitionId).
  const ModeGraph& graph() const { return graph_; }
  /// Graphviz DOT text of the mode graph, edges labelled with guard names and directions.
  std::string to_dot(std::string_view graph_name = "hybrid_automaton") const;

  /// Why this automaton needs a constant input (Builder::require_constant_input), empty if it
  /// takes any. make_context and the event-driven solvers refuse another signal with it.
  const std::string& constant_input_reason() const { return constant_input_reason_; }
  /// Throws ArgumentError, starting with `caller`, if the automaton needs a constant input and
  /// `input` is not one (is_constant_input).
  void check_input(const InputSignal& input, std::string_view caller) const;

  /// Evaluates the output y = h_q(t, x, u) of `mode`; throws ModelError if the automaton has none.
  void output(ModeId mode, double t, ConstVectorRef x, ConstVectorRef u, VectorRef y) const;

  /// A context for a run starting in `mode` at (t0, x0) under `input` (empty: u = 0) with its
  /// time scale (Context::set_input; 0: not declared). Throws ArgumentError on a dimension
  /// mismatch, a non-finite x0, a time-varying input to an automaton that needs a constant one
  /// (check_input), or an x0 outside the mode's invariant (a component below
  /// -kInitialInvariantTolerance), naming the mode and the component.
  Context make_context(std::string_view mode, const Vector& x0, double t0 = 0.0, InputSignal input = {},
                       double input_time_scale = 0.0) const;
  /// A context whose mode follows from the state: initial_mode(t0, x0, input).
  Context make_context(const Vector& x0, double t0 = 0.0, InputSignal input = {}, double input_time_scale = 0.0) const;

  /// The mode a run at (t0, x0) under `input` starts in (see "Initial mode" above). Throws
  /// ArgumentError if no mode admits x0 (listing each mode's violated component), ModelError if
  /// several do (listing them: declare invariants that separate them, or name the mode).
  ModeId initial_mode(double t0, const Vector& x0, const InputSignal& input = {}) const;
  /// Every mode that admits (t0, x0) under `input` by that rule, in ModeId order (initial_mode's
  /// candidates: one for a state the invariants decide, several in an overlap such as a
  /// hysteresis band, none for a state no mode allows). Throws ArgumentError for a wrong-sized or
  /// non-finite x0 or t0.
  std::vector<ModeId> admissible_modes(double t0, const Vector& x0, const InputSignal& input = {}) const;

  /// |c_i| at or below this is "on the boundary" of an invariant when a run starts.
  static constexpr double kInitialInvariantTolerance = 1e-9;

  /// Identifies the automaton a Context was made by (copies of an automaton share it).
  std::uint64_t id() const { return id_; }

 private:
  HybridAutomaton() = default;

  int state_dim_ = 0;
  int input_dim_ = 0;
  int output_dim_ = 0;
  std::vector<Mode> modes_;
  std::vector<Transition> transitions_;
  std::vector<ModeId> sources_, targets_;
  std::vector<std::vector<TransitionId>> outgoing_;
  std::vector<int> guard_dims_;
  int max_guard_dim_ = 0;
  OutputFunction common_output_;
  std::string constant_input_reason_;
  ModeGraph graph_;
  std::uint64_t id_ = 0;
};

/// Collects modes and transitions, then validates them all at once in build().
class HybridAutomaton::Builder {
 public:
  /// A builder for an automaton with `state_dim` states and `input_dim` inputs; throws ModelError for
  /// state_dim < 1 or input_dim < 0.
  explicit Builder(int state_dim, int input_dim = 0);

  /// Adds a mode (its ModeId is the number of modes added before it); build() checks it.
  Builder& add_mode(Mode mode);
  /// Adds a transition; its modes are looked up by name in build(), so they may be added after it.
  Builder& add_transition(Transition transition);
  /// An output y = h(t, x, u) in R^output_dim shared by all modes (a mode's own output overrides it).
  /// Without a function every mode must define its own output.
  Builder& set_output(int output_dim, OutputFunction output = {});
  /// Declares that the automaton's flows are exact only under a constant input (an empty signal
  /// or constant_input(u)); `reason` says why and what to do instead, and is the message with
  /// which make_context and the solvers refuse any other signal.
  Builder& require_constant_input(std::string reason);

  /// Checks the model and returns the automaton. Throws ModelError naming the culprit for: no
  /// modes, duplicate names, a mode without a flow, a transition with an unknown source or target
  /// mode, without a guard, or with guard_dim < 1, a negative invariant_dim, an invariant_dim
  /// without an invariant function, per-mode outputs without an output dimension, or an output
  /// dimension with a mode that has no output (neither its own nor a common one).
  HybridAutomaton build() const;

 private:
  int state_dim_;
  int input_dim_;
  int output_dim_ = 0;
  OutputFunction common_output_;
  std::string constant_input_reason_;
  std::vector<Mode> modes_;
  std::vector<Transition> transitions_;
};

}  // namespace hysim
