#pragma once
// The mode graph of a hybrid automaton, as a Boost.Graph so users can run graph algorithms on it
// (reachability, cycles, strongly connected components) without copying it into another type.
#include <boost/graph/adjacency_list.hpp>
#include <string>

#include "hysim/core/crossing_direction.hpp"

namespace hysim {

struct ModeVertex {
  std::string name;
};

struct TransitionEdge {
  std::string guard;
  CrossingDirection direction = CrossingDirection::either;
  std::size_t transition = 0;  ///< TransitionId in the automaton
};

using ModeGraph = boost::adjacency_list<boost::vecS, boost::vecS, boost::bidirectionalS, ModeVertex, TransitionEdge>;

}  // namespace hysim
