#include "hysim/observers/pwl_observer_automaton.hpp"

#include <fmt/format.h>

#include "hysim/core/errors.hpp"

namespace hysim {

HybridAutomaton pwl_observer_automaton(const BimodalPwlSystem& plant, const Matrix& L1, const Matrix& L2) {
  plant.validate();
  const int n = plant.state_dim(), m = plant.input_dim(), p = plant.output_dim();
  for (const auto& [L, name] : {std::pair{&L1, "L1"}, std::pair{&L2, "L2"}}) {
    if (L->rows() != n || L->cols() != p)
      throw ModelError(fmt::format("pwl_observer_automaton: {} is {}x{} but must be {}x{} (n x p)", name, L->rows(),
                                   L->cols(), n, p));
    if (!L->allFinite()) throw ModelError(fmt::format("pwl_observer_automaton: {} has a NaN or infinite entry", name));
  }
  const Matrix B = plant.B, C = plant.C;
  const Vector H = plant.H;
  HybridAutomaton::Builder b(n, m + p);
  b.set_output(n, [](double, ConstVectorRef xhat, ConstVectorRef, VectorRef y) { y = xhat; });
  // xhat' = A xhat + B u + L (y - C xhat), written with A - L C so that no term needs a temporary
  // (the step loop allocates nothing).
  auto observer_flow = [B, C, m, p](const Matrix& A, const Matrix& L) {
    return [A_LC = Matrix(A - L * C), L, B, m, p](double, ConstVectorRef xhat, ConstVectorRef uy, VectorRef dx) {
      dx.noalias() = A_LC * xhat;
      if (m > 0) dx.noalias() += B * uy.head(m);
      dx.noalias() += L * uy.segment(m, p);
    };
  };
  // d(xhat)/dxhat = A_i - L_i C; the region of xhat as invariant, so a coupled product's initial
  // mode follows from the stacked state.
  auto jacobian = [C](const Matrix& A, const Matrix& L) {
    return [J0 = Matrix(A - L * C)](double, ConstVectorRef, ConstVectorRef, MatrixRef J) { J = J0; };
  };
  b.add_mode({.name = "mode1", .flow = observer_flow(plant.A1, L1), .jacobian = jacobian(plant.A1, L1),
              .invariant = [H](double, ConstVectorRef xhat, ConstVectorRef, VectorRef c) { c[0] = -H.dot(xhat); },
              .invariant_dim = 1});
  b.add_mode({.name = "mode2", .flow = observer_flow(plant.A2, L2), .jacobian = jacobian(plant.A2, L2),
              .invariant = [H](double, ConstVectorRef xhat, ConstVectorRef, VectorRef c) { c[0] = H.dot(xhat); },
              .invariant_dim = 1});
  auto plane = [H](double, ConstVectorRef xhat, ConstVectorRef, VectorRef g) { g[0] = H.dot(xhat); };
  b.add_transition({.name = "enter_mode2", .from = "mode1", .to = "mode2", .guard = plane,
                    .direction = CrossingDirection::rising});
  b.add_transition({.name = "enter_mode1", .from = "mode2", .to = "mode1", .guard = plane,
                    .direction = CrossingDirection::falling});
  return b.build();
}

}  // namespace hysim
