#include "hysim/core/piecewise_linear_system.hpp"

#include <fmt/format.h>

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

}  // namespace hysim

namespace hysim {

HybridAutomaton to_hybrid_automaton(const BimodalPwlSystem& s) {
  s.validate();
  const Matrix A1 = s.A1, A2 = s.A2, B = s.B, C = s.C;
  const Vector H = s.H;
  const bool has_input = B.cols() > 0;
  HybridAutomaton::Builder b(s.state_dim(), s.input_dim());
  b.set_output(s.output_dim(), [C](double, ConstVectorRef x, ConstVectorRef, VectorRef y) { y.noalias() = C * x; });
  auto linear_flow = [B, has_input](const Matrix& A) {
    return [A, B, has_input](double, ConstVectorRef x, ConstVectorRef u, VectorRef dx) {
      dx.noalias() = A * x;
      if (has_input) dx.noalias() += B * u;
    };
  };
  auto jacobian = [](const Matrix& A) { return [A](double, ConstVectorRef, ConstVectorRef, MatrixRef J) { J = A; }; };
  // The regions as invariants (mode1: -H^T x >= 0, mode2: H^T x >= 0), so the initial mode follows
  // from x0 and a run started on the wrong side is refused.
  b.add_mode({.name = "mode1", .flow = linear_flow(A1), .jacobian = jacobian(A1),
              .invariant = [H](double, ConstVectorRef x, ConstVectorRef, VectorRef c) { c[0] = -H.dot(x); },
              .invariant_dim = 1});
  b.add_mode({.name = "mode2", .flow = linear_flow(A2), .jacobian = jacobian(A2),
              .invariant = [H](double, ConstVectorRef x, ConstVectorRef, VectorRef c) { c[0] = H.dot(x); },
              .invariant_dim = 1});
  auto plane = [H](double, ConstVectorRef x, ConstVectorRef, VectorRef g) { g[0] = H.dot(x); };
  b.add_transition({.name = "enter_mode2", .from = "mode1", .to = "mode2", .guard = plane,
                    .direction = CrossingDirection::rising});
  b.add_transition({.name = "enter_mode1", .from = "mode2", .to = "mode1", .guard = plane,
                    .direction = CrossingDirection::falling});
  return b.build();
}

}  // namespace hysim
