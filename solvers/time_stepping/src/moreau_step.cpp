#include "moreau_step.hpp"

#include <fmt/format.h>

#include <cmath>

#include "hysim/core/errors.hpp"

namespace hysim::detail {

StepOperator make_step_operator(const LureSystem& system, double h, double theta) {
  const int n = system.state_dim();
  const Matrix I = Matrix::Identity(n, n);
  Eigen::PartialPivLU<Matrix> implicit_part(I - h * theta * system.A);
  // PartialPivLU does not report singularity; an estimate of the reciprocal condition number does.
  if (!(implicit_part.rcond() > 1e-14))
    throw ModelError(fmt::format("simulate_moreau: I - h theta A is singular for h = {}, theta = {} (rcond {}); use a smaller h",
                                 h, theta, implicit_part.rcond()));
  StepOperator op;
  op.h = h;
  op.propagate = implicit_part.solve(I + h * (1.0 - theta) * system.A);
  op.input_gain = system.input_dim() > 0 ? Matrix(implicit_part.solve(h * system.B)) : Matrix::Zero(n, 0);
  op.WG = implicit_part.solve(h * system.G);
  op.M = system.H * op.WG;
  for (Eigen::Index i = 0; i < op.M.rows(); ++i)
    if (!(op.M(i, i) > 0.0))
      throw ModelError(fmt::format(
          "simulate_moreau: the step problem's M = h H (I - h theta A)^-1 G has M({0},{0}) = {1} <= 0 for h = {2}: "
          "component {0} of the multiplier does not oppose v = H x + D u (check the signs of G and H)",
          i, op.M(i, i), h));
  return op;
}

StepSolver::StepSolver(const DiagonalMap& rho, int max_iterations, double tolerance)
    : rho_(rho), max_iterations_(max_iterations), tolerance_(tolerance) {
  const int l = rho.dimension();
  for (Vector* work : {&gamma_, &v_, &w_, &resolved_, &phi_, &step_, &trial_, &slopes_}) work->setZero(l);
  jacobian_.setZero(l, l);
  lu_ = Eigen::PartialPivLU<Matrix>(l);
}

StepResult StepSolver::solve(const StepOperator& op, ConstVectorRef v_free, VectorRef v, VectorRef lambda) {
  return rho_.dimension() == 1 ? solve_scalar(op, v_free, v, lambda) : solve_coupled(op, v_free, v, lambda);
}

StepResult StepSolver::solve_scalar(const StepOperator& op, ConstVectorRef v_free, VectorRef v, VectorRef lambda) const {
  // v_free in v + M rho(v)  <=>  v = (I + M rho)^{-1}(v_free); then lambda follows from v = v_free - M lambda.
  const double M = op.M(0, 0);
  const ScalarSetValuedMap& map = rho_.component(0);
  v[0] = map.resolvent(M, v_free[0]);
  lambda[0] = (v_free[0] - v[0]) / M;
  return {true, 1, map.value(v[0]).distance(lambda[0])};
}

double StepSolver::evaluate(const StepOperator& op, ConstVectorRef v_free, ConstVectorRef lambda) {
  v_.noalias() = v_free - op.M * lambda;
  w_ = v_ + gamma_.cwiseProduct(lambda);
  rho_.resolvent(gamma_, w_, resolved_);
  phi_ = v_ - resolved_;
  return phi_.norm();
}

StepResult StepSolver::solve_coupled(const StepOperator& op, ConstVectorRef v_free, VectorRef v, VectorRef lambda) {
  // lambda_i in rho_i(v_i)  <=>  v_i = (I + g_i rho_i)^{-1}(v_i + g_i lambda_i) for any g_i > 0; with
  // g_i = M_ii the two terms are on the same scale. Phi is semismooth; its generalized Jacobian is
  // -M - diag(J')(-M + diag(g)) with J' the resolvent derivatives (0 on stuck components).
  const int l = rho_.dimension();
  gamma_ = op.M.diagonal();
  const double scale = 1.0 + v_free.lpNorm<Eigen::Infinity>();
  StepResult result;
  result.converged = false;
  double norm = evaluate(op, v_free, lambda);
  for (result.iterations = 0; result.iterations < max_iterations_; ++result.iterations) {
    if (phi_.lpNorm<Eigen::Infinity>() <= tolerance_ * scale) {
      result.converged = true;
      break;
    }
    for (int i = 0; i < l; ++i) slopes_[i] = rho_.component(i).resolvent_derivative(gamma_[i], w_[i]);
    jacobian_ = -op.M;
    for (int i = 0; i < l; ++i) {
      jacobian_.row(i) += slopes_[i] * op.M.row(i);
      jacobian_(i, i) -= slopes_[i] * gamma_[i];
    }
    lu_.compute(jacobian_);
    step_ = lu_.solve(phi_);
    step_ = -step_;
    // Backtracking on |Phi|: full steps once the active set is right, shorter ones while it changes.
    double t = 1.0;
    trial_ = lambda + step_;
    double trial_norm = evaluate(op, v_free, trial_);
    while (trial_norm > (1.0 - 1e-4 * t) * norm && t > 1e-10) {
      t *= 0.5;
      trial_ = lambda + t * step_;
      trial_norm = evaluate(op, v_free, trial_);
    }
    if (!std::isfinite(trial_norm)) break;
    lambda = trial_;
    norm = trial_norm;
  }
  evaluate(op, v_free, lambda);
  v = resolved_;  // stuck components sit exactly on their set-valued point
  result.residual = (v_ - v).lpNorm<Eigen::Infinity>() + rho_.distance(v, lambda);  // v_ = v_free - M lambda
  return result;
}

}  // namespace hysim::detail
