#pragma once
// A point moving at constant velocity inside the box [0, w] x [0, h], reflected by the walls:
// state x = (px, py, vx, vy), one mode "free", four transitions "right", "top", "left", "bottom".
// Sent along the diagonal of a square it hits the corners, where two guards cross at the same
// instant: the higher-priority wall ("right"/"left" over "top"/"bottom") fires first, then the
// other fires at the same time from the target mode, so a corner gives two jumps at one t. The
// invariant of "free" is the box itself, so make_context(x0) refuses a point outside it.
//
//   auto box = hysim::models::box_billiard({});
//   auto ctx = box.make_context((hysim::Vector(4) << 0.5, 0.5, 1.0, 1.0).finished());   // "free"
#include "hysim/core/hybrid_automaton.hpp"

namespace hysim::models {

/// Parameters of box_billiard(): the size of the box [0, width] x [0, height].
struct BoxBilliardParameters {
  double width = 1.0;   ///< extent of the box along px [m], > 0
  double height = 1.0;  ///< extent of the box along py [m], > 0
};

/// The automaton (mode "free", four wall transitions). Throws ModelError unless width and height are > 0.
HybridAutomaton box_billiard(const BoxBilliardParameters& parameters = {});

}  // namespace hysim::models
