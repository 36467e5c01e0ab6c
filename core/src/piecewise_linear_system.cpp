#include "hysim/core/piecewise_linear_system.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "hysim/core/errors.hpp"

namespace hysim {

void BimodalPwlSystem::validate() const {
  const auto n = A1.rows();
  if (n < 1 || A1.cols() != n) throw ModelError(fmt::format("BimodalPwlSystem: A1 must be square and non-empty, got {}x{}", A1.rows(), A1.cols()));
  if (A2.rows() != n || A2.cols() != n)
    throw ModelError(fmt::format("BimodalPwlSystem: A2 is {}x{} but A1 is {}x{}", A2.rows(), A2.cols(), n, n));
  if (B.rows() != n && B.size() != 0)
    throw ModelError(fmt::format("BimodalPwlSystem: B is {}x{} but needs {} rows", B.rows(), B.cols(), n));
  if (C.cols() != n || C.rows() < 1)
    throw ModelError(fmt::format("BimodalPwlSystem: C is {}x{} but must be p x {} with p >= 1", C.rows(), C.cols(), n));
  if (H.size() != n) throw ModelError(fmt::format("BimodalPwlSystem: H has {} entries but the state has {}", H.size(), n));
  if (!A1.allFinite() || !A2.allFinite() || !B.allFinite() || !C.allFinite() || !H.allFinite())
    throw ModelError("BimodalPwlSystem: a matrix has a NaN or infinite entry");
  if (H.norm() == 0.0) throw ModelError("BimodalPwlSystem: H is zero, so there is no switching plane");
  // Continuity across ker H^T: (A1 - A2) v = 0 for every v with H^T v = 0, i.e. A1 - A2 = d H^T.
  const Matrix dA = A1 - A2;
  const Vector h = H / H.squaredNorm();
  const Matrix residual = dA - (dA * h) * H.transpose();
  const double scale = std::max(1.0, dA.norm());
  if (residual.norm() > 1e-9 * scale)
    throw ModelError(fmt::format(
        "BimodalPwlSystem: the vector field is discontinuous across ker H^T: A1 - A2 is not a multiple of H^T "
        "(relative residual {:.3g})",
        residual.norm() / scale));
}

PwlSystem PwlSystem::from(const BimodalPwlSystem& system) {
  system.validate();
  // B may be empty (n x 0 or 0 x 0); the PWL system's B always has n rows.
  const Matrix B = system.B.size() == 0 ? Matrix::Zero(system.state_dim(), system.input_dim()) : system.B;
  return PwlSystem{.A = {system.A1, system.A2},
                   .B = B,
                   .C = system.C,
                   .boundaries = {PwlBoundary{.mode_a = 0, .mode_b = 1, .H = system.H}},
                   .mode_names = {"mode1", "mode2"}};
}

std::string PwlSystem::mode_name(int j) const {
  if (!mode_names.empty()) return mode_names.at(static_cast<std::size_t>(j));
  return fmt::format("mode{}", j + 1);
}

std::string PwlSystem::entry_label(int j) const { return "enter_" + mode_name(j); }

int PwlSystem::mode_of(ConstVectorRef x) const {
  for (int j = 0; j < mode_count(); ++j) {
    bool inside = true;
    for (const PwlBoundary& b : boundaries) {
      if (b.mode_a == j && !(b.H.dot(x) <= 0.0)) inside = false;
      if (b.mode_b == j && !(b.H.dot(x) > 0.0)) inside = false;
      if (!inside) break;
    }
    if (inside) return j;
  }
  return -1;
}

void PwlSystem::validate() const {
  if (A.empty()) throw ModelError("PwlSystem: no modes (A is empty)");
  if (A.size() < 2) throw ModelError(fmt::format("PwlSystem: needs at least 2 modes, has {}", A.size()));
  const auto n = A.front().rows();
  if (n < 1) throw ModelError("PwlSystem: A[0] is empty");
  for (std::size_t j = 0; j < A.size(); ++j) {
    if (A[j].rows() != n || A[j].cols() != n)
      throw ModelError(fmt::format("PwlSystem: A[{}] is {}x{}, expected {}x{}", j, A[j].rows(), A[j].cols(), n, n));
    if (!A[j].allFinite()) throw ModelError(fmt::format("PwlSystem: A[{}] has a NaN or infinite entry", j));
  }
  if (C.cols() != n || C.rows() < 1) throw ModelError(fmt::format("PwlSystem: C is {}x{}, expected p x {}", C.rows(), C.cols(), n));
  if (!C.allFinite()) throw ModelError("PwlSystem: C has a NaN or infinite entry");
  if (boundaries.empty()) throw ModelError("PwlSystem: no boundary between modes");
  const int modes = mode_count();
  for (std::size_t k = 0; k < boundaries.size(); ++k) {
    const PwlBoundary& b = boundaries[k];
    if (b.mode_a < 0 || b.mode_a >= modes || b.mode_b < 0 || b.mode_b >= modes || b.mode_a == b.mode_b)
      throw ModelError(fmt::format("PwlSystem: boundary {} joins modes {} and {}, need two distinct modes in 0..{}", k,
                                   b.mode_a, b.mode_b, modes - 1));
    if (b.H.size() != n || !b.H.allFinite() || b.H.norm() == 0.0)
      throw ModelError(fmt::format("PwlSystem: boundary {} needs a finite nonzero H with {} entries", k, n));
    const Matrix dA = A[b.mode_a] - A[b.mode_b];
    const Matrix residual = dA - (dA * b.H / b.H.squaredNorm()) * b.H.transpose();
    const double scale = std::max(1.0, dA.norm());
    if (residual.norm() > 1e-9 * scale)
      throw ModelError(fmt::format("PwlSystem: the vector field is discontinuous across boundary {} (A[{}] - A[{}] is not "
                                   "a multiple of H^T, relative residual {:.3g})",
                                   k, b.mode_a, b.mode_b, residual.norm() / scale));
  }
  if (B.rows() != n)
    throw ModelError(fmt::format("PwlSystem: B is {}x{} but the state has n = {} entries", B.rows(), B.cols(), n));
  if (!B.allFinite()) throw ModelError("PwlSystem: B has a NaN or infinite entry");
  if (!mode_names.empty() && static_cast<int>(mode_names.size()) != mode_count())
    throw ModelError(fmt::format("PwlSystem: {} mode names for {} modes", mode_names.size(), mode_count()));
}

namespace {

// Region j as slacks that are all > 0 inside it: H^T x for boundaries with j on the H^T x > 0 side,
// -H^T x for those with j on the H^T x <= 0 side.
std::vector<Vector> region_slacks(const PwlSystem& system, int j) {
  std::vector<Vector> slacks;
  for (const PwlBoundary& b : system.boundaries) {
    if (b.mode_b == j) slacks.push_back(b.H);
    if (b.mode_a == j) slacks.push_back(-b.H);
  }
  return slacks;
}

}  // namespace

// For every pair of neighbours (a, b) the transitions a -> b and b -> a. The one into b fires
// when min of b's slacks rises through 0, i.e. when the state enters region b: with more than two
// modes a crossed plane leads into the neighbour whose other constraints hold. Each mode declares
// its region as invariant (every slack >= 0), so a run's initial mode, and a coupled product's,
// follows from the state; and its constant Jacobian, so CVODE (and a coupled product) needs no
// difference quotients.
void add_pwl_modes_and_transitions(const PwlSystem& system, HybridAutomaton::Builder& builder,
                                   const std::function<FlowFunction(int mode)>& flow_of,
                                   const std::function<Matrix(int mode)>& jacobian_of) {
  for (int j = 0; j < system.mode_count(); ++j) {
    std::vector<Vector> slacks = region_slacks(system, j);
    const int count = static_cast<int>(slacks.size());
    Mode mode{.name = system.mode_name(j), .flow = flow_of(j),
              .jacobian = [J0 = jacobian_of(j)](double, ConstVectorRef, ConstVectorRef, MatrixRef J) { J = J0; }};
    if (count > 0) {
      mode.invariant = [slacks = std::move(slacks)](double, ConstVectorRef x, ConstVectorRef, VectorRef c) {
        for (std::size_t k = 0; k < slacks.size(); ++k) c[static_cast<Eigen::Index>(k)] = slacks[k].dot(x);
      };
      mode.invariant_dim = count;
    }
    builder.add_mode(std::move(mode));
  }
  std::vector<std::pair<int, int>> added;
  auto add = [&](int from, int to) {
    for (const auto& pair : added)
      if (pair == std::pair{from, to}) return;
    added.emplace_back(from, to);
    auto enter = [slacks = region_slacks(system, to)](double, ConstVectorRef x, ConstVectorRef, VectorRef g) {
      double margin = slacks.front().dot(x);
      for (std::size_t k = 1; k < slacks.size(); ++k) margin = std::min(margin, slacks[k].dot(x));
      g[0] = margin;
    };
    builder.add_transition({.name = system.entry_label(to), .from = system.mode_name(from), .to = system.mode_name(to),
                            .guard = enter, .direction = CrossingDirection::rising});
  };
  for (const PwlBoundary& b : system.boundaries) {
    add(b.mode_a, b.mode_b);
    add(b.mode_b, b.mode_a);
  }
}

HybridAutomaton to_hybrid_automaton(const PwlSystem& system) {
  system.validate();
  const int n = system.state_dim(), m = system.input_dim();
  HybridAutomaton::Builder builder(n, m);
  builder.set_output(system.output_dim(),
                     [C = system.C](double, ConstVectorRef x, ConstVectorRef, VectorRef y) { y.noalias() = C.lazyProduct(x); });
  add_pwl_modes_and_transitions(system, builder, [&](int j) -> FlowFunction {
    return [A = system.A[static_cast<std::size_t>(j)], B = system.B, m](double, ConstVectorRef x, ConstVectorRef u,
                                                                          VectorRef dx) {
      dx.noalias() = A.lazyProduct(x);
      if (m > 0) dx.noalias() += B.lazyProduct(u);
    };
  }, [&](int j) { return system.A[static_cast<std::size_t>(j)]; });
  return builder.build();
}


}  // namespace hysim
