#pragma once
// A bimodal continuous piecewise-linear system (eq. 1 of Doris et al. 2008):
//
//   xdot = A1 x + B u  if H^T x <= 0,     xdot = A2 x + B u  if H^T x > 0,     y = C x,
//
// continuous across the switching plane, i.e. A1 x = A2 x whenever H^T x = 0.
//
//   BimodalPwlSystem beam{.A1 = A1, .A2 = A2, .B = B, .C = C1, .H = H};
//   beam.validate();  // dimensions, finiteness, and continuity across ker H^T
#include "hysim/core/types.hpp"

namespace hysim {

struct BimodalPwlSystem {
  Matrix A1;  ///< n x n, active where H^T x <= 0 (mode index 0)
  Matrix A2;  ///< n x n, active where H^T x > 0 (mode index 1)
  Matrix B;   ///< n x m
  Matrix C;   ///< p x n
  Vector H;   ///< n, normal of the switching plane

  int state_dim() const { return static_cast<int>(A1.rows()); }
  int input_dim() const { return static_cast<int>(B.cols()); }
  int output_dim() const { return static_cast<int>(C.rows()); }

  /// Throws ModelError for inconsistent dimensions, non-finite entries, or a vector field that is
  /// discontinuous across ker H^T (A1 - A2 must be a multiple of H^T, i.e. (A1 - A2) = d H^T),
  /// with the relative size of the discontinuity in the message.
  void validate() const;
};

}  // namespace hysim

#include "hysim/core/hybrid_automaton.hpp"

namespace hysim {

/// The system as a hybrid automaton: modes "mode1" (H^T x <= 0, A1) and "mode2" (H^T x > 0, A2),
/// each with its region as invariant (-H^T x >= 0, H^T x >= 0), transitions "enter_mode2" (H^T x
/// rising through 0) and "enter_mode1" (falling), no resets, input u (B's columns), output y = C x.
/// Validates the system first. make_context(x0) picks the mode from H^T x0 (on the plane: the side
/// the flow moves into).
HybridAutomaton to_hybrid_automaton(const BimodalPwlSystem& system);

}  // namespace hysim
