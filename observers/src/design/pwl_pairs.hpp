#pragma once
// The ordered mode pairs of a PWL observer problem: each boundary (a, b) gives "plant in a,
// estimate in b" and "plant in b, estimate in a", in that order. Internal.
#include <string>
#include <vector>

#include "hysim/observers/pwl_observer_design.hpp"

namespace hysim::design_detail {

struct OrderedPair {
  int plant_mode = 0;
  int estimate_mode = 0;
  int boundary = 0;
  Vector H;
};

inline std::vector<OrderedPair> ordered_pairs(const PwlSystem& problem) {
  std::vector<OrderedPair> pairs;
  for (std::size_t k = 0; k < problem.boundaries.size(); ++k) {
    const PwlBoundary& b = problem.boundaries[k];
    pairs.push_back({b.mode_a, b.mode_b, static_cast<int>(k), b.H});
    pairs.push_back({b.mode_b, b.mode_a, static_cast<int>(k), b.H});
  }
  return pairs;
}

/// "(4a)"/"(4b)" for the paper's bimodal case, a description otherwise.
inline std::string pair_name(const PwlSystem& problem, const OrderedPair& pair) {
  if (problem.A.size() == 2 && problem.boundaries.size() == 1) return pair.estimate_mode == 1 ? "(4a)" : "(4b)";
  return "plant in mode " + std::to_string(pair.plant_mode + 1) + ", estimate in mode " + std::to_string(pair.estimate_mode + 1);
}

}  // namespace hysim::design_detail
