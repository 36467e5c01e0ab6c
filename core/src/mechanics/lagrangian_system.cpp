#include "hysim/core/mechanics/lagrangian_system.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <Eigen/Cholesky>
#include <cmath>
#include <set>

#include "hysim/core/errors.hpp"

namespace hysim {

void LagrangianSystem::validate() const {
  constexpr const char* who = "LagrangianSystem";
  if (dofs < 1) throw ModelError(fmt::format("{}: dofs = {} must be >= 1", who, dofs));
  if (contacts < 1) throw ModelError(fmt::format("{}: contacts = {} must be >= 1 (without contacts it is an ODE)", who, contacts));
  if (!mass) throw ModelError(fmt::format("{}: no mass function (mass(q, M))", who));
  if (!gaps) throw ModelError(fmt::format("{}: no gaps function (gaps(q, g))", who));
  if (!gradients) throw ModelError(fmt::format("{}: no gradients function (gradients(q, W), column i the gradient of gap i)", who));
  if (restitution.size() != contacts)
    throw ModelError(fmt::format("{}: restitution has {} entries for {} contacts", who, restitution.size(), contacts));
  for (int i = 0; i < contacts; ++i)
    if (!(restitution[i] >= 0.0 && restitution[i] <= 1.0))
      throw ModelError(fmt::format("{}: restitution of contact {} must be in [0, 1], got {}", who, contact_name(i), restitution[i]));
  if (friction.size() != 0) {
    if (friction.size() != contacts) throw ModelError(fmt::format("{}: friction has {} entries for {} contacts", who, friction.size(), contacts));
    for (int i = 0; i < contacts; ++i)
      if (!(friction[i] >= 0.0) || !std::isfinite(friction[i]))
        throw ModelError(fmt::format("{}: the friction coefficient of contact {} must be finite and >= 0, got {}", who, contact_name(i), friction[i]));
    if ((friction.array() > 0.0).any() && !tangents)
      throw ModelError(fmt::format("{}: a contact has friction but there is no tangents function (tangents(q, Wt), column i the tangential "
                                   "direction of contact i)",
                                   who));
  }
  if (!contact_names.empty()) {
    if (static_cast<int>(contact_names.size()) != contacts)
      throw ModelError(fmt::format("{}: {} contact names for {} contacts", who, contact_names.size(), contacts));
    std::set<std::string> seen;
    for (const std::string& name : contact_names) {
      if (name.empty()) throw ModelError(fmt::format("{}: a contact name is empty", who));
      if (!seen.insert(name).second) throw ModelError(fmt::format("{}: contact name '{}' is given twice", who, name));
    }
  }
}

void LagrangianSystem::check_at(double t, const Vector& q, const Vector& v) const {
  validate();
  constexpr const char* who = "LagrangianSystem";
  if (q.size() != dofs || v.size() != dofs)
    throw ArgumentError(fmt::format("{}: q has {} and v {} entries, the system has {} dofs", who, q.size(), v.size(), dofs));
  Matrix M = Matrix::Constant(dofs, dofs, std::nan(""));
  mass(q, M);
  if (!M.allFinite()) throw ModelError(fmt::format("{}: mass(q) is not finite (or not every entry was written) at q = [{}]", who, fmt::join(q, ", ")));
  if ((M - M.transpose()).cwiseAbs().maxCoeff() > 1e-12 * M.cwiseAbs().maxCoeff())
    throw ModelError(fmt::format("{}: mass(q) is not symmetric at q = [{}]", who, fmt::join(q, ", ")));
  if (Eigen::LLT<Matrix>(M).info() != Eigen::Success)
    throw ModelError(fmt::format("{}: mass(q) is not positive definite at q = [{}]", who, fmt::join(q, ", ")));
  if (force) {
    Vector f = Vector::Constant(dofs, std::nan(""));
    force(t, q, v, f);
    if (!f.allFinite()) throw ModelError(fmt::format("{}: force(t, q, v) is not finite (or not every entry was written) at t = {}", who, t));
  }
  Vector g = Vector::Constant(contacts, std::nan(""));
  gaps(q, g);
  if (!g.allFinite()) throw ModelError(fmt::format("{}: gaps(q) is not finite (or not every entry was written)", who));
  Matrix W = Matrix::Constant(dofs, contacts, std::nan(""));
  gradients(q, W);
  if (!W.allFinite()) throw ModelError(fmt::format("{}: gradients(q) is not finite (or not every entry was written)", who));
  if (tangents) {
    Matrix Wt = Matrix::Constant(dofs, contacts, std::nan(""));
    tangents(q, Wt);
    if (!Wt.allFinite()) throw ModelError(fmt::format("{}: tangents(q) is not finite (or not every entry was written)", who));
  }
}

std::string LagrangianSystem::contact_name(int i) const {
  if (i >= 0 && static_cast<std::size_t>(i) < contact_names.size()) return contact_names[static_cast<std::size_t>(i)];
  return fmt::format("c{}", i);
}

double LagrangianSystem::kinetic_energy(const Vector& q, const Vector& v) const {
  Matrix M(dofs, dofs);
  mass(q, M);
  return 0.5 * v.dot(M * v);
}

LagrangianSystem lagrangian_view(const LinearMechanicalSystem& s, InputSignal input) {
  s.validate();
  LagrangianSystem l;
  l.dofs = s.dofs();
  l.contacts = s.contacts();
  l.mass = [M = s.M](ConstVectorRef, MatrixRef out) { out = M; };
  const bool has_F = s.F.size() != 0;
  Vector u = Vector::Zero(s.input_dim());
  l.force = [f0 = s.f0, F = s.F, C = s.C, K = s.K, input = std::move(input), has_F, u](double t, ConstVectorRef q, ConstVectorRef v,
                                                                                       VectorRef f) mutable {
    f.setZero();
    if (f0.size()) f += f0;
    if (has_F && input) {
      input(t, u);
      f.noalias() += F * u;
    }
    if (C.size()) f.noalias() -= C * v;
    if (K.size()) f.noalias() -= K * q;
  };
  l.gaps = [W = s.W, g0 = s.g0](ConstVectorRef q, VectorRef g) { g.noalias() = W.transpose() * q + g0; };
  l.gradients = [W = s.W](ConstVectorRef, MatrixRef out) { out = W; };
  l.restitution = s.restitution;
  l.contact_names = s.contact_names;
  l.friction = s.friction;
  if (s.has_friction()) l.tangents = [Wt = s.Wt](ConstVectorRef, MatrixRef out) { out = Wt; };
  return l;
}

}  // namespace hysim
