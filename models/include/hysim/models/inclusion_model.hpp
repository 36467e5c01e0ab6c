#pragma once
// A Lur'e differential inclusion ready to simulate: xdot in A x + B u - G rho(H x + D u) with a
// constant input u, an initial state and a default horizon. Both paradigms run it:
//
//   InclusionModel belt = belt_friction_model();
//   LoopTransformation lt = loop_transform(belt.system, belt.map);      // rho is not monotone
//   MoreauState st = make_moreau_state(lt.system, lt.map, belt.x0, 0.0, constant_input(belt.u));
//   simulate_moreau(lt.system, lt.map, st, options, arc);
//   HybridAutomaton ha = make_stick_slip_automaton(belt.system, belt.map.component_ptr(0), constant_input(belt.u));
#include <string>

#include "hysim/core/lure_system.hpp"
#include "hysim/core/set_valued/diagonal_map.hpp"

namespace hysim::models {

struct InclusionModel {
  std::string name;
  std::string description;
  LureSystem system;
  DiagonalMap map;
  Vector u;       ///< the constant input (size system.input_dim())
  Vector x0;
  double t_end = 10.0;  ///< a horizon that shows the model's behaviour
};

}  // namespace hysim::models
