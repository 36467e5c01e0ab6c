#include "moreau_step.hpp"

#include <fmt/format.h>

#include <algorithm>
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
  op.structure = detect_structure(op.M);
  return op;
}

void multiply(const Matrix& M, ConstVectorRef x, VectorRef dst) {
  if (M.size() > 64) {
    dst.noalias() = M * x;
    return;
  }
  const Eigen::Index rows = M.rows(), cols = M.cols();
  const double* a = M.data();
  const double* in = x.data();
  double* out = dst.data();
  for (Eigen::Index i = 0; i < rows; ++i) {
    double sum = 0.0;
    for (Eigen::Index k = 0; k < cols; ++k) sum += a[i + k * rows] * in[k];
    out[i] = sum;
  }
}

void subtract_product(const Matrix& M, const double* lambda, const double* x, double* out) {
  const Eigen::Index rows = M.rows(), cols = M.cols();
  const double* a = M.data();
  for (Eigen::Index i = 0; i < rows; ++i) {
    double sum = 0.0;
    for (Eigen::Index k = 0; k < cols; ++k) sum += a[i + k * rows] * lambda[k];
    out[i] = x[i] - sum;
  }
}

bool small_prediction(const StepOperator& op, const LureSystem& system) {
  return op.propagate.size() <= 64 && op.input_gain.size() <= 64 && op.WG.size() <= 64 && system.H.size() <= 64;
}

void predict_small(const StepOperator& op, const LureSystem& system, const double* x, const double* u_theta,
                   ConstVectorRef u_next, double* x_free, VectorRef v_free) {
  const Eigen::Index n = op.propagate.rows(), m = op.input_gain.cols(), l = system.H.rows();
  const double* P = op.propagate.data();
  const double* Bu = op.input_gain.data();
  const double* H = system.H.data();
  for (Eigen::Index i = 0; i < n; ++i) {
    double sum = 0.0;
    for (Eigen::Index k = 0; k < n; ++k) sum += P[i + k * n] * x[k];
    if (m > 0) {  // the general code adds input_gain u_theta, summed on its own, to propagate x
      double input = 0.0;
      for (Eigen::Index j = 0; j < m; ++j) input += Bu[i + j * n] * u_theta[j];
      sum += input;
    }
    x_free[i] = sum;
  }
  double* v = v_free.data();
  for (Eigen::Index i = 0; i < l; ++i) {
    double sum = 0.0;
    for (Eigen::Index k = 0; k < n; ++k) sum += H[i + k * l] * x_free[k];
    v[i] = sum;
  }
  if (system.D.size() != 0) v_free.noalias() += system.D * u_next;
}

StepStructure detect_structure(const Matrix& M) {
  const Eigen::Index l = M.rows();
  const double zero = kStructureTolerance * M.cwiseAbs().maxCoeff();
  bool lower = true, upper = true;
  for (Eigen::Index i = 0; i < l; ++i)
    for (Eigen::Index j = 0; j < l; ++j) {
      if (j > i && std::abs(M(i, j)) > zero) lower = false;
      if (j < i && std::abs(M(i, j)) > zero) upper = false;
    }
  if (lower) return StepStructure::lower_triangular;
  if (upper) return StepStructure::upper_triangular;
  return StepStructure::coupled;
}

StepSolver::StepSolver(const DiagonalMap& rho, int max_iterations, double tolerance)
    : rho_(rho), max_iterations_(max_iterations), tolerance_(tolerance) {
  const int l = rho.dimension();
  for (int i = 0; i < l; ++i) maps_.push_back(&rho.component(i));
  for (Vector* work : {&gamma_, &v_, &w_, &resolved_, &phi_, &step_, &trial_, &slopes_}) work->setZero(l);
  jacobian_.setZero(l, l);
  lu_ = Eigen::PartialPivLU<Matrix>(l);
}

StepResult StepSolver::solve(const StepOperator& op, ConstVectorRef v_free, VectorRef v, VectorRef lambda, bool force_newton) {
  if (!force_newton || maps_.size() == 1) {
    if (op.structure == StepStructure::lower_triangular) return solve_lower(op, v_free, v, lambda);
    if (op.structure == StepStructure::upper_triangular) return solve_upper(op, v_free, v, lambda);
  }
  return solve_coupled(op, v_free, v, lambda);
}

// Row i of v_free in v + M rho(v) with the multipliers of the rows already solved moved to the
// left: target_i in v_i + M_ii rho_i(v_i), so v_i = (I + M_ii rho_i)^{-1}(target_i) and lambda_i
// follows from v_i = target_i - M_ii lambda_i.
StepResult StepSolver::solve_lower(const StepOperator& op, ConstVectorRef v_free, VectorRef v, VectorRef lambda) const {
  const Eigen::Index l = v.size();
  const double* M = op.M.data();  // column-major, l x l
  for (Eigen::Index i = 0; i < l; ++i) {
    double target = v_free[i];
    for (Eigen::Index j = 0; j < i; ++j) target -= M[i + j * l] * lambda[j];
    const double Mii = M[i + i * l];
    v[i] = maps_[static_cast<std::size_t>(i)]->resolvent(Mii, target);
    lambda[i] = (target - v[i]) / Mii;
  }
  return {true, 1, substitution_residual(op, v_free, v, lambda)};
}

StepResult StepSolver::solve_upper(const StepOperator& op, ConstVectorRef v_free, VectorRef v, VectorRef lambda) const {
  const Eigen::Index l = v.size();
  const double* M = op.M.data();
  for (Eigen::Index i = l - 1; i >= 0; --i) {
    double target = v_free[i];
    for (Eigen::Index j = i + 1; j < l; ++j) target -= M[i + j * l] * lambda[j];
    const double Mii = M[i + i * l];
    v[i] = maps_[static_cast<std::size_t>(i)]->resolvent(Mii, target);
    lambda[i] = (target - v[i]) / Mii;
  }
  return {true, 1, substitution_residual(op, v_free, v, lambda)};
}

double StepSolver::substitution_residual(const StepOperator& op, ConstVectorRef v_free, ConstVectorRef v,
                                         ConstVectorRef lambda) const {
  const Eigen::Index l = v.size();
  if (l == 1) return maps_[0]->value(v[0]).distance(lambda[0]);  // the linear part holds by construction
  // The linear part with the whole M: what the substitution dropped (off-triangle entries below
  // kStructureTolerance) shows here.
  const double* M = op.M.data();
  double linear = 0.0, distance2 = 0.0;
  for (Eigen::Index i = 0; i < l; ++i) {
    double row = v[i] - v_free[i];
    for (Eigen::Index j = 0; j < l; ++j) row += M[i + j * l] * lambda[j];
    linear = std::max(linear, std::abs(row));
    const double d = maps_[static_cast<std::size_t>(i)]->value(v[i]).distance(lambda[i]);
    distance2 += d * d;
  }
  return linear + std::sqrt(distance2);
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
    for (int i = 0; i < l; ++i) slopes_[i] = rho_.component(i).resolvent_derivative(gamma_[i], w_[i], resolved_[i]);  // resolved_: of this lambda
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
