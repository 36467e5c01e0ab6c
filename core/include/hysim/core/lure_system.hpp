#pragma once
// A Lur'e system with a set-valued feedback (eq. 9 of Doris et al. 2008, with a feedthrough D):
//
//   xdot in A x + B u - G rho(H x + D u),   y = C x,
//
// x in R^n, u in R^m, y in R^p, rho : R^l -> 2^(R^l). This struct is only the linear part; the map
// rho is a SetValuedMap and the pair is simulated by a time-stepping solver (or turned into a
// hybrid automaton for an event-driven one).
//
//   LureSystem rotor{.A = A, .B = B, .C = C, .G = G, .H = H};
//   rotor.validate();  // throws ModelError("LureSystem: G is 3x2 but H is 1x3 ...")
#include "hysim/core/types.hpp"

namespace hysim {

/// The linear part (A, B, C, G, H, D) of a Lur'e system with set-valued feedback (see above).
struct LureSystem {
  // Every member has a default, so a designated initializer may leave out what a system does
  // not have (no input, no output, no feedthrough) without -Wmissing-field-initializers.
  Matrix A = {};  ///< n x n
  Matrix B = {};  ///< n x m (may have 0 columns: no input)
  Matrix C = {};  ///< p x n (may have 0 rows: no output)
  Matrix G = {};  ///< n x l, full column rank
  Matrix H = {};  ///< l x n
  Matrix D = {};  ///< l x m; empty means zero

  /// n, the rows of A.
  int state_dim() const { return static_cast<int>(A.rows()); }
  /// m, the columns of B (0: no input).
  int input_dim() const { return static_cast<int>(B.cols()); }
  /// p, the rows of C (0: no output).
  int output_dim() const { return static_cast<int>(C.rows()); }
  /// l, the columns of G: the dimension of the multiplier rho(H x + D u).
  int multiplier_dim() const { return static_cast<int>(G.cols()); }

  /// Throws ModelError naming the first inconsistent matrix (dimensions, NaN/Inf, rank of G).
  void validate() const;
};

}  // namespace hysim
