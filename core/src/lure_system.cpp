#include "hysim/core/lure_system.hpp"

#include <fmt/format.h>

#include "hysim/core/errors.hpp"

namespace hysim {
namespace {

void require_finite(const Matrix& M, const char* name) {
  for (Eigen::Index i = 0; i < M.rows(); ++i)
    for (Eigen::Index j = 0; j < M.cols(); ++j)
      if (!std::isfinite(M(i, j)))
        throw ModelError(fmt::format("LureSystem: {}({},{}) = {} is not finite", name, i, j, M(i, j)));
}

}  // namespace

void LureSystem::validate() const {
  const auto n = A.rows();
  if (n < 1 || A.cols() != n) throw ModelError(fmt::format("LureSystem: A must be square and non-empty, got {}x{}", A.rows(), A.cols()));
  if (B.rows() != n && !(B.size() == 0))
    throw ModelError(fmt::format("LureSystem: B is {}x{} but A is {}x{} (B needs {} rows)", B.rows(), B.cols(), n, n, n));
  if (C.cols() != n && !(C.size() == 0))
    throw ModelError(fmt::format("LureSystem: C is {}x{} but A is {}x{} (C needs {} columns)", C.rows(), C.cols(), n, n, n));
  if (G.rows() != n || G.cols() < 1)
    throw ModelError(fmt::format("LureSystem: G is {}x{} but must be {}x l with l >= 1", G.rows(), G.cols(), n));
  if (H.rows() != G.cols() || H.cols() != n)
    throw ModelError(fmt::format("LureSystem: H is {}x{} but G is {}x{} (H must be {}x{})", H.rows(), H.cols(), G.rows(),
                                 G.cols(), G.cols(), n));
  if (D.size() != 0 && (D.rows() != G.cols() || D.cols() != B.cols()))
    throw ModelError(fmt::format("LureSystem: D is {}x{} but must be {}x{} (l x m)", D.rows(), D.cols(), G.cols(), B.cols()));
  require_finite(A, "A");
  require_finite(B, "B");
  require_finite(C, "C");
  require_finite(G, "G");
  require_finite(H, "H");
  require_finite(D, "D");
  Eigen::FullPivLU<Matrix> lu(G);
  if (lu.rank() < G.cols())
    throw ModelError(fmt::format("LureSystem: G ({}x{}) must have full column rank, has rank {}", G.rows(), G.cols(), lu.rank()));
}

}  // namespace hysim
