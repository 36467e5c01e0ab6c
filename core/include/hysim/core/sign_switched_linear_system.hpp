#pragma once
// Linear dynamics switched by the signs of k linear functions of the state, the description the
// exact PWL solver (hysim/solvers/pwl_exact.hpp) propagates: mode index q has bit (k - 1 - i)
// set iff H_i^T x > 0 (the first plane varies slowest, as the product modes of couple() do), and
//
//   x' = A[q] x + b u(t),   u scalar.
//
// Continuity across the planes is not required: a plant and its switched observer stacked,
// z = [x; xhat], is discontinuous across H^T xhat = 0 when L1 != L2 (observers build that one,
// sign_switched_plant_and_observer in hysim/observers/pwl_observer_automaton.hpp). The state is
// continuous, switches need a transversal crossing (the exact solver stops a run sliding on a plane as zeno).
// Mode names and event labels are carried along so that a run's log compares label by label with
// the event-driven run of the automaton the system was made from.
//
//   SignSwitchedLinearSystem s = SignSwitchedLinearSystem::from(PwlSystem::from(beam));
//   // s.planes = {H}, s.A = {A1, A2}, s.mode_names = {"mode1", "mode2"},
//   // s.rising_labels = {"enter_mode2"}, s.falling_labels = {"enter_mode1"}
#include <string>
#include <vector>

#include "hysim/core/piecewise_linear_system.hpp"
#include "hysim/core/types.hpp"

namespace hysim {

/// Linear dynamics x' = A[q] x + b u switched by the signs of H_i^T x: what the exact PWL solver propagates (see above).
struct SignSwitchedLinearSystem {
  std::vector<Vector> planes;           ///< H_i, k of them
  std::vector<Matrix> A;                ///< 2^k matrices, n x n
  Vector b;                             ///< n, the input column
  std::vector<std::string> mode_names;  ///< 2^k
  std::vector<std::string> rising_labels;   ///< per plane: H_i^T x crosses 0 upwards
  std::vector<std::string> falling_labels;  ///< per plane: downwards

  /// n, the entries of b.
  int state_dim() const { return static_cast<int>(b.size()); }
  /// Throws ModelError naming the culprit: sizes, non-finite entries, a zero plane, a mode count
  /// other than 2^k, missing names.
  void validate() const;

  /// A PWL system of two modes and one boundary with one input, its modes and labels those of
  /// to_hybrid_automaton(system). Throws ModelError for an invalid system, more modes or
  /// boundaries, or another number of inputs.
  static SignSwitchedLinearSystem from(const PwlSystem& system);
};

}  // namespace hysim
