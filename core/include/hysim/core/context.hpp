#pragma once
// The state of one run of a HybridAutomaton: time t, jump counter j, active mode q, state x and
// the input signal u(t). Solvers take `const HybridAutomaton&` plus a `Context&` and advance the
// context in place, so a run can be resumed, restarted or copied to branch off.
//
//   Context ctx = ball.make_context("flight", Vector::Constant(2, 0.0) /* x0 */);
//   ctx.set_input([](double t, VectorRef u) { u[0] = std::sin(t); }, /*time_scale=*/0.05);  // input_dim() == 1
//   // or in one call: ball.make_context("flight", x0, 0.0, input, /*input_time_scale=*/0.05)
//
// The input and its time scale follow the one input contract of every paradigm (input.hpp).
#include <cstdint>
#include <functional>

#include "hysim/core/input.hpp"
#include "hysim/core/model_function.hpp"
#include "hysim/core/types.hpp"

namespace hysim {

class HybridAutomaton;

/// The mutable state (t, j, q, x, u) of one run of a HybridAutomaton, made by HybridAutomaton::make_context and
/// advanced in place by a solver.
class Context {
 public:
  /// The current time t (in the model's time unit).
  double time() const { return time_; }
  /// The jump counter j: the number of jumps so far (the event-driven solver adds one per transition fired).
  int jump_index() const { return jump_index_; }
  /// The active mode q, a ModeId of the automaton that made this context.
  ModeId mode() const { return mode_; }
  /// The current state x, with the automaton's state_dim() entries.
  const Vector& state() const { return state_; }
  /// The input signal u(t) set by set_input or make_context; empty means u = 0.
  const InputSignal& input() const { return input_; }
  /// The number of input entries u(t) has: the automaton's input_dim().
  int input_dim() const { return input_dim_; }

  /// Throws ArgumentError if `x` has the wrong size or a non-finite entry.
  void set_state(const Vector& x);
  /// Moves the run to time t; throws ArgumentError if t is not finite.
  void set_time(double t);
  /// Throws ArgumentError if `mode` is out of range for the automaton that made this context.
  void set_mode(ModeId mode);
  /// Sets the jump counter (unchecked); the event-driven solver writes back the j it reached.
  void set_jump_index(int j) { jump_index_ = j; }
  /// An empty signal means u(t) = 0. `time_scale` is the input contract's (input.hpp): the
  /// event-driven solver samples every guard of a system with inputs at least every time_scale
  /// (and limits its step to it), so a guard window on its firing side longer than time_scale is
  /// never missed. 0 declares nothing (the solver warns if a guard is seen to vary with time).
  /// Throws ArgumentError (check_input_time_scale) unless time_scale is 0 or positive and finite.
  void set_input(InputSignal u, double time_scale = 0.0);
  /// The time_scale given to set_input (0: none declared).
  double input_time_scale() const { return input_time_scale_; }

  /// Evaluates u(t) into `u`, or zeros it when no signal is set.
  void evaluate_input(double t, VectorRef u) const;

  /// Which automaton made this context; solvers refuse a context from another one.
  std::uint64_t automaton_id() const { return automaton_id_; }

 private:
  friend class HybridAutomaton;
  Context(std::uint64_t automaton_id, std::size_t mode_count, int input_dim, ModeId mode, Vector x0, double t0);

  std::uint64_t automaton_id_;
  std::size_t mode_count_;
  int input_dim_;
  double time_;
  int jump_index_ = 0;
  ModeId mode_;
  Vector state_;
  InputSignal input_;
  double input_time_scale_ = 0.0;
};

}  // namespace hysim
