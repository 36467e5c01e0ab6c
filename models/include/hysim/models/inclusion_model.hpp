#pragma once
// A Lur'e differential inclusion ready to simulate: xdot in A x + B u(t) - G rho(H x + D u) with
// its input signal u(t), an initial state and a default horizon. Both paradigms run it:
//
//   InclusionModel belt = belt_friction_model();
//   LoopTransformation lt = loop_transform(belt.inclusion);            // rho is not monotone
//   MoreauState st = make_moreau_state(lt.inclusion, belt.x0, 0.0, belt.input);
//   simulate_moreau(lt.inclusion, st, options, arc);
//   HybridAutomaton ha = stick_slip_automaton(belt);                    // l = 1 maps only
//   Context ctx = ha.make_context(belt.x0, 0.0, belt.input);            // mode from the state
//
// A constant input is one call: model.set_constant_input(Vector::Constant(1, 0.2)). The input
// and its time scale follow the input contract (input.hpp).
#include <string>

#include "hysim/core/context.hpp"
#include "hysim/core/hybrid_automaton.hpp"
#include "hysim/core/lure_inclusion.hpp"

namespace hysim::models {

/// A Lur'e differential inclusion with its input signal, initial state and default horizon, ready to simulate.
struct InclusionModel {
  std::string name;         ///< short identifier such as "belt-friction" (used in error messages and run records)
  std::string description;  ///< one line: the equations and the parameter values the model was built with
  LureInclusion inclusion;  ///< the system (A, B, C, G, H, D) and the set-valued map rho
  InputSignal input = {};  ///< u(t), writes inclusion.input_dim() entries; empty: u = 0
  /// The time over which u(t) changes appreciably (1/omega for sin(omega t)), for solvers that
  /// must not step over its features; 0: not declared (a constant input needs none).
  double input_time_scale = 0.0;
  Vector x0;            ///< initial state, inclusion.state_dim() entries
  double t_end = 10.0;  ///< a horizon that shows the model's behaviour

  /// u(t) = u for all t: input = constant_input(u), no time scale.
  void set_constant_input(Vector u);
  /// is_constant_input(input): no signal or a ConstantInput.
  bool input_is_constant() const { return is_constant_input(input); }
  /// u(t) as a vector of inclusion.input_dim() entries.
  Vector input_at(double t) const;
};

/// make_stick_slip_automaton() of a scalar-map model. Throws ModelError as
/// make_stick_slip_automaton() does, and if the map is not scalar.
HybridAutomaton stick_slip_automaton(const InclusionModel& model);

}  // namespace hysim::models
