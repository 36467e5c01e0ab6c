#pragma once
// The input contract: what every solver is told about u(t), in every paradigm, and what it
// does with it. An input is a signal and, optionally, its time scale:
//
//   signal      InputSignal u(t), writing input_dim() entries. Empty means u = 0. A constant
//               input is the signal constant_input(u) (a ConstantInput): solvers recognise a
//               constant input from the signal itself (is_constant_input), never from a time
//               scale, and may read it once instead of at every evaluation.
//   time scale  0: not declared. A positive finite T declares that u changes appreciably only
//               over times of about T (1/omega for sin(omega t)); nothing else is accepted
//               (check_input_time_scale: an infinite T is refused with the advice above).
//
// What each paradigm does with a declared T (it either carries it out or refuses):
//   event-driven (simulate_event_driven, EventDrivenSimulator): samples the guards of a system
//     with inputs at least every T and limits its step to T;
//   per-contact event-driven (ContactEventDriven): limits CVODE's step to T;
//   Moreau time-stepping (MoreauStepper): a fixed step h cannot resolve an input that changes
//     over less than a step, so a run with h > T is refused (take h <= T).
// A converter that needs a constant input (the stick/slip automaton and ContactEventDriven with
// a feedthrough D != 0, whose stuck multiplier ignores d(D u)/dt) refuses any other signal with
// an ArgumentError when the run is set up.
//
//   ctx.set_input(constant_input(Vector::Constant(1, 2.0)));          // u = 2 V, recognised as constant
//   ctx.set_input([](double t, VectorRef u) { u[0] = std::sin(3 * t); }, /*time_scale=*/1.0 / 3);
//   is_constant_input(ctx.input());                                   // false for the sine
#include <string_view>
#include <utility>

#include "hysim/core/model_function.hpp"
#include "hysim/core/types.hpp"

namespace hysim {

/// u(t): writes the input at time t into `u` (sized input_dim()).
using InputSignal = ModelFunction<model_function_roles::Input, double, VectorRef>;

/// u(t) = value for all t: the input of most inclusion examples (a belt speed, a motor voltage).
struct ConstantInput {
  Vector value;  ///< the constant u, input_dim() entries
  /// Writes `value` into `out`, whatever the time.
  void operator()(double, VectorRef out) const { out = value; }
};

/// The signal u(t) = u, wrapped as a ConstantInput so that is_constant_input recognises it.
inline InputSignal constant_input(Vector u) { return ConstantInput{std::move(u)}; }

/// True for an empty signal (u = 0) and for a ConstantInput.
bool is_constant_input(const InputSignal& u);

/// Throws ArgumentError, starting with `caller`, unless time_scale is 0 (not declared) or
/// positive and finite; an infinite one is told that constancy comes from the signal.
void check_input_time_scale(double time_scale, std::string_view caller);

}  // namespace hysim
