// The flow of a Lur'e inclusion with l contacts in one region vector (see contact_model.hpp).
#include "contact_model.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>

#include "hysim/core/errors.hpp"
#include "hysim/core/set_valued/sticking_contacts.hpp"

namespace hysim::detail {

ContactModel::ContactModel(const LureInclusion& inclusion) {
  inclusion.validate();
  const LureSystem& system = inclusion.system;
  const DiagonalMap& rho = inclusion.map;
  n = system.state_dim();
  m = system.input_dim();
  l = system.multiplier_dim();
  A = system.A;
  B = system.B;
  G = system.G;
  D = system.D.size() != 0 ? system.D : Matrix::Zero(l, m);
  has_D = D.size() != 0 && D.lpNorm<Eigen::Infinity>() != 0.0;
  const double nnz = static_cast<double>((A.array() != 0.0).count());
  use_sparse_A = nnz <= 0.3 * static_cast<double>(n) * static_cast<double>(n);
  if (use_sparse_A) A_sparse = A.sparseView();
  HG = system.H * system.G;
  hg_diagonal = (HG - Matrix(HG.diagonal().asDiagonal())).lpNorm<Eigen::Infinity>() == 0.0;
  for (int i = 0; i < l; ++i) {
    Contact c;
    c.map = rho.component_ptr(i);
    const auto points = c.map->set_valued_points();
    c.points.assign(points.begin(), points.end());
    for (double s : c.points) {
      const Interval set = c.map->value(s);
      if (!std::isfinite(set.lower) || !std::isfinite(set.upper))
        throw ModelError(fmt::format("ContactEventDriven: contact {} ({}) has rho({}) = [{}, {}], unbounded; a stuck "
                                     "contact needs a bounded set value",
                                     i, c.map->describe(), s, set.lower, set.upper));
      c.lo.push_back(set.lower);
      c.hi.push_back(set.upper);
    }
    for (int j = 0; j < n; ++j)
      if (system.H(i, j) != 0.0) c.h_row.emplace_back(j, system.H(i, j));
    for (int r = 0; r < n; ++r)
      if (system.G(r, i) != 0.0) c.g_col.emplace_back(r, system.G(r, i));
    c.region_count = c.map->region_count();
    max_regions = std::max(max_regions, c.region_count);
    contacts.push_back(std::move(c));
  }
  require_sticking_contacts(inclusion, "ContactEventDriven");
  regions.assign(static_cast<std::size_t>(l), 0);
  stuck.reserve(static_cast<std::size_t>(l));
  u = Vector::Zero(m);
  v = Vector::Zero(l);
  lambda = Vector::Zero(l);
  rs = Vector::Zero(l);
  ls = Vector::Zero(l);
  w = Vector::Zero(n);
  Z = Z2 = Matrix::Zero(l, n);
  directions.resize(static_cast<std::size_t>(2 * l));
  missed_flags.assign(static_cast<std::size_t>(2 * l), 0);
  for (int i = 0; i < l; ++i) {
    directions[static_cast<std::size_t>(2 * i)] = -1;     // v_i to the point below / lambda_i below lo
    directions[static_cast<std::size_t>(2 * i + 1)] = 1;  // v_i to the point above / lambda_i above hi
  }
  stuck_key.assign(static_cast<std::size_t>(l), '0');
}

double ContactModel::branch_value(int i, double vi) const {
  const Contact& c = contacts[static_cast<std::size_t>(i)];
  const int b = regions[static_cast<std::size_t>(i)] / 2;  // branch b lies between points b - 1 and b
  if (b > 0 && vi <= c.points[static_cast<std::size_t>(b - 1)]) return c.hi[static_cast<std::size_t>(b - 1)];
  if (b < static_cast<int>(c.points.size()) && vi >= c.points[static_cast<std::size_t>(b)])
    return c.lo[static_cast<std::size_t>(b)];
  return c.map->value(vi).lower;
}

double ContactModel::branch_slope(int i, double vi) const {
  const Contact& c = contacts[static_cast<std::size_t>(i)];
  const int b = regions[static_cast<std::size_t>(i)] / 2;
  if (b > 0 && vi <= c.points[static_cast<std::size_t>(b - 1)]) return 0.0;
  if (b < static_cast<int>(c.points.size()) && vi >= c.points[static_cast<std::size_t>(b)]) return 0.0;
  return c.map->branch_slope(vi);
}

void ContactModel::eval_input(double t) {
  if (m == 0) return;
  if (input && *input) {
    (*input)(t, u);
    if (!u.allFinite())
      throw ArgumentError(fmt::format("contact event-driven run: the input u(t) is not finite at t = {}", t));
  } else {
    u.setZero();
  }
}

void ContactModel::evaluate(double t, ConstVectorRef xs) {
  eval_input(t);
  if (use_sparse_A)
    w.noalias() = A_sparse * xs;
  else
    w.noalias() = A * xs;
  if (m > 0) w.noalias() += B * u;
  for (int i = 0; i < l; ++i) {
    v[i] = velocity(i, xs);
    if (region_is_stuck(regions[static_cast<std::size_t>(i)])) continue;
    lambda[i] = branch_value(i, v[i]);
    for (auto [r, g] : contacts[static_cast<std::size_t>(i)].g_col) w[r] -= g * lambda[i];
  }
  const int k = static_cast<int>(stuck.size());
  if (k == 0) return;
  for (int a = 0; a < k; ++a) {
    double value = 0.0;
    for (auto [j, h] : contacts[static_cast<std::size_t>(stuck[static_cast<std::size_t>(a)])].h_row) value += h * w[j];
    rs[a] = value;
  }
  if (hg_diagonal) {
    for (int a = 0; a < k; ++a) ls[a] = rs[a] / HG(stuck[static_cast<std::size_t>(a)], stuck[static_cast<std::size_t>(a)]);
  } else {
    ls.head(k) = factor->solve(rs.head(k));
  }
  for (int a = 0; a < k; ++a) {
    const int i = stuck[static_cast<std::size_t>(a)];
    lambda[i] = ls[a];
    for (auto [r, g] : contacts[static_cast<std::size_t>(i)].g_col) w[r] -= g * ls[a];
  }
}

int ContactModel::rhs(double t, ConstVectorRef xs, VectorRef xdot) {
  try {
    evaluate(t, xs);
    xdot = w;
    return 0;
  } catch (...) {
    callback_error = std::current_exception();
    return -1;
  }
}

int ContactModel::roots(double t, ConstVectorRef xs, VectorRef g) {
  try {
    evaluate(t, xs);
    for (int i = 0; i < l; ++i) {
      const Contact& c = contacts[static_cast<std::size_t>(i)];
      const int r = regions[static_cast<std::size_t>(i)];
      if (region_is_stuck(r)) {
        const auto p = static_cast<std::size_t>((r - 1) / 2);
        g[2 * i] = lambda[i] - c.lo[p];
        g[2 * i + 1] = lambda[i] - c.hi[p];
      } else {
        const int b = r / 2;
        g[2 * i] = b > 0 ? v[i] - c.points[static_cast<std::size_t>(b - 1)] : 1.0;
        g[2 * i + 1] = b < static_cast<int>(c.points.size()) ? v[i] - c.points[static_cast<std::size_t>(b)] : 1.0;
      }
    }
    return 0;
  } catch (...) {
    callback_error = std::current_exception();
    return -1;
  }
}

int ContactModel::jacobian(double t, ConstVectorRef xs, MatrixRef J) {
  try {
    eval_input(t);
    J = A;
    for (int i = 0; i < l; ++i) {
      if (region_is_stuck(regions[static_cast<std::size_t>(i)])) continue;
      const double slope = branch_slope(i, velocity(i, xs));
      if (slope == 0.0) continue;
      const Contact& c = contacts[static_cast<std::size_t>(i)];
      for (auto [j, h] : c.h_row)
        for (auto [r, g] : c.g_col) J(r, j) -= slope * g * h;
    }
    const int k = static_cast<int>(stuck.size());
    if (k == 0) return 0;
    for (int a = 0; a < k; ++a) {
      Z.row(a).setZero();
      for (auto [j, h] : contacts[static_cast<std::size_t>(stuck[static_cast<std::size_t>(a)])].h_row) Z.row(a) += h * J.row(j);
    }
    if (hg_diagonal) {
      for (int a = 0; a < k; ++a) Z.row(a) /= HG(stuck[static_cast<std::size_t>(a)], stuck[static_cast<std::size_t>(a)]);
    } else {
      Z2.topRows(k) = factor->solve(Z.topRows(k));
      Z.topRows(k) = Z2.topRows(k);
    }
    for (int a = 0; a < k; ++a)
      for (auto [r, g] : contacts[static_cast<std::size_t>(stuck[static_cast<std::size_t>(a)])].g_col) J.row(r) -= g * Z.row(a);
    return 0;
  } catch (...) {
    callback_error = std::current_exception();
    return -1;
  }
}

void ContactModel::refresh_stuck() {
  stuck.clear();
  for (int i = 0; i < l; ++i)
    if (region_is_stuck(regions[static_cast<std::size_t>(i)])) stuck.push_back(i);
  if (hg_diagonal || stuck.empty()) return;
  for (int i = 0; i < l; ++i)
    stuck_key[static_cast<std::size_t>(i)] = region_is_stuck(regions[static_cast<std::size_t>(i)]) ? '1' : '0';
  auto it = factors.find(stuck_key);
  if (it == factors.end()) {
    const auto k = static_cast<Eigen::Index>(stuck.size());
    Matrix M(k, k);
    for (Eigen::Index a = 0; a < k; ++a)
      for (Eigen::Index b = 0; b < k; ++b) M(a, b) = HG(stuck[static_cast<std::size_t>(a)], stuck[static_cast<std::size_t>(b)]);
    auto lu = std::make_unique<Eigen::PartialPivLU<Matrix>>(M);
    if (!(lu->rcond() > 1e-12))
      throw ModelError(fmt::format("contact event-driven run: H_S G_S is singular (reciprocal condition {:.3g}) for the stuck "
                                   "contacts {{{}}}: their multipliers are not determined by H_S xdot = 0",
                                   lu->rcond(), fmt::join(stuck, ", ")));
    ++factorizations;
    it = factors.emplace(stuck_key, std::move(lu)).first;
  }
  factor = it->second.get();
}

bool ContactModel::find_missed_crossings(double t, ConstVectorRef xs) {
  evaluate(t, xs);
  bool any = false;
  for (int i = 0; i < l; ++i) {
    const Contact& c = contacts[static_cast<std::size_t>(i)];
    const int r = regions[static_cast<std::size_t>(i)];
    bool low = false, high = false;
    if (region_is_stuck(r)) {
      const auto p = static_cast<std::size_t>((r - 1) / 2);
      low = lambda[i] < c.lo[p] - 1e-10 * (1.0 + std::abs(c.lo[p]));
      high = lambda[i] > c.hi[p] + 1e-10 * (1.0 + std::abs(c.hi[p]));
    } else {
      const int b = r / 2;
      if (b > 0) {
        const double s_lo = c.points[static_cast<std::size_t>(b - 1)];
        low = v[i] < s_lo - 1e-10 * (1.0 + std::abs(s_lo));
      }
      if (b < static_cast<int>(c.points.size())) {
        const double s_hi = c.points[static_cast<std::size_t>(b)];
        high = v[i] > s_hi + 1e-10 * (1.0 + std::abs(s_hi));
      }
    }
    missed_flags[static_cast<std::size_t>(2 * i)] = low ? -1 : 0;
    missed_flags[static_cast<std::size_t>(2 * i + 1)] = high ? 1 : 0;
    any = any || low || high;
  }
  return any;
}

void ContactModel::check_regions_match(double t, ConstVectorRef xs) {
  eval_input(t);
  for (int i = 0; i < l; ++i) {
    const Contact& c = contacts[static_cast<std::size_t>(i)];
    const int r = regions[static_cast<std::size_t>(i)];
    const double vi = velocity(i, xs), tol = 1e-9 * (1.0 + std::abs(vi));
    bool ok = true;
    if (region_is_stuck(r)) {
      ok = std::abs(vi - point_of(i, r)) <= tol;
    } else {
      const int b = r / 2;
      if (b > 0 && vi < c.points[static_cast<std::size_t>(b - 1)] - tol) ok = false;
      if (b < static_cast<int>(c.points.size()) && vi > c.points[static_cast<std::size_t>(b)] + tol) ok = false;
    }
    if (!ok)
      throw ArgumentError(fmt::format("contact event-driven run: contact {} is in region {} but v_{} = {}", i,
                                      c.map->region_name(r), i, vi));
  }
}

}  // namespace hysim::detail
