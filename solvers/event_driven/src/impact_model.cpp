#include "impact_model.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "hysim/core/errors.hpp"

namespace hysim::detail {

ImpactModel::ImpactModel(const LinearMechanicalSystem& s) : sys(s), lcp(std::max(1, static_cast<int>(s.W.cols()))) {
  n = sys.dofs();
  c = sys.contacts();
  m = sys.input_dim();
  const Eigen::LLT<Matrix> M_llt(sys.M);
  Minv = M_llt.solve(Matrix::Identity(n, n));
  MinvW = Minv * sys.W;
  Delassus = sys.W.transpose() * MinvW;
  MinvK = sys.K.size() ? Matrix(Minv * sys.K) : Matrix::Zero(n, n);
  MinvC = sys.C.size() ? Matrix(Minv * sys.C) : Matrix::Zero(n, n);
  MinvF = sys.F.size() ? Matrix(Minv * sys.F) : Matrix::Zero(n, 0);
  Minv_f0 = sys.f0.size() ? Vector(Minv * sys.f0) : Vector::Zero(n);
  single_coordinate.assign(static_cast<std::size_t>(c), -1);
  for (int i = 0; i < c; ++i) {
    if ((sys.W.col(i).array() != 0.0).count() != 1) continue;
    Eigen::Index j = 0;
    sys.W.col(i).cwiseAbs().maxCoeff(&j);
    single_coordinate[static_cast<std::size_t>(i)] = static_cast<int>(j);
  }
  u.setZero(m);
  a_free.setZero(n);
  rhs_k.setZero(c);
  lambda_held.setZero(c);
  x.setZero(2 * n);
  projected_MinvK = MinvK;
  projected_MinvC = MinvC;
  x_minus.setZero(2 * n);
  D_sub.setZero(c, c);
  b_sub.setZero(c);
  z_sub.setZero(c);
  w_sub.setZero(c);
  basis.assign(static_cast<std::size_t>(c), 0);
  subset.reserve(static_cast<std::size_t>(c));
  phases.assign(static_cast<std::size_t>(c), ContactPhase::free);
  projector = Matrix::Identity(n, n);
  }


void ImpactModel::free_acceleration(double t, ConstVectorRef q, ConstVectorRef v) {
  a_free = Minv_f0;
  if (m > 0) {
  if (input && *input) (*input)(t, u);
  else u.setZero();
  a_free.noalias() += MinvF * u;
  }
  if (sys.K.size()) a_free.noalias() -= MinvK * q;
  if (sys.C.size()) a_free.noalias() -= MinvC * v;
}

// lambda_C = -D_CC^{-1} W_C^T a_free, into lambda_held (by position in `held`).
void ImpactModel::held_forces() {
  const auto k = static_cast<Eigen::Index>(held.size());
  for (Eigen::Index a = 0; a < k; ++a) rhs_k[a] = -sys.W.col(held[static_cast<std::size_t>(a)]).dot(a_free);
  lambda_held.head(k) = held_llt.solve(rhs_k.head(k));
}

void ImpactModel::set_held_operators() {
  held.clear();
  for (int i = 0; i < c; ++i)
    if (phases[static_cast<std::size_t>(i)] == ContactPhase::contact) held.push_back(i);
  projector.setIdentity();
  if (held.empty()) {
    projected_MinvK = MinvK;
    projected_MinvC = MinvC;
    return;
  }
  const auto k = static_cast<Eigen::Index>(held.size());
  Matrix D_cc(k, k), MinvW_c(n, k), W_c(n, k);
  for (Eigen::Index a = 0; a < k; ++a) {
    MinvW_c.col(a) = MinvW.col(held[static_cast<std::size_t>(a)]);
    W_c.col(a) = sys.W.col(held[static_cast<std::size_t>(a)]);
    for (Eigen::Index b = 0; b < k; ++b) D_cc(a, b) = Delassus(held[static_cast<std::size_t>(a)], held[static_cast<std::size_t>(b)]);
  }
  held_llt.compute(D_cc);
  if (held_llt.info() != Eigen::Success) throw ModelError("ImpactEventDriven: the held contacts are dependent (their Delassus matrix is singular)");
  projector -= MinvW_c * held_llt.solve(W_c.transpose());
  // The Jacobian's blocks for this held set (CVODE asks for them at every Newton setup).
  projected_MinvK.noalias() = projector * MinvK;
  projected_MinvC.noalias() = projector * MinvC;
}

int ImpactModel::rhs(double t, ConstVectorRef xs, VectorRef xdot) {
  try {
    free_acceleration(t, xs.head(n), xs.tail(n));
    xdot.head(n) = xs.tail(n);
    if (held.empty()) xdot.tail(n) = a_free;
    else xdot.tail(n).noalias() = projector * a_free;
    return 0;
  } catch (...) {
    callback_error = std::current_exception();
    return -1;
  }
}

int ImpactModel::roots(double t, ConstVectorRef xs, VectorRef g) {
  try {
    if (!held.empty()) {
      free_acceleration(t, xs.head(n), xs.tail(n));
      held_forces();
    }
    std::size_t a = 0;
    for (int i = 0; i < c; ++i) {
      if (phases[static_cast<std::size_t>(i)] == ContactPhase::contact) g[i] = lambda_held[static_cast<Eigen::Index>(a++)];
      else g[i] = sys.W.col(i).dot(xs.head(n)) + sys.g0[i];
    }
    return 0;
  } catch (...) {
    callback_error = std::current_exception();
    return -1;
  }
}

int ImpactModel::jacobian(double, ConstVectorRef, MatrixRef jac) {
  jac.setZero();
  jac.topRightCorner(n, n).setIdentity();
  jac.bottomLeftCorner(n, n) = -projected_MinvK;
  jac.bottomRightCorner(n, n) = -projected_MinvC;
  return 0;
}


// Solves w = D_SS z + b on `subset`; false with `why` on failure.
bool ImpactModel::solve_subset(std::string& why) {
  const auto k = static_cast<int>(subset.size());
  for (int a = 0; a < k; ++a)
    for (int b = 0; b < k; ++b) D_sub(a, b) = Delassus(subset[static_cast<std::size_t>(a)], subset[static_cast<std::size_t>(b)]);
  std::fill(basis.begin(), basis.end(), 0);
  const LcpReport r = lcp.solve(D_sub.data(), D_sub.outerStride(), k, b_sub.data(), z_sub.data(), w_sub.data(), basis.data());
  if (r.status == LcpStatus::solved) return true;
  std::string names;
  for (int i : subset) names += (names.empty() ? "" : ", ") + sys.contact_name(i);
  why = fmt::format("the contact problem of {} was not solved: {}, residual {:.3g}", names, to_string(r.status), r.residual);
  return false;
}


// Puts held contact i on its gap and at rest along its coordinate, when it has one.
void ImpactModel::pin(int i) {
  if (const int j = single_coordinate[static_cast<std::size_t>(i)]; j >= 0) {
    x[j] = -sys.g0[i] / sys.W(j, i);
    x[n + j] = 0.0;
  } else {
    // Remove the residual contact velocity along M^{-1} w_i.
    const double U = sys.W.col(i).dot(x.tail(n));
    x.tail(n) -= MinvW.col(i) * (U / Delassus(i, i));
  }
}

// The acceleration-level problem on `candidates` (at g = 0, U = 0) together with the held
// contacts: which of them carry a force. Sets phases; false with `why` on failure.
bool ImpactModel::sort_contacts(double t, const std::vector<int>& candidates, std::string& why) {
  subset.clear();
  for (int i = 0; i < c; ++i)
    if (phases[static_cast<std::size_t>(i)] == ContactPhase::contact || std::find(candidates.begin(), candidates.end(), i) != candidates.end())
      subset.push_back(i);
  if (subset.empty()) return true;
  free_acceleration(t, x.head(n), x.tail(n));
  for (std::size_t a = 0; a < subset.size(); ++a) b_sub[static_cast<Eigen::Index>(a)] = sys.W.col(subset[a]).dot(a_free);
  if (!solve_subset(why)) return false;
  for (std::size_t a = 0; a < subset.size(); ++a) {
    const double force = z_sub[static_cast<Eigen::Index>(a)];
    phases[static_cast<std::size_t>(subset[a])] = force > 1e-12 * std::max(1.0, b_sub.head(static_cast<Eigen::Index>(subset.size())).cwiseAbs().maxCoeff())
                                                      ? ContactPhase::contact
                                                      : ContactPhase::free;
  }
  return true;
}


}  // namespace hysim::detail
