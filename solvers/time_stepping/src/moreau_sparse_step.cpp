#include "moreau_sparse_step.hpp"

#include <fmt/format.h>

#include <cmath>

#include "hysim/core/errors.hpp"

namespace hysim::detail {
namespace {

using Sparse = Eigen::SparseMatrix<double, Eigen::RowMajor>;

Sparse sparse_of(const Matrix& M) {
  Sparse S = M.sparseView(0.0, 0.0);  // exact zeros only: no entry is dropped for being small
  S.makeCompressed();
  return S;
}

// y += alpha M x, allocation-free (a loop over the compressed rows).
void multiply_add(const Sparse& M, ConstVectorRef x, double alpha, VectorRef y) {
  for (Eigen::Index i = 0; i < M.outerSize(); ++i) {
    double sum = 0.0;
    for (Sparse::InnerIterator it(M, i); it; ++it) sum += it.value() * x[it.col()];
    y[i] += alpha * sum;
  }
}

// The pattern of [[I - h theta A, G], [H, I]]: every entry the Newton system may hold.
std::vector<std::pair<int, int>> augmented_pattern(const Sparse& A, const Sparse& G, const Sparse& H) {
  const int n = static_cast<int>(A.rows()), l = static_cast<int>(G.cols());
  std::vector<std::pair<int, int>> pattern;
  pattern.reserve(static_cast<std::size_t>(A.nonZeros() + G.nonZeros() + H.nonZeros() + n + l));
  for (int i = 0; i < n + l; ++i) pattern.emplace_back(i, i);
  for (int i = 0; i < n; ++i) {
    for (Sparse::InnerIterator it(A, i); it; ++it) pattern.emplace_back(i, static_cast<int>(it.col()));
    for (Sparse::InnerIterator it(G, i); it; ++it) pattern.emplace_back(i, n + static_cast<int>(it.col()));
  }
  for (int i = 0; i < l; ++i)
    for (Sparse::InnerIterator it(H, i); it; ++it) pattern.emplace_back(n + i, static_cast<int>(it.col()));
  return pattern;
}

std::vector<std::pair<int, int>> implicit_pattern(const Sparse& A) {
  const int n = static_cast<int>(A.rows());
  std::vector<std::pair<int, int>> pattern;
  pattern.reserve(static_cast<std::size_t>(A.nonZeros() + n));
  for (int i = 0; i < n; ++i) {
    pattern.emplace_back(i, i);
    for (Sparse::InnerIterator it(A, i); it; ++it) pattern.emplace_back(i, static_cast<int>(it.col()));
  }
  return pattern;
}

}  // namespace

bool sparse_step_pays(const LureSystem& system) {
  const int n = system.state_dim(), l = system.multiplier_dim();
  if (n < 32) return false;
  const Sparse A = sparse_of(system.A);
  if (static_cast<double>(A.nonZeros()) > 0.1 * n * static_cast<double>(n)) return false;
  const BandSystem augmented(augmented_pattern(A, sparse_of(system.G), sparse_of(system.H)), n + l);
  return 4 * augmented.band_storage() <= static_cast<long>(n + l) * (n + l);
}

SparseStepper::SparseStepper(const LureSystem& system, const DiagonalMap& rho, double h, double theta,
                             int max_iterations, double tolerance)
    : rho_(rho), n_(system.state_dim()), l_(system.multiplier_dim()), m_(system.input_dim()), theta_(theta),
      max_iterations_(max_iterations), tolerance_(tolerance), A_(sparse_of(system.A)), B_(sparse_of(system.B)),
      G_(sparse_of(system.G)), H_(sparse_of(system.H)),
      D_(system.D.size() != 0 ? sparse_of(system.D) : Sparse(l_, m_)) {
  regular_ = make_step_size(h);
  augmented_ = BandSystem(augmented_pattern(A_, G_, H_), n_ + l_);
  augmented_slopes_.setZero(l_);
  for (Vector* work : {&v_, &w_, &resolved_, &phi_, &slopes_, &trial_lambda_}) work->setZero(l_);
  for (Vector* work : {&x_, &trial_x_}) work->setZero(n_);
  rhs_.setZero(n_ + l_);
}

SparseStepper::StepSize SparseStepper::make_step_size(double h) const {
  StepSize op;
  op.h = h;
  op.implicit = BandSystem(implicit_pattern(A_), n_);
  for (int i = 0; i < n_; ++i) {
    op.implicit.add(i, i, 1.0);
    for (Sparse::InnerIterator it(A_, i); it; ++it) op.implicit.add(i, static_cast<int>(it.col()), -h * theta_ * it.value());
  }
  if (!op.implicit.factorize() || !(op.implicit.pivot_ratio() > 1e-14))
    throw ModelError(fmt::format(
        "simulate_moreau: I - h theta A is singular for h = {}, theta = {} (pivot ratio {}); use a smaller h", h, theta_,
        op.implicit.pivot_ratio()));
  // diag(M): column c of W h G, read by row c of H (l band solves, once per step size).
  op.gamma.setZero(l_);
  Vector column(n_);
  Sparse Gt = G_.transpose();  // row c = column c of G
  for (int c = 0; c < l_; ++c) {
    column.setZero();
    for (Sparse::InnerIterator it(Gt, c); it; ++it) column[it.col()] = h * it.value();
    op.implicit.solve(column);
    double M_cc = 0.0;
    for (Sparse::InnerIterator it(H_, c); it; ++it) M_cc += it.value() * column[it.col()];
    if (!(M_cc > 0.0))
      throw ModelError(fmt::format(
          "simulate_moreau: the step problem's M = h H (I - h theta A)^-1 G has M({0},{0}) = {1} <= 0 for h = {2}: "
          "component {0} of the multiplier does not oppose v = H x + D u (check the signs of G and H)",
          c, M_cc, h));
    op.gamma[c] = M_cc;
    if (l_ == 1) op.wg = column;
  }
  return op;
}

SparseStepper::StepSize& SparseStepper::step_size(double h) {
  if (std::abs(h - regular_.h) <= 1e-12 * regular_.h) return regular_;
  if (other_.h != h) other_ = make_step_size(h);
  return other_;
}

void SparseStepper::feedback(ConstVectorRef x, ConstVectorRef u, VectorRef v) const {
  v.setZero();
  multiply_add(H_, x, 1.0, v);
  if (m_ > 0) multiply_add(D_, u, 1.0, v);
}

void SparseStepper::predict(double h, ConstVectorRef x, ConstVectorRef lambda_start, ConstVectorRef u_theta,
                            ConstVectorRef u_next, ConstVectorRef explicit_lambda, VectorRef x_free, VectorRef v_free) {
  StepSize& op = step_size(h);
  x_free = x;
  if (theta_ < 1.0) multiply_add(A_, x, h * (1.0 - theta_), x_free);
  if (m_ > 0) multiply_add(B_, u_theta, h, x_free);
  if (explicit_lambda.size() != 0) multiply_add(G_, explicit_lambda, -h, x_free);
  if (l_ == 1) {
    op.implicit.solve(x_free);
  } else {
    x_.setZero();
    multiply_add(G_, lambda_start, h, x_);
    op.implicit.solve(x_free, x_);
    x_ = x_free - x_;
  }
  feedback(x_free, u_next, v_free);
}

double SparseStepper::evaluate(const StepSize& op, ConstVectorRef x, ConstVectorRef u_next, ConstVectorRef lambda) {
  v_.setZero();
  multiply_add(H_, x, 1.0, v_);
  if (m_ > 0) multiply_add(D_, u_next, 1.0, v_);
  w_ = v_ + op.gamma.cwiseProduct(lambda);
  rho_.resolvent(op.gamma, w_, resolved_);
  phi_ = v_ - resolved_;
  return phi_.norm();
}

bool SparseStepper::factorize_newton(const StepSize& op) {
  const double h = op.h;
  augmented_.set_zero();
  for (int i = 0; i < n_; ++i) {
    augmented_.add(i, i, 1.0);
    for (Sparse::InnerIterator it(A_, i); it; ++it) augmented_.add(i, static_cast<int>(it.col()), -h * theta_ * it.value());
    for (Sparse::InnerIterator it(G_, i); it; ++it) augmented_.add(i, n_ + static_cast<int>(it.col()), h * it.value());
  }
  for (int i = 0; i < l_; ++i) {
    const double s = slopes_[i];
    for (Sparse::InnerIterator it(H_, i); it; ++it) augmented_.add(n_ + i, static_cast<int>(it.col()), (1.0 - s) * it.value());
    augmented_.add(n_ + i, n_ + i, -s * op.gamma[i]);
  }
  ++newton_factorizations_;
  augmented_valid_ = augmented_.factorize();
  augmented_h_ = h;
  augmented_slopes_ = slopes_;
  return augmented_valid_;
}

MoreauStepSolverReport SparseStepper::solve(double h, ConstVectorRef x_free, ConstVectorRef v_free, ConstVectorRef u_next,
                                VectorRef lambda, VectorRef v, VectorRef x_new) {
  StepSize& op = step_size(h);
  if (l_ == 1) {  // the resolvent, as the dense path's solve_scalar
    const double M = op.gamma[0];
    const ScalarSetValuedMap& map = rho_.component(0);
    const ResolventPoint resolved = map.resolvent_point(M, v_free[0]);
    v[0] = resolved.v;
    lambda[0] = (v_free[0] - v[0]) / M;
    x_new = x_free - lambda[0] * op.wg;
    return {true, 1, resolved.value.distance(lambda[0])};
  }
  const double scale = 1.0 + v_free.lpNorm<Eigen::Infinity>();
  MoreauStepSolverReport result;
  result.converged = false;
  double norm = evaluate(op, x_, u_next, lambda);
  for (result.iterations = 0; result.iterations < max_iterations_; ++result.iterations) {
    if (phi_.lpNorm<Eigen::Infinity>() <= tolerance_ * scale) {
      result.converged = true;
      break;
    }
    for (int i = 0; i < l_; ++i) slopes_[i] = rho_.component(i).resolvent_derivative(op.gamma[i], w_[i], resolved_[i]);
    const bool reuse = augmented_valid_ && augmented_h_ == h && (slopes_.array() == augmented_slopes_.array()).all();
    if (!reuse && !factorize_newton(op)) break;
    rhs_.head(n_).setZero();
    rhs_.tail(l_) = -phi_;
    augmented_.solve(rhs_);  // (dx, dlambda)
    // Backtracking on |Phi| exactly as the dense path; x moves along dx, which keeps it x_free - W h G lambda.
    double t = 1.0;
    trial_lambda_ = lambda + rhs_.tail(l_);
    trial_x_ = x_ + rhs_.head(n_);
    double trial_norm = evaluate(op, trial_x_, u_next, trial_lambda_);
    while (trial_norm > (1.0 - 1e-4 * t) * norm && t > 1e-10) {
      t *= 0.5;
      trial_lambda_ = lambda + t * rhs_.tail(l_);
      trial_x_ = x_ + t * rhs_.head(n_);
      trial_norm = evaluate(op, trial_x_, u_next, trial_lambda_);
    }
    if (!std::isfinite(trial_norm)) break;
    lambda = trial_lambda_;
    x_.swap(trial_x_);
    norm = trial_norm;
  }
  // x_, v_, resolved_ are those of the accepted lambda (x_ carries the rounding of a few Newton steps).
  x_new = x_;
  v = resolved_;
  result.residual = (v_ - v).lpNorm<Eigen::Infinity>() + rho_.distance(v, lambda);
  return result;
}

}  // namespace hysim::detail
