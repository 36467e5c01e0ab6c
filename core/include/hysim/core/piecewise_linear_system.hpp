#pragma once
// Continuous piecewise-linear (PWL) systems, the plants of the switched observer (2) of Doris et
// al. 2008: N modes
//
//   xdot = A_j x + B u  in region j,   y = C x,
//
// where the regions are cut out by the boundaries {H^T x = 0} between neighbouring modes: a
// boundary (a, b, H) puts mode a on the side H^T x <= 0 and mode b on the side H^T x > 0, and
// region j is the set of x on j's side of every boundary that names j (the boundaries are linear,
// through the origin, as in (1)). A plane may border several neighbours (below: x1 = 0 borders
// both right-hand modes); give one boundary per pair of neighbours, and the automata switch into
// whichever region the state enters. Regions should not overlap (mode_of() takes the first); a
// point inside no region is a modelling error (mode_of() returns -1; the observers refuse it).
//
// PwlSystem is the one description every paradigm converts (to_hybrid_automaton here, the exact
// solver's SignSwitchedLinearSystem::from, the observers and their LMI design). The bimodal
// system (1) of the paper, BimodalPwlSystem, is the two-mode parameter set that makes one:
//
//   xdot = A1 x + B u  if H^T x <= 0,     xdot = A2 x + B u  if H^T x > 0,     y = C x.
//
//   BimodalPwlSystem beam{.A1 = A1, .A2 = A2, .B = B, .C = C1, .H = H};
//   PwlSystem two = PwlSystem::from(beam);   // modes "mode1" (H^T x <= 0), "mode2"; validates
//   // three modes: "left" (x1 <= 0), "lower_right" (x1 > 0, x2 <= 0), "upper_right" (x1 > 0, x2 > 0)
//   PwlSystem three{.A = {A0, A1, A1}, .B = B, .C = C,
//                   .boundaries = {{.mode_a = 0, .mode_b = 1, .H = e1}, {.mode_a = 1, .mode_b = 2, .H = e2},
//                                  {.mode_a = 0, .mode_b = 2, .H = e1}},
//                   .mode_names = {"left", "lower_right", "upper_right"}};
//   three.validate();                        // dimensions, finiteness, continuity across every boundary
//   int j = three.mode_of(x);                // 0, 1, 2 or -1
//   HybridAutomaton plant = to_hybrid_automaton(three);   // events "enter_lower_right", ...
#include <functional>
#include <string>
#include <vector>

#include "hysim/core/hybrid_automaton.hpp"
#include "hysim/core/types.hpp"

namespace hysim {

/// The bimodal system (1): the parameters of a two-mode PwlSystem (PwlSystem::from).
struct BimodalPwlSystem {
  Matrix A1;  ///< n x n, active where H^T x <= 0 (mode index 0)
  Matrix A2;  ///< n x n, active where H^T x > 0 (mode index 1)
  Matrix B;   ///< n x m
  Matrix C;   ///< p x n
  Vector H;   ///< n, normal of the switching plane

  /// n, the rows of A1.
  int state_dim() const { return static_cast<int>(A1.rows()); }
  /// m, the columns of B.
  int input_dim() const { return static_cast<int>(B.cols()); }
  /// p, the rows of C.
  int output_dim() const { return static_cast<int>(C.rows()); }

  /// Throws ModelError for inconsistent dimensions, non-finite entries, or a vector field that is
  /// discontinuous across ker H^T (A1 - A2 must be a multiple of H^T, i.e. (A1 - A2) = d H^T),
  /// with the relative size of the discontinuity in the message.
  void validate() const;
};

/// A boundary {x : H^T x = 0} between two modes; continuity: A_a - A_b = d H^T for some d.
struct PwlBoundary {
  int mode_a = 0;  ///< on the side H^T x <= 0
  int mode_b = 1;  ///< on the side H^T x > 0
  Vector H;        ///< n, the normal of the plane (non-zero), pointing into mode_b's side
};

/// N linear modes xdot = A_j x + B u, y = C x, in regions cut out by the boundaries: the PWL description every paradigm converts.
struct PwlSystem {
  std::vector<Matrix> A;                ///< one n x n matrix per mode
  Matrix B;                             ///< n x m (may have 0 columns)
  Matrix C;                             ///< p x n
  std::vector<PwlBoundary> boundaries;  ///< mode_a on H^T x <= 0, mode_b on H^T x > 0
  std::vector<std::string> mode_names = {};  ///< empty: "mode1", ..., "modeN"

  /// The bimodal system (1): modes "mode1" (A1, H^T x <= 0) and "mode2" (A2), one boundary H.
  /// Validates `system` first.
  static PwlSystem from(const BimodalPwlSystem& system);

  /// N, the number of matrices in A.
  int mode_count() const { return static_cast<int>(A.size()); }
  /// n, the rows of the first A (0 without modes).
  int state_dim() const { return A.empty() ? 0 : static_cast<int>(A.front().rows()); }
  /// m, the columns of B (0: no input).
  int input_dim() const { return static_cast<int>(B.cols()); }
  /// p, the rows of C.
  int output_dim() const { return static_cast<int>(C.rows()); }
  /// mode_names[j], or "mode<j+1>" when no names were given.
  std::string mode_name(int j) const;
  /// The label of the event by which the state enters region j: "enter_<mode_name(j)>". Every
  /// converter names its events by it, so the logs of all paradigms compare label by label.
  std::string entry_label(int j) const;

  /// The region x lies in (the first, should regions overlap), or -1 if it lies in none.
  /// Allocation-free.
  int mode_of(ConstVectorRef x) const;

  /// Throws ModelError naming the culprit: fewer than two modes, mismatched dimensions,
  /// non-finite data, no boundary, a boundary with an unknown mode, the same mode twice or a zero
  /// H, a vector field discontinuous across a boundary, or a number of mode names different from
  /// the number of modes.
  void validate() const;
};

/// The system as a hybrid automaton, input u, output y = C x: mode j named mode_name(j), with
/// its region as invariant (so make_context(x0) picks the mode from x0; on a plane, the side the
/// flow moves into) and its constant Jacobian A_j; between neighbours a, b the transitions
/// entry_label(b) (a -> b) and entry_label(a) (b -> a), each firing when the state enters the
/// target's region. For PwlSystem::from(bimodal): "mode1", "mode2", "enter_mode2" (H^T x rising
/// through 0) and "enter_mode1" (falling). Validates the system first.
HybridAutomaton to_hybrid_automaton(const PwlSystem& system);

/// The modes and transitions of to_hybrid_automaton(system), with other linear flows: mode j gets
/// flow_of(j) and the constant Jacobian jacobian_of(j). For automata that share the system's
/// regions and names but not its flow: the switched observer, whose mode is the region of its
/// estimate. `system` must be valid.
void add_pwl_modes_and_transitions(const PwlSystem& system, HybridAutomaton::Builder& builder,
                                   const std::function<FlowFunction(int mode)>& flow_of,
                                   const std::function<Matrix(int mode)>& jacobian_of);

}  // namespace hysim
