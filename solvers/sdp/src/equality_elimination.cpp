#include "equality_elimination.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace hysim::sdp_detail {
namespace {

// Equalities stacked as E y = f, one row per scalar entry, each row normalised to unit length so
// that the rank decision below compares like with like.
void stack_equalities(const lmi::LmiProblem& problem, Matrix& E, Vector& f) {
  const int n = problem.variable_count();
  int rows = 0;
  for (const auto& eq : problem.equalities()) rows += eq.E.rows() * eq.E.cols();
  E = Matrix::Zero(rows, n);
  f = Vector::Zero(rows);
  int row = 0;
  for (const auto& eq : problem.equalities()) {
    for (int j = 0; j < eq.E.cols(); ++j)
      for (int i = 0; i < eq.E.rows(); ++i, ++row) {
        for (const auto& [id, coefficient] : eq.E.terms()) E(row, id) = coefficient(i, j);
        f[row] = -eq.E.constant()(i, j);
        const double norm = E.row(row).norm();
        if (norm > 0.0) {
          E.row(row) /= norm;
          f[row] /= norm;
        }
      }
  }
}

}  // namespace

ReductionOutcome reduce(const lmi::LmiProblem& problem) {
  ReductionOutcome outcome;
  const int n = problem.variable_count();
  ReducedProblem reduced;

  Matrix E;
  Vector f;
  stack_equalities(problem, E, f);
  reduced.equality_rows = static_cast<int>(E.rows());
  if (E.rows() == 0) {
    reduced.y_particular = Vector::Zero(n);
    reduced.basis = Matrix::Identity(n, n);
  } else {
    // SVD of the (row-normalised) equality matrix: the right singular vectors of the zero
    // singular values span its null space (orthonormal, so z inherits y's conditioning), and the
    // pseudo-inverse gives the minimum-norm particular solution.
    Eigen::JacobiSVD<Matrix> svd(E, Eigen::ComputeFullU | Eigen::ComputeFullV);
    const Vector& s = svd.singularValues();
    const double tol = 1e-10 * std::max(1.0, s.size() > 0 ? s[0] : 0.0);
    int rank = 0;
    while (rank < s.size() && s[rank] > tol) ++rank;
    Vector y_p = Vector::Zero(n);
    for (int k = 0; k < rank; ++k) y_p += svd.matrixV().col(k) * (svd.matrixU().col(k).dot(f) / s[k]);
    const double residual = (E * y_p - f).norm();
    reduced.equality_inconsistency = residual / std::max(1.0, f.norm());
    if (reduced.equality_inconsistency > 1e-9) {
      outcome.infeasible = true;
      outcome.failure = fmt::format("the linear equalities are inconsistent (least-squares residual {:.3g})", residual);
      return outcome;
    }
    reduced.y_particular = y_p;
    reduced.basis = svd.matrixV().rightCols(n - rank);
  }

  const int m = static_cast<int>(reduced.basis.cols());
  // Blocks in z: F(y_p + N z) = (F0 + sum_i y_p,i F_i) + sum_k z_k (sum_i N_ik F_i).
  std::vector<std::vector<Matrix>> coefficient(problem.psd_constraints().size());
  for (std::size_t b = 0; b < problem.psd_constraints().size(); ++b) {
    const auto& constraint = problem.psd_constraints()[b];
    ReducedBlock block;
    block.name = constraint.name;
    block.constant = constraint.F.evaluate(reduced.y_particular);
    coefficient[b].assign(m, Matrix::Zero(constraint.F.rows(), constraint.F.cols()));
    for (const auto& [id, Fi] : constraint.F.terms())
      for (int k = 0; k < m; ++k)
        if (reduced.basis(id, k) != 0.0) coefficient[b][k] += reduced.basis(id, k) * Fi;
    reduced.blocks.push_back(std::move(block));
  }
  Vector objective = reduced.basis.transpose() * problem.objective_gradient();
  reduced.objective_constant = problem.objective_constant() + problem.objective_gradient().dot(reduced.y_particular);

  // Scale each block to O(1) entries (F >= 0 iff F/s >= 0) and drop round-off sized entries, which
  // an orthonormal null-space basis produces in abundance.
  for (std::size_t b = 0; b < reduced.blocks.size(); ++b) {
    double scale = reduced.blocks[b].constant.cwiseAbs().maxCoeff();
    for (const Matrix& c : coefficient[b]) scale = std::max(scale, c.cwiseAbs().maxCoeff());
    if (scale == 0.0) scale = 1.0;
    reduced.blocks[b].scale = scale;
    reduced.blocks[b].constant /= scale;
    for (Matrix& c : coefficient[b]) {
      c /= scale;
      c = c.unaryExpr([](double v) { return std::abs(v) < 1e-13 ? 0.0 : v; });
    }
    reduced.blocks[b].constant = reduced.blocks[b].constant.unaryExpr([](double v) { return std::abs(v) < 1e-15 ? 0.0 : v; });
    // Exact symmetry: CSDP aborts on an unsymmetric C.
    reduced.blocks[b].constant = (0.5 * (reduced.blocks[b].constant + reduced.blocks[b].constant.transpose())).eval();
    for (Matrix& c : coefficient[b]) c = (0.5 * (c + c.transpose())).eval();
  }

  // Scale each variable so its largest coefficient is 1. A variable that touches no block is
  // either irrelevant (kept at zero) or makes the problem unbounded.
  reduced.variable_scale = Vector::Ones(m);
  std::vector<int> kept;
  for (int k = 0; k < m; ++k) {
    double largest = 0.0;
    for (std::size_t b = 0; b < reduced.blocks.size(); ++b) largest = std::max(largest, coefficient[b][k].cwiseAbs().maxCoeff());
    if (largest == 0.0) {
      if (std::abs(objective[k]) > 1e-12 * std::max(1.0, objective.cwiseAbs().maxCoeff())) {
        outcome.unbounded = true;
        outcome.failure = "a combination of the variables changes the objective but appears in no constraint";
        return outcome;
      }
      continue;
    }
    reduced.variable_scale[k] = 1.0 / largest;
    kept.push_back(k);
  }
  // Keep only the variables that appear: CSDP aborts on an empty constraint matrix.
  Matrix basis(n, static_cast<int>(kept.size()));
  Vector scale(static_cast<int>(kept.size())), objective_kept(static_cast<int>(kept.size()));
  for (std::size_t j = 0; j < kept.size(); ++j) {
    const int k = kept[j];
    basis.col(j) = reduced.basis.col(k);
    scale[j] = reduced.variable_scale[k];
    objective_kept[j] = objective[k] * scale[j];
    for (std::size_t b = 0; b < reduced.blocks.size(); ++b) {
      Matrix c = coefficient[b][k] * scale[j];
      if (!(c.array() == 0.0).all()) reduced.blocks[b].coefficients.emplace_back(static_cast<int>(j), std::move(c));
    }
  }
  reduced.basis = basis;
  reduced.variable_scale = scale;
  reduced.objective = objective_kept;
  if (kept.empty()) {
    outcome.failure = "no decision variable is left after eliminating the equalities (the problem is fully determined)";
    outcome.problem = std::move(reduced);
    return outcome;
  }
  outcome.problem = std::move(reduced);
  return outcome;
}

}  // namespace hysim::sdp_detail
