#pragma once
// A continuous piecewise-linear system with N modes, the setting of the switched observer (2)
// beyond two modes:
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
//   // three modes: "left" (x1 <= 0), "lower_right" (x1 > 0, x2 <= 0), "upper_right" (x1 > 0, x2 > 0)
//   PwlSystem three{.A = {A0, A1, A1}, .B = B, .C = C,
//                    .boundaries = {{.mode_a = 0, .mode_b = 1, .H = e1}, {.mode_a = 1, .mode_b = 2, .H = e2},
//                                   {.mode_a = 0, .mode_b = 2, .H = e1}},
//                    .mode_names = {"left", "lower_right", "upper_right"}};
//   PwlSystem beam = PwlSystem::from(models::paper_beam().system());  // modes 0 (H^T x <= 0), 1
//   beam.validate();              // dimensions, finiteness, continuity across every boundary
//   int j = beam.mode_of(x);      // 0 or 1
#include <string>
#include <vector>

#include "hysim/core/piecewise_linear_system.hpp"
#include "hysim/core/types.hpp"
#include "hysim/observers/pwl_observer_design.hpp"

namespace hysim {

struct PwlSystem {
  std::vector<Matrix> A;                ///< one n x n matrix per mode
  Matrix B;                             ///< n x m (may have 0 columns)
  Matrix C;                             ///< p x n
  std::vector<PwlBoundary> boundaries;  ///< mode_a on H^T x <= 0, mode_b on H^T x > 0
  std::vector<std::string> mode_names = {};  ///< empty: "mode1", ..., "modeN"

  /// The bimodal system (1): modes "mode1" (A1, H^T x <= 0) and "mode2" (A2), one boundary H.
  static PwlSystem from(const BimodalPwlSystem& system);

  int mode_count() const { return static_cast<int>(A.size()); }
  int state_dim() const { return A.empty() ? 0 : static_cast<int>(A.front().rows()); }
  int input_dim() const { return static_cast<int>(B.cols()); }
  int output_dim() const { return static_cast<int>(C.rows()); }
  /// mode_names[j], or "mode<j+1>" when no names were given.
  std::string mode_name(int j) const;

  /// The region x lies in (the first, should regions overlap), or -1 if it lies in none.
  /// Allocation-free.
  int mode_of(ConstVectorRef x) const;

  /// What the LMI design of pwl_observer_design.hpp needs (A_j, C, boundaries).
  PwlObserverProblem observer_problem() const;

  /// Throws ModelError naming the culprit: no modes, mismatched dimensions, non-finite data, a
  /// boundary with an unknown mode, the same mode twice or a zero H, a vector field discontinuous
  /// across a boundary, or a number of mode names different from the number of modes.
  void validate() const;
};

/// Throws ModelError unless `gains` has one finite n x p matrix per mode; `caller` heads the message.
void check_pwl_gains(const PwlSystem& system, const std::vector<Matrix>& gains, const char* caller);

}  // namespace hysim
