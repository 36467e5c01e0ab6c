#include "hysim/core/set_valued/moreau_step_problem.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "hysim/core/errors.hpp"

namespace hysim {

std::string_view to_string(MoreauStepStructure structure) {
  switch (structure) {
    case MoreauStepStructure::lower_triangular: return "lower_triangular";
    case MoreauStepStructure::upper_triangular: return "upper_triangular";
    case MoreauStepStructure::coupled: return "coupled";
  }
  return "unknown";
}

MoreauStepStructure detect_step_structure(const Matrix& M) {
  const Eigen::Index l = M.rows();
  const double zero = kMoreauStructureTolerance * M.cwiseAbs().maxCoeff();
  bool lower = true, upper = true;
  for (Eigen::Index i = 0; i < l; ++i)
    for (Eigen::Index j = 0; j < l; ++j) {
      if (j > i && std::abs(M(i, j)) > zero) lower = false;
      if (j < i && std::abs(M(i, j)) > zero) upper = false;
    }
  if (lower) return MoreauStepStructure::lower_triangular;
  if (upper) return MoreauStepStructure::upper_triangular;
  return MoreauStepStructure::coupled;
}

std::vector<Eigen::Index> single_entry_rows(const Matrix& H) {
  std::vector<Eigen::Index> entry(static_cast<std::size_t>(H.rows()), -1);
  for (Eigen::Index i = 0; i < H.rows(); ++i) {
    Eigen::Index nonzeros = 0, where = -1;
    for (Eigen::Index j = 0; j < H.cols(); ++j)
      if (H(i, j) != 0.0) ++nonzeros, where = j;
    if (nonzeros == 1) entry[static_cast<std::size_t>(i)] = where;
  }
  return entry;
}

MoreauStepOperator make_moreau_step_operator(const LureSystem& system, double h, double theta, std::string_view caller) {
  const int n = system.state_dim();
  const Matrix I = Matrix::Identity(n, n);
  Eigen::PartialPivLU<Matrix> implicit_part(I - h * theta * system.A);
  // PartialPivLU does not report singularity; an estimate of the reciprocal condition number does.
  if (!(implicit_part.rcond() > 1e-14))
    throw ModelError(fmt::format("{}: I - h theta A is singular for h = {}, theta = {} (rcond {}); use a smaller h", caller,
                                 h, theta, implicit_part.rcond()));
  MoreauStepOperator op;
  op.h = h;
  op.theta = theta;
  op.propagate = implicit_part.solve(I + h * (1.0 - theta) * system.A);
  op.input_gain = system.input_dim() > 0 ? Matrix(implicit_part.solve(h * system.B)) : Matrix::Zero(n, 0);
  op.WG = implicit_part.solve(h * system.G);
  op.M = system.H * op.WG;
  for (Eigen::Index i = 0; i < op.M.rows(); ++i)
    if (!(op.M(i, i) > 0.0))
      throw ModelError(fmt::format(
          "{0}: the step problem's M = h H (I - h theta A)^-1 G has M({1},{1}) = {2:.6g}, not > 0, for h = {3}: "
          "component {1} of the multiplier does not oppose v = H x + D u (check the signs of G and H)",
          caller, i, op.M(i, i), h));
  op.structure = detect_step_structure(op.M);
  op.exact_entry = single_entry_rows(system.H);
  return op;
}

namespace detail {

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

namespace {

// predict()'s small case with the state dimension N known at compile time: the loops unroll and
// vectorize across rows, each entry summed in multiply()'s order (column k added to every row in
// turn, from 0), so the rounding is that of the generic loop.
template <int N>
void predict_fixed_size(const double* p, const double* b, const double* H, Eigen::Index m, Eigen::Index l,
                        const double* x, const double* u_theta, double* x_free, double* v_free) {
  double sum[N] = {};
  for (int k = 0; k < N; ++k)
    for (int i = 0; i < N; ++i) sum[i] += p[i + k * N] * x[k];
  if (m > 0) {
    double input[N] = {};
    for (Eigen::Index j = 0; j < m; ++j)
      for (int i = 0; i < N; ++i) input[i] += b[i + j * N] * u_theta[j];
    for (int i = 0; i < N; ++i) sum[i] += input[i];
  }
  for (int i = 0; i < N; ++i) x_free[i] = sum[i];
  for (Eigen::Index i = 0; i < l; ++i) {
    double v = 0.0;
    for (int k = 0; k < N; ++k) v += H[i + k * l] * sum[k];
    v_free[i] = v;
  }
}

// correct()'s small case: x_next = x_free - WG lambda, WG with N rows, summed as subtract_product() sums.
template <int N>
void correct_fixed_size(const double* wg, Eigen::Index l, const double* lambda, const double* x_free, double* x_next) {
  double sum[N] = {};
  for (Eigen::Index k = 0; k < l; ++k)
    for (int i = 0; i < N; ++i) sum[i] += wg[i + k * N] * lambda[k];
  for (int i = 0; i < N; ++i) x_next[i] = x_free[i] - sum[i];
}

}  // namespace

const PredictKernel predict_fixed_size_kernels[9] = {nullptr,
                                                     predict_fixed_size<1>,
                                                     predict_fixed_size<2>,
                                                     predict_fixed_size<3>,
                                                     predict_fixed_size<4>,
                                                     predict_fixed_size<5>,
                                                     predict_fixed_size<6>,
                                                     predict_fixed_size<7>,
                                                     predict_fixed_size<8>};
const CorrectKernel correct_fixed_size_kernels[9] = {nullptr,
                                                     correct_fixed_size<1>,
                                                     correct_fixed_size<2>,
                                                     correct_fixed_size<3>,
                                                     correct_fixed_size<4>,
                                                     correct_fixed_size<5>,
                                                     correct_fixed_size<6>,
                                                     correct_fixed_size<7>,
                                                     correct_fixed_size<8>};

void predict_any_size(const MoreauStepOperator& op, const LureSystem& system, const double* x, const double* u_theta,
                      const double* u_next, double* x_free, double* v_free) {
  const Matrix& P = op.propagate;
  const Matrix& Bu = op.input_gain;
  const Eigen::Index n = P.rows(), m = Bu.cols(), l = system.H.rows();
  const double* b = Bu.data();
  if (n <= 8 && Bu.size() <= 64 && system.H.size() <= 64) {
    predict_fixed_size_kernels[n](P.data(), b, system.H.data(), m, l, x, u_theta, x_free, v_free);
  } else if (P.size() <= 64 && Bu.size() <= 64 && system.H.size() <= 64) {
    // One pass, each product summed as multiply() sums it.
    const double* p = P.data();
    for (Eigen::Index i = 0; i < n; ++i) {
      double sum = 0.0;
      for (Eigen::Index k = 0; k < n; ++k) sum += p[i + k * n] * x[k];
      if (m > 0) {  // input_gain u_theta summed on its own and added, as the branch below does
        double input = 0.0;
        for (Eigen::Index j = 0; j < m; ++j) input += b[i + j * n] * u_theta[j];
        sum += input;
      }
      x_free[i] = sum;
    }
    const double* H = system.H.data();
    for (Eigen::Index i = 0; i < l; ++i) {
      double sum = 0.0;
      for (Eigen::Index k = 0; k < n; ++k) sum += H[i + k * l] * x_free[k];
      v_free[i] = sum;
    }
  } else {
    Eigen::Map<Vector> xf(x_free, n);
    multiply(P, Eigen::Map<const Vector>(x, n), xf);
    if (m > 0 && Bu.size() <= 64) {
      for (Eigen::Index i = 0; i < n; ++i) {
        double input = 0.0;
        for (Eigen::Index j = 0; j < m; ++j) input += b[i + j * n] * u_theta[j];
        x_free[i] += input;
      }
    } else if (m > 0) {
      xf.noalias() += Bu * Eigen::Map<const Vector>(u_theta, m);
    }
    multiply(system.H, xf, Eigen::Map<Vector>(v_free, l));
  }
  if (system.D.size() != 0)
    Eigen::Map<Vector>(v_free, l).noalias() += system.D * Eigen::Map<const Vector>(u_next, system.D.cols());
}

void correct_any_size(const MoreauStepOperator& op, const double* x_free, const double* lambda, double* x_next) {
  const Matrix& WG = op.WG;
  if (WG.rows() <= 8 && WG.size() <= 64) {
    correct_fixed_size_kernels[WG.rows()](WG.data(), WG.cols(), lambda, x_free, x_next);
  } else if (WG.size() <= 64) {
    subtract_product(WG, lambda, x_free, x_next);
  } else {
    Eigen::Map<Vector> next(x_next, WG.rows());
    multiply(WG, Eigen::Map<const Vector>(lambda, WG.cols()), next);
    next = Eigen::Map<const Vector>(x_free, WG.rows()) - next;
  }
}

void impose_stuck(const MoreauStepOperator& op, const LureSystem& system, const int* regions, const double* v,
                  const double* u_next, double* x_next) {
  for (std::size_t i = 0; i < op.exact_entry.size(); ++i) {
    const Eigen::Index j = op.exact_entry[i];
    if (j < 0 || !ScalarSetValuedMap::is_stick_region(regions[i])) continue;  // v_i not on a set-valued point
    const auto row = static_cast<Eigen::Index>(i);
    double offset = 0.0;  // D_i u: the part of v_i not carried by x_j
    if (system.D.size() != 0)
      for (Eigen::Index k = 0; k < system.D.cols(); ++k) offset += system.D(row, k) * u_next[k];
    x_next[j] = (v[row] - offset) / system.H(row, j);
  }
}

}  // namespace detail

MoreauStepSolver::MoreauStepSolver(DiagonalMap rho, int max_iterations, double tolerance)
    : rho_(std::move(rho)), max_iterations_(max_iterations), tolerance_(tolerance) {
  if (rho_.dimension() == 0) throw ArgumentError("MoreauStepSolver: the set-valued map is empty");
  if (max_iterations < 1 || !(tolerance > 0.0))
    throw ArgumentError(fmt::format("MoreauStepSolver: max_iterations must be >= 1 and tolerance > 0, got {} and {}",
                                    max_iterations, tolerance));
  const int l = rho_.dimension();
  for (int i = 0; i < l; ++i) maps_.push_back(&rho_.component(i));
  resolved_values_.assign(static_cast<std::size_t>(l), Interval{});
  for (Vector* work : {&gamma_, &v_, &w_, &resolved_, &phi_, &step_, &trial_, &slopes_}) work->setZero(l);
  jacobian_.setZero(l, l);
  lu_ = Eigen::PartialPivLU<Matrix>(l);
}

MoreauStepSolverReport MoreauStepSolver::solve(const MoreauStepOperator& op, ConstVectorRef v_free, VectorRef v,
                                               VectorRef lambda, bool force_newton) {
  if (!force_newton || maps_.size() == 1) {
    if (op.structure == MoreauStepStructure::lower_triangular) return solve_lower(op, v_free.data(), v.data(), lambda.data());
    if (op.structure == MoreauStepStructure::upper_triangular) return solve_upper(op, v_free.data(), v.data(), lambda.data());
  }
  return solve_coupled(op, v_free, v, lambda);
}

MoreauStepSolverReport MoreauStepSolver::solve(const MoreauStepOperator& op, const double* v_free, double* v, double* lambda) {
  if (op.structure == MoreauStepStructure::lower_triangular) return solve_lower(op, v_free, v, lambda);
  if (op.structure == MoreauStepStructure::upper_triangular) return solve_upper(op, v_free, v, lambda);
  const auto l = static_cast<Eigen::Index>(maps_.size());
  return solve_coupled(op, Eigen::Map<const Vector>(v_free, l), Eigen::Map<Vector>(v, l), Eigen::Map<Vector>(lambda, l));
}

// Row i of v_free in v + M rho(v) with the multipliers of the rows already solved moved to the
// left: target_i in v_i + M_ii rho_i(v_i), so v_i = (I + M_ii rho_i)^{-1}(target_i) and lambda_i
// follows from v_i = target_i - M_ii lambda_i.
MoreauStepSolverReport MoreauStepSolver::solve_lower(const MoreauStepOperator& op, const double* v_free, double* v,
                                                     double* lambda) {
  const auto l = static_cast<Eigen::Index>(maps_.size());
  const double* M = op.M.data();  // column-major, l x l
  for (Eigen::Index i = 0; i < l; ++i) {
    double target = v_free[i];
    for (Eigen::Index j = 0; j < i; ++j) target -= M[i + j * l] * lambda[j];
    const double Mii = M[i + i * l];
    const ResolventPoint resolved = maps_[static_cast<std::size_t>(i)]->resolvent_point(Mii, target);
    v[i] = resolved.v;
    resolved_values_[static_cast<std::size_t>(i)] = resolved.value;
    lambda[i] = (target - resolved.v) / Mii;
  }
  return {true, 1, l == 1 ? resolved_values_[0].distance(lambda[0]) : substitution_residual(op, v_free, v, lambda)};
}

MoreauStepSolverReport MoreauStepSolver::solve_upper(const MoreauStepOperator& op, const double* v_free, double* v,
                                                     double* lambda) {
  const auto l = static_cast<Eigen::Index>(maps_.size());
  const double* M = op.M.data();
  for (Eigen::Index i = l - 1; i >= 0; --i) {
    double target = v_free[i];
    for (Eigen::Index j = i + 1; j < l; ++j) target -= M[i + j * l] * lambda[j];
    const double Mii = M[i + i * l];
    const ResolventPoint resolved = maps_[static_cast<std::size_t>(i)]->resolvent_point(Mii, target);
    v[i] = resolved.v;
    resolved_values_[static_cast<std::size_t>(i)] = resolved.value;
    lambda[i] = (target - resolved.v) / Mii;
  }
  return {true, 1, l == 1 ? resolved_values_[0].distance(lambda[0]) : substitution_residual(op, v_free, v, lambda)};
}

double MoreauStepSolver::substitution_residual(const MoreauStepOperator& op, const double* v_free, const double* v,
                                               const double* lambda) const {
  const auto l = static_cast<Eigen::Index>(maps_.size());
  if (l == 1) return resolved_values_[0].distance(lambda[0]);  // the linear part holds by construction
  // The linear part with the whole M: what the substitution dropped (off-triangle entries below
  // kMoreauStructureTolerance) shows here.
  const double* M = op.M.data();
  double linear = 0.0, distance2 = 0.0;
  for (Eigen::Index i = 0; i < l; ++i) {
    double row = v[i] - v_free[i];
    for (Eigen::Index j = 0; j < l; ++j) row += M[i + j * l] * lambda[j];
    linear = std::max(linear, std::abs(row));
    const double d = resolved_values_[static_cast<std::size_t>(i)].distance(lambda[i]);
    distance2 += d * d;
  }
  return linear + std::sqrt(distance2);
}

double MoreauStepSolver::evaluate(const MoreauStepOperator& op, ConstVectorRef v_free, ConstVectorRef lambda) {
  v_.noalias() = v_free - op.M * lambda;
  w_ = v_ + gamma_.cwiseProduct(lambda);
  rho_.resolvent(gamma_, w_, resolved_);
  phi_ = v_ - resolved_;
  return phi_.norm();
}

MoreauStepSolverReport MoreauStepSolver::solve_coupled(const MoreauStepOperator& op, ConstVectorRef v_free, VectorRef v,
                                                       VectorRef lambda) {
  // lambda_i in rho_i(v_i)  <=>  v_i = (I + g_i rho_i)^{-1}(v_i + g_i lambda_i) for any g_i > 0; with
  // g_i = M_ii the two terms are on the same scale. Phi is semismooth; its generalized Jacobian is
  // -M - diag(J')(-M + diag(g)) with J' the resolvent derivatives (0 on stuck components).
  const int l = rho_.dimension();
  gamma_ = op.M.diagonal();
  const double scale = 1.0 + v_free.lpNorm<Eigen::Infinity>();
  MoreauStepSolverReport result;
  result.converged = false;
  double norm = evaluate(op, v_free, lambda);
  for (result.iterations = 0; result.iterations < max_iterations_; ++result.iterations) {
    if (phi_.lpNorm<Eigen::Infinity>() <= tolerance_ * scale) {
      result.converged = true;
      break;
    }
    for (int i = 0; i < l; ++i)  // resolved_: of this lambda
      slopes_[i] = maps_[static_cast<std::size_t>(i)]->resolvent_derivative(gamma_[i], w_[i], resolved_[i]);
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

}  // namespace hysim
