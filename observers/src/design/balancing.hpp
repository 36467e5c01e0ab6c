#pragma once
// Balanced coordinates for the LMI designs: x = T x_s (T diagonal), time t = tau / omega, output
// y = s_C y_s. T, omega and s_C are powers of two, so the change of coordinates is exact in
// floating point and the certificate maps back without rounding of its own. Internal.
#include <vector>

#include "hysim/core/types.hpp"

namespace hysim::design_detail {

struct Balancing {
  Vector t;                  ///< diag(T)
  double omega = 1.0;        ///< time scale
  double output_scale = 1.0; ///< s_C

  Matrix T() const { return t.asDiagonal(); }
  Matrix T_inverse() const { return t.cwiseInverse().asDiagonal(); }
  /// T^-1 A T / omega
  Matrix system(const Matrix& A) const;
  /// C T / s_C
  Matrix output(const Matrix& C) const;
  /// T^T T / omega: what mu I (or nu I) of the original coordinates becomes.
  Matrix identity_weight() const;
  /// Gain of the original coordinates from one of the balanced ones: (omega / s_C) T L_s.
  Matrix gain_from_balanced(const Matrix& L_s) const;
  Matrix gain_to_balanced(const Matrix& L) const;
  /// P = T^-T P_s T^-1.
  Matrix lyapunov_from_balanced(const Matrix& P_s) const;
};

/// Osborne-type diagonal balancing of sum_j |A_j| (rows and columns of equal size), then omega =
/// the largest balanced entry and s_C the largest entry of C T. enabled = false: the identity.
Balancing balance(const std::vector<Matrix>& A, const Matrix& C, bool enabled);

/// Takes balanced matrices (the rank decisions need O(1) data; omega converts eigenvalues back to
/// 1/s for the message). Returns an empty string if every (A, C) pair is detectable, else which mode and eigenvalue is
/// unobservable and not stable. Unobservable but stable modes are listed in `note`.
std::string undetectable_mode(const std::vector<Matrix>& A, const Matrix& C, double omega, std::string* note);

}  // namespace hysim::design_detail
