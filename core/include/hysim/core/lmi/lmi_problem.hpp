#pragma once
// An LMI problem in the decision variables y (all free, i.e. sign-indefinite):
//
//   minimise  c^T y + c0
//   subject to F_i(y) = F_i0 + sum_k y_k F_ik  >= 0   (positive semidefinite), i = 1..q
//              E_j(y) = 0                           (entrywise linear equalities)
//
// It is only a description: hysim::sdp solves it (with CSDP), and check() evaluates a candidate y
// against it. Strict inequalities are the caller's business (margins or normalisations such as
// P >= I), because an SDP solver can only return points of the closed feasible set.
//
//   LmiProblem lmi;
//   AffineMatrix P = lmi.symmetric("P", 2);
//   AffineMatrix t = lmi.scalar("t");
//   lmi.require_psd("P >= I", P - Matrix(Matrix::Identity(2, 2)));
//   lmi.require_psd("Lyapunov", -(A.transpose() * P + P * A) - t * Matrix(Matrix::Identity(2, 2)));
//   lmi.maximize(t);
#include <string>
#include <vector>

#include "hysim/core/lmi/affine_matrix.hpp"
#include "hysim/core/types.hpp"

namespace hysim::lmi {

/// One constraint F(y) >= 0 (positive semidefinite) of an LmiProblem.
struct PsdConstraint {
  std::string name;  ///< As given to require_psd(), for messages and ConstraintCheck.
  AffineMatrix F;  ///< square and symmetric (require_psd symmetrises it)
};

/// One constraint E(y) = 0 (entrywise) of an LmiProblem.
struct EqualityConstraint {
  std::string name;  ///< As given to require_zero(), for messages and ConstraintCheck.
  AffineMatrix E;  ///< every entry must vanish
};

/// An LMI problem: scalar decision variables y, PSD constraints, linear equalities and a linear objective (a description only).
class LmiProblem {
 public:
  /// One scalar variable (a 1x1 expression).
  AffineMatrix scalar(const std::string& name);
  /// A symmetric n x n matrix variable: n(n+1)/2 scalars named name(i,j), i <= j.
  AffineMatrix symmetric(const std::string& name, int n);
  /// A full rows x cols matrix variable.
  AffineMatrix matrix(const std::string& name, int rows, int cols);

  /// F(y) >= 0. F must be square and symmetric up to 1e-12 relative (it is then symmetrised);
  /// throws ArgumentError naming the constraint otherwise, or if F refers to an unknown variable.
  void require_psd(const std::string& name, const AffineMatrix& F);
  /// E(y) = 0 entrywise.
  void require_zero(const std::string& name, const AffineMatrix& E);

  void minimize(const AffineMatrix& objective);  ///< 1x1
  void maximize(const AffineMatrix& objective);  ///< 1x1; stored as minimising the negative

  /// Number of scalar decision variables so far: the size of y (a symmetric n x n adds n(n+1)/2).
  int variable_count() const { return static_cast<int>(names_.size()); }
  /// The name of variable id, e.g. "t" or "P(0,1)"; throws std::out_of_range for an unknown id.
  const std::string& variable_name(VariableId id) const { return names_.at(id); }
  /// The PSD constraints in the order they were required (F symmetrised).
  const std::vector<PsdConstraint>& psd_constraints() const { return psd_; }
  /// The equality constraints in the order they were required.
  const std::vector<EqualityConstraint>& equalities() const { return equalities_; }
  /// The objective as minimise c^T y + c0 (for maximize(f): c = -grad f, c0 = -f0).
  const Vector& objective_gradient() const { return objective_; }
  /// c0 of the stored minimisation (for maximize(f): -f0).
  double objective_constant() const { return objective_constant_; }
  /// True when the objective was set by maximize() (the stored c, c0 are then negated).
  bool is_maximization() const { return maximize_; }

  /// Empty when the problem is well formed, else every problem found, one per line: no PSD
  /// constraint, an empty (0x0) constraint, non-finite data.
  std::string validate() const;

 private:
  VariableId add_variable(std::string name);
  void set_objective(const AffineMatrix& objective, bool maximize);
  void require_known_variables(const AffineMatrix& M, const std::string& what) const;

  std::vector<std::string> names_;
  std::vector<PsdConstraint> psd_;
  std::vector<EqualityConstraint> equalities_;
  Vector objective_ = Vector(0);
  double objective_constant_ = 0.0;
  bool maximize_ = false;
};

/// How well a candidate y satisfies each constraint of an LmiProblem.
struct ConstraintCheck {
  std::string name;             ///< The constraint's name (check() lists the PSD constraints first, then the equalities)
  double min_eigenvalue = 0.0;  ///< of F(y); for an equality: minus its largest |entry|
  double scale = 0.0;           ///< largest |entry| of F(y), for relative judgements
};

/// Evaluates every constraint at y (y.size() must equal variable_count()):
///
///   for (const auto& c : check(lmi, solution.y))
///     if (c.min_eigenvalue < -1e-9 * c.scale) fmt::print("{} is violated\n", c.name);
std::vector<ConstraintCheck> check(const LmiProblem& problem, const Vector& y);

}  // namespace hysim::lmi
