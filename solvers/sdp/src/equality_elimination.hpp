#pragma once
// Turns an LmiProblem into the plain form CSDP's dual takes: blocks F_i(z) = F_i0 + sum_k z_k F_ik
// in reduced variables z, after eliminating the linear equalities (y = y_p + N z) and rescaling
// blocks and variables so that every coefficient is O(1). Internal to hysim::sdp.
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "hysim/core/lmi/lmi_problem.hpp"

namespace hysim::sdp_detail {

struct ReducedBlock {
  std::string name;
  Matrix constant;                                   ///< F_i0, scaled
  std::vector<std::pair<int, Matrix>> coefficients;  ///< (k, F_ik), scaled, nonzero only
  double scale = 1.0;                                ///< the block was divided by this
};

struct ReducedProblem {
  std::vector<ReducedBlock> blocks;
  Vector objective;          ///< minimise objective^T w + objective_constant (w: scaled z)
  double objective_constant = 0.0;
  Vector y_particular;       ///< y = y_particular + basis * (variable_scale .* w)
  Matrix basis;              ///< N, orthonormal columns (identity without equalities)
  Vector variable_scale;     ///< z_k = variable_scale_k * w_k
  int equality_rows = 0;
  double equality_inconsistency = 0.0;  ///< relative residual of the best y_p; > tol: infeasible

  int variable_count() const { return static_cast<int>(objective.size()); }
  Vector original_variables(const Vector& w) const { return y_particular + basis * variable_scale.cwiseProduct(w); }
};

struct ReductionOutcome {
  std::optional<ReducedProblem> problem;
  std::string failure;       ///< why there is no reduced problem
  bool infeasible = false;   ///< the equalities are inconsistent
  bool unbounded = false;    ///< a direction in the objective touches no constraint
};

ReductionOutcome reduce(const lmi::LmiProblem& problem);

}  // namespace hysim::sdp_detail
