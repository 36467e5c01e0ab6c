#pragma once
// Small blocks the observer LMIs are assembled from (PWL (4a)-(4b), Lur'e (14)).
#include "hysim/core/lmi/lmi_problem.hpp"
#include "hysim/core/types.hpp"

namespace hysim::design_detail {

inline Matrix eye(int n) { return Matrix::Identity(n, n); }
/// The constant 1 x 1 block v.
inline lmi::AffineMatrix constant(double v) { return lmi::AffineMatrix(Matrix::Constant(1, 1, v)); }

}  // namespace hysim::design_detail
