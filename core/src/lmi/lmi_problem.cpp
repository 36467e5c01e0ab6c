#include "hysim/core/lmi/lmi_problem.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <utility>

#include "hysim/core/errors.hpp"
#include "hysim/core/lmi/eigen_checks.hpp"

namespace hysim::lmi {

VariableId LmiProblem::add_variable(std::string name) {
  names_.push_back(std::move(name));
  objective_.conservativeResize(variable_count());
  objective_[variable_count() - 1] = 0.0;
  return variable_count() - 1;
}

AffineMatrix LmiProblem::scalar(const std::string& name) { return AffineMatrix::term(add_variable(name), Matrix::Ones(1, 1)); }

AffineMatrix LmiProblem::symmetric(const std::string& name, int n) {
  if (n < 1) throw ArgumentError(fmt::format("LmiProblem::symmetric({}): size {} must be >= 1", name, n));
  AffineMatrix S = AffineMatrix::zero(n, n);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i <= j; ++i) {
      Matrix E = Matrix::Zero(n, n);
      E(i, j) = E(j, i) = 1.0;
      S += AffineMatrix::term(add_variable(fmt::format("{}({},{})", name, i, j)), E);
    }
  return S;
}

AffineMatrix LmiProblem::matrix(const std::string& name, int rows, int cols) {
  if (rows < 1 || cols < 1) throw ArgumentError(fmt::format("LmiProblem::matrix({}): shape {}x{} must be non-empty", name, rows, cols));
  AffineMatrix M = AffineMatrix::zero(rows, cols);
  for (int j = 0; j < cols; ++j)
    for (int i = 0; i < rows; ++i) {
      Matrix E = Matrix::Zero(rows, cols);
      E(i, j) = 1.0;
      M += AffineMatrix::term(add_variable(fmt::format("{}({},{})", name, i, j)), E);
    }
  return M;
}

void LmiProblem::require_known_variables(const AffineMatrix& M, const std::string& what) const {
  for (const auto& [id, coefficient] : M.terms())
    if (id >= variable_count())
      throw ArgumentError(fmt::format("LmiProblem: {} uses variable {} but the problem has {} variables", what, id, variable_count()));
}

void LmiProblem::require_psd(const std::string& name, const AffineMatrix& F) {
  if (F.rows() != F.cols() || F.rows() == 0)
    throw ArgumentError(fmt::format("LmiProblem::require_psd({}): F is {}x{}, must be square and non-empty", name, F.rows(), F.cols()));
  require_known_variables(F, "constraint '" + name + "'");
  double scale = F.constant().cwiseAbs().maxCoeff();
  for (const auto& [id, coefficient] : F.terms()) scale = std::max(scale, coefficient.cwiseAbs().maxCoeff());
  if (F.asymmetry() > 1e-12 * std::max(scale, 1e-300))
    throw ArgumentError(fmt::format("LmiProblem::require_psd({}): F is not symmetric (asymmetry {:.3g}, scale {:.3g})", name,
                                    F.asymmetry(), scale));
  psd_.push_back({name, F.symmetric_part()});
}

void LmiProblem::require_zero(const std::string& name, const AffineMatrix& E) {
  if (E.rows() * E.cols() == 0) throw ArgumentError(fmt::format("LmiProblem::require_zero({}): empty expression", name));
  require_known_variables(E, "equality '" + name + "'");
  equalities_.push_back({name, E});
}

void LmiProblem::set_objective(const AffineMatrix& objective, bool maximize) {
  if (objective.rows() != 1 || objective.cols() != 1)
    throw ArgumentError(fmt::format("LmiProblem: the objective must be 1x1, got {}x{}", objective.rows(), objective.cols()));
  require_known_variables(objective, "the objective");
  const double sign = maximize ? -1.0 : 1.0;
  objective_.setZero();
  for (const auto& [id, coefficient] : objective.terms()) objective_[id] = sign * coefficient(0, 0);
  objective_constant_ = sign * objective.constant()(0, 0);
  maximize_ = maximize;
}

void LmiProblem::minimize(const AffineMatrix& objective) { set_objective(objective, false); }
void LmiProblem::maximize(const AffineMatrix& objective) { set_objective(objective, true); }

std::string LmiProblem::validate() const {
  std::string problems;
  auto note = [&](const std::string& line) { problems += (problems.empty() ? "" : "\n") + line; };
  if (variable_count() == 0) note("LmiProblem: no decision variables");
  if (psd_.empty()) note("LmiProblem: no PSD constraint");
  auto finite = [](const AffineMatrix& M) {
    if (!M.constant().allFinite()) return false;
    for (const auto& [id, coefficient] : M.terms())
      if (!coefficient.allFinite()) return false;
    return true;
  };
  for (const auto& c : psd_)
    if (!finite(c.F)) note(fmt::format("LmiProblem: constraint '{}' has a NaN or infinite entry", c.name));
  for (const auto& e : equalities_)
    if (!finite(e.E)) note(fmt::format("LmiProblem: equality '{}' has a NaN or infinite entry", e.name));
  if (!objective_.allFinite()) note("LmiProblem: the objective has a NaN or infinite coefficient");
  return problems;
}

std::vector<ConstraintCheck> check(const LmiProblem& problem, const Vector& y) {
  if (y.size() != problem.variable_count())
    throw ArgumentError(fmt::format("lmi::check: y has {} entries, the problem has {} variables", y.size(), problem.variable_count()));
  std::vector<ConstraintCheck> checks;
  for (const auto& c : problem.psd_constraints()) {
    const Matrix F = c.F.evaluate(y);
    checks.push_back({c.name, min_eigenvalue(F), F.cwiseAbs().maxCoeff()});
  }
  for (const auto& e : problem.equalities()) {
    const Matrix E = e.E.evaluate(y);
    const double worst = E.cwiseAbs().maxCoeff();
    checks.push_back({e.name, -worst, worst});
  }
  return checks;
}

}  // namespace hysim::lmi
