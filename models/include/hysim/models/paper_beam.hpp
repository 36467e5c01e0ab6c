#pragma once
// The harmonically excited beam with a one-sided spring of Doris et al. 2008, Section III (eq. 15):
//
//   M_r q'' + B_r q' + K_r q + k_nl h min(0, h^T q) = h u(t),   u(t) = u0 sin(omega t),
//
// as the bimodal PWL system (1) with x = [q; q'], H = [h; 0]:
//   mode 1 (H^T x <= 0, q_mid <= 0, spring in contact):  A1 = [0 I; -M^-1 (K_r + k_nl h h^T)  -M^-1 B_r]
//   mode 2 (H^T x > 0, free beam):                        A2 = [0 I; -M^-1 K_r                 -M^-1 B_r]
//   B = [0; M^-1 h], measured output y1 = C1 x, validation output y2 = C2 x.
//
//   const PaperBeam beam = paper_beam();
//   BimodalPwlSystem plant = beam.system();           // C = C1, the output used for injection
//   double u = beam.input(t);                          // 50 N at 35 Hz (Fig. 3)
//   Matrix L1 = beam.paper_L1;                         // the paper's gains, for verification
#include "hysim/core/piecewise_linear_system.hpp"
#include "hysim/core/types.hpp"

namespace hysim::models {

/// The beam of Doris et al. 2008 (Section III): its reduced matrices, excitation, initial states and the paper's gains.
struct PaperBeam {
  Matrix M_r;          ///< 3x3 reduced mass matrix [kg]
  Matrix K_r;          ///< 3x3 reduced stiffness matrix [N/m]
  Matrix B_r;          ///< 3x3 reduced damping matrix [Ns/m]
  double k_nl = 0.0;   ///< one-sided spring stiffness [N/m]
  Vector h;            ///< [1 0 0]: the spring and the excitation act on q_mid
  Matrix C1;           ///< 1x6, measured displacement y1 (injected into the observer)
  Matrix C2;           ///< 1x6, displacement y2 used for validation only
  double excitation_frequency_hz = 0.0;  ///< omega / (2 pi)
  double excitation_amplitude_N = 0.0;   ///< u0
  Vector x0;           ///< plant initial state (Fig. 3)
  Vector xhat0;        ///< observer initial state (Fig. 3)
  Matrix paper_L1;     ///< 6x1, the paper's gain for mode 1
  Matrix paper_L2;     ///< 6x1, the paper's gain for mode 2

  /// The PWL system (1) with output C1; validate()d.
  BimodalPwlSystem system() const;
  /// u(t) = u0 sin(2 pi f t).
  double input(double t) const;
};

/// The beam with the numbers printed in the paper.
PaperBeam paper_beam();

}  // namespace hysim::models
