#pragma once
// A first-order linear complementarity system (LCS): the one description of
//
//   x' = A x + B lambda + e0 + E u(t),
//   w  = C x + D lambda + f0 + F u(t),     0 <= w  ⊥  lambda >= 0,
//
// x in R^n, k complementarity pairs (w_i, lambda_i). D is the multiplier feedthrough: a
// non-diagonal D couples the pairs algebraically, as the diodes of a bridge do, which a Lur'e
// inclusion with a diagonal map cannot express. Electrical circuits with ideal diodes and
// switches, and power converters, are LCS: per diode, either its current or its reverse
// voltage is a lambda and the other is its w, chosen so that the relations are explicit.
//
// Each pair has a name and a phase, "on" or "off". A pair is on when lambda_i > 0 if its
// multiplier is the quantity that flows when on (a diode's current), or when lambda_i = 0 if its
// multiplier is the one that vanishes when on (a diode's reverse voltage): set
// ComplementarityPair::on_when_multiplier_positive accordingly. The modes of a run are the sets of
// pairs that are on: "off" (none) or "D1+D4".
//
// The time-stepping scheme (solvers/time_stepping, complementarity_stepping.hpp) solves each
// step's LCP with Lemke's method (lemke.hpp), which needs no symmetry: a run is well posed when
// that LCP has a solution, which it has for every step if D + h C (I - h theta A)^{-1} B is
// copositive-plus (a passive circuit's D is monotone, D + D^T >= 0).
//
//   LinearComplementaritySystem rc;            // a capacitor charged through a diode, say
//   rc.A = ...; rc.B = ...; rc.C = ...; rc.D = ...;
//   rc.pairs = {{"D1", true}};
//   rc.validate();                             // throws ModelError naming each problem
//
// Empty e0, f0, E and F mean zero.
#include <string>
#include <vector>

#include "hysim/core/types.hpp"

namespace hysim {

/// One complementarity pair (w_i, lambda_i), such as a diode: its name and which sign of lambda_i means "on".
struct ComplementarityPair {
  std::string name;  ///< non-empty and unique: used in mode names ("D1+D4") and event labels ("D1:off->on")
  bool on_when_multiplier_positive = true;  ///< see above
};

/// A first-order linear complementarity system (see above): its matrices, offsets and pairs.
struct LinearComplementaritySystem {
  Matrix A;          ///< n x n
  Matrix B;          ///< n x k
  Matrix C;          ///< k x n
  Matrix D;          ///< k x k, the multiplier feedthrough
  Vector e0 = {};    ///< n constant drift (empty: none)
  Vector f0 = {};    ///< k constant offset of w (empty: none)
  Matrix E = {};     ///< n x m: the input's effect on x' (empty: none)
  Matrix F = {};     ///< k x m: the input's effect on w (empty: none)
  std::vector<ComplementarityPair> pairs = {};  ///< k pairs, or empty for "p0", "p1", ... (on when lambda > 0)

  /// n, the rows of A.
  int state_dim() const { return static_cast<int>(A.rows()); }
  /// k, the number of complementarity pairs: the rows of D.
  int pair_count() const { return static_cast<int>(D.rows()); }
  /// The number of input entries: E.cols() or F.cols() (validate() requires them to agree).
  int input_dim() const;

  /// Throws ModelError, the message starting "LinearComplementaritySystem:" and listing every
  /// problem, for a wrong dimension, a non-finite entry, E and F with different input counts, or
  /// pair names that are not k distinct non-empty names.
  void validate() const;

  /// The name of pair i: pairs[i].name, or "p<i>" when pairs is empty.
  std::string pair_name(int i) const;
  /// Whether pair i is on at this multiplier value (see above).
  bool pair_on(int i, double lambda) const;
  /// The mode name of the pairs marked on: "off" or "D1+D4", written into `name` (capacity reused).
  void append_mode_name(const std::vector<char>& on, std::string& name) const;
  /// The event label of pair i switching on or off: "D1:off->on", "D1:on->off".
  std::string switch_label(int i, bool to_on) const;
};

}  // namespace hysim
