#pragma once
// The mode graph of a hybrid automaton, as a Boost.Graph so users can run graph algorithms on it
// (reachability, cycles, strongly connected components) without copying it into another type.
#include <boost/graph/adjacency_list.hpp>
#include <string>

#include "hysim/core/crossing_direction.hpp"

namespace hysim {

/// The property of a mode graph vertex: the mode it stands for.
struct ModeVertex {
  std::string name;  ///< the mode's name (Mode::name)
};

/// The property of a mode graph edge: the transition it stands for.
struct TransitionEdge {
  std::string guard;  ///< the transition's name (Transition::name), which is also its guard's name in event logs
  CrossingDirection direction = CrossingDirection::either;  ///< the transition's crossing direction
  std::size_t transition = 0;  ///< TransitionId in the automaton
};

/// Bidirectional Boost.Graph adjacency_list of an automaton: vertex descriptor = ModeId (modes in declaration order), one edge
/// per transition with TransitionEdge as its property (its `transition` is the TransitionId); self-loops and parallel edges allowed.
using ModeGraph = boost::adjacency_list<boost::vecS, boost::vecS, boost::bidirectionalS, ModeVertex, TransitionEdge>;

}  // namespace hysim
