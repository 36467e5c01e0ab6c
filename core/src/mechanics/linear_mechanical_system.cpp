#include "hysim/core/mechanics/linear_mechanical_system.hpp"

#include <fmt/format.h>

#include <cmath>
#include <set>

#include "hysim/core/errors.hpp"

namespace hysim {
namespace {

constexpr const char* who = "LinearMechanicalSystem";

void require_finite(const Matrix& A, const char* name) {
  for (Eigen::Index i = 0; i < A.rows(); ++i)
    for (Eigen::Index j = 0; j < A.cols(); ++j)
      if (!std::isfinite(A(i, j))) throw ModelError(fmt::format("{}: {}({},{}) = {} is not finite", who, name, i, j, A(i, j)));
}

void require_shape(const Matrix& A, const char* name, Eigen::Index rows, Eigen::Index cols, bool may_be_empty) {
  if (may_be_empty && A.size() == 0) return;
  if (A.rows() != rows || A.cols() != cols)
    throw ModelError(fmt::format("{}: {} is {}x{} but must be {}x{}{}", who, name, A.rows(), A.cols(), rows, cols,
                                 may_be_empty ? " (or empty)" : ""));
}

// Symmetric to a relative 1e-12, and its least eigenvalue above `floor` times its largest.
void require_symmetric(const Matrix& A, const char* name, bool definite) {
  if (A.size() == 0) return;
  const double scale = A.cwiseAbs().maxCoeff();
  if ((A - A.transpose()).cwiseAbs().maxCoeff() > 1e-12 * scale)
    throw ModelError(fmt::format("{}: {} must be symmetric (largest |{}(i,j) - {}(j,i)| = {:.3g})", who, name, name, name,
                                 (A - A.transpose()).cwiseAbs().maxCoeff()));
  const Eigen::SelfAdjointEigenSolver<Matrix> eig(0.5 * (A + A.transpose()), Eigen::EigenvaluesOnly);
  const double least = eig.eigenvalues()[0];
  const double tolerance = 1e-12 * std::max(scale, 1e-300);
  if (definite ? !(least > tolerance) : least < -tolerance)
    throw ModelError(fmt::format("{}: {} must be symmetric positive {}definite; its least eigenvalue is {:.6g}", who, name,
                                 definite ? "" : "semi", least));
}

}  // namespace

void LinearMechanicalSystem::validate() const {
  const Eigen::Index n = M.rows();
  if (n < 1 || M.cols() != n) throw ModelError(fmt::format("{}: M must be square and non-empty, got {}x{}", who, M.rows(), M.cols()));
  require_shape(C, "C", n, n, true);
  require_shape(K, "K", n, n, true);
  if (f0.size() != 0 && f0.size() != n) throw ModelError(fmt::format("{}: f0 has {} entries but M is {}x{} (f0 needs {}, or none)", who, f0.size(), n, n, n));
  if (F.size() != 0 && F.rows() != n) throw ModelError(fmt::format("{}: F is {}x{} but needs {} rows (one per dof), or none", who, F.rows(), F.cols(), n));
  if (W.rows() != n || W.cols() < 1)
    throw ModelError(fmt::format("{}: W is {}x{} but must be {}x c with c >= 1 contacts (column i: the gradient of gap i)", who, W.rows(),
                                 W.cols(), n));
  const Eigen::Index c = W.cols();
  if (g0.size() != c) throw ModelError(fmt::format("{}: g0 has {} entries but W has {} columns (one gap per contact)", who, g0.size(), c));
  if (restitution.size() != c)
    throw ModelError(fmt::format("{}: restitution has {} entries but W has {} columns (one coefficient per contact)", who, restitution.size(), c));
  require_finite(M, "M");
  require_finite(C, "C");
  require_finite(K, "K");
  require_finite(f0, "f0");
  require_finite(F, "F");
  require_finite(W, "W");
  require_finite(g0, "g0");
  require_finite(restitution, "restitution");
  require_symmetric(M, "M", true);
  require_symmetric(C, "C", false);
  require_symmetric(K, "K", false);
  for (Eigen::Index i = 0; i < c; ++i) {
    if (W.col(i).cwiseAbs().maxCoeff() == 0.0)
      throw ModelError(fmt::format("{}: column {} of W is zero: the gap of contact {} does not depend on q", who, i, contact_name(int(i))));
    if (!(restitution[i] >= 0.0 && restitution[i] <= 1.0))
      throw ModelError(fmt::format("{}: restitution of contact {} must be in [0, 1], got {}", who, contact_name(int(i)), restitution[i]));
  }
  if (friction.size() != 0) {
    if (friction.size() != c)
      throw ModelError(fmt::format("{}: friction has {} entries but W has {} columns (one coefficient per contact, or none)", who,
                                   friction.size(), c));
    for (Eigen::Index i = 0; i < c; ++i)
      if (!(friction[i] >= 0.0) || !std::isfinite(friction[i]))
        throw ModelError(fmt::format("{}: the friction coefficient of contact {} must be finite and >= 0, got {}", who, contact_name(int(i)),
                                     friction[i]));
  }
  if (has_friction()) {
    if (Wt.rows() != n || Wt.cols() != c)
      throw ModelError(fmt::format("{}: Wt is {}x{} but must be {}x{} (column i: the tangential direction of contact i) when a contact "
                                   "has friction",
                                   who, Wt.rows(), Wt.cols(), n, c));
    require_finite(Wt, "Wt");
    for (Eigen::Index i = 0; i < c; ++i)
      if (friction[i] > 0.0 && Wt.col(i).cwiseAbs().maxCoeff() == 0.0)
        throw ModelError(fmt::format("{}: contact {} has friction mu = {} but column {} of Wt (its tangential direction) is zero", who,
                                     contact_name(int(i)), friction[i], i));
  } else if (Wt.size() != 0 && (Wt.rows() != n || Wt.cols() != c)) {
    throw ModelError(fmt::format("{}: Wt is {}x{} but must be {}x{} (or empty)", who, Wt.rows(), Wt.cols(), n, c));
  }
  if (!contact_names.empty()) {
    if (static_cast<Eigen::Index>(contact_names.size()) != c)
      throw ModelError(fmt::format("{}: {} contact names for {} contacts (give one per column of W, or none)", who, contact_names.size(), c));
    std::set<std::string> seen;
    for (const std::string& name : contact_names) {
      if (name.empty()) throw ModelError(fmt::format("{}: a contact name is empty", who));
      if (!seen.insert(name).second) throw ModelError(fmt::format("{}: contact name '{}' is given twice", who, name));
    }
  }
}

std::string LinearMechanicalSystem::contact_name(int i) const {
  if (i >= 0 && static_cast<std::size_t>(i) < contact_names.size()) return contact_names[static_cast<std::size_t>(i)];
  return fmt::format("c{}", i);
}

bool LinearMechanicalSystem::has_friction() const { return friction.size() != 0 && (friction.array() > 0.0).any(); }

Vector LinearMechanicalSystem::gaps(const Vector& q) const { return W.transpose() * q + g0; }

double LinearMechanicalSystem::energy(const Vector& q, const Vector& v) const {
  double e = 0.5 * v.dot(M * v);
  if (K.size() != 0) e += 0.5 * q.dot(K * q);
  if (f0.size() != 0) e -= f0.dot(q);
  return e;
}

}  // namespace hysim
