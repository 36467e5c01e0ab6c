#include "hysim/models/friction_chain.hpp"

#include <fmt/format.h>

#include <cmath>
#include <memory>
#include <utility>
#include <vector>

#include "hysim/core/errors.hpp"
#include "hysim/core/set_valued/piecewise_linear_maps.hpp"

namespace hysim::models {

double friction_chain_bound(int i) { return 0.1 + 0.05 * (i % 3); }

InclusionModel friction_chain_model(const FrictionChainParameters& p) {
  const std::pair<const char*, double> values[] = {{"k", p.k}, {"c", p.c}, {"F0", p.F0}, {"omega", p.omega}};
  for (const auto& [name, value] : values)
    if (!std::isfinite(value)) throw ModelError(fmt::format("friction_chain_model: {} = {} is not finite", name, value));
  if (p.N < 1) throw ModelError(fmt::format("friction_chain_model: N = {} must be >= 1", p.N));
  if (!(p.k > 0.0)) throw ModelError(fmt::format("friction_chain_model: k = {} must be > 0", p.k));
  if (p.c < 0.0) throw ModelError(fmt::format("friction_chain_model: c = {} must be >= 0", p.c));
  if (!(p.omega > 0.0)) throw ModelError(fmt::format("friction_chain_model: omega = {} must be > 0", p.omega));
  const int N = p.N;
  Matrix A = Matrix::Zero(2 * N, 2 * N), B = Matrix::Zero(2 * N, 1), G = Matrix::Zero(2 * N, N), H = Matrix::Zero(N, 2 * N);
  A.topRightCorner(N, N).setIdentity();
  for (int i = 0; i < N; ++i) {
    A(N + i, i) = -2.0 * p.k;
    if (i > 0) A(N + i, i - 1) = p.k;
    if (i + 1 < N) A(N + i, i + 1) = p.k;
    A(N + i, N + i) = -p.c;
  }
  B(N, 0) = 1.0;
  G.bottomRows(N).setIdentity();
  H.rightCols(N).setIdentity();
  std::vector<std::shared_ptr<const ScalarSetValuedMap>> contacts;
  for (int i = 0; i < N; ++i)
    contacts.push_back(std::make_shared<const SignMap>(-friction_chain_bound(i), friction_chain_bound(i)));

  InclusionModel model;
  model.name = fmt::format("friction-chain-{}", N);
  model.description = fmt::format("{} masses, springs k = {} between neighbours and to both walls, damping {}, Coulomb contacts "
                                  "Fc_i = 0.1 + 0.05 (i mod 3), mass 0 forced by {} sin({} t)",
                                  N, p.k, p.c, p.F0, p.omega);
  model.inclusion.system = LureSystem{.A = A, .B = B, .C = Matrix::Zero(0, 2 * N), .G = G, .H = H};
  model.inclusion.map = DiagonalMap(contacts);
  model.input = [F0 = p.F0, omega = p.omega](double t, VectorRef u) { u[0] = F0 * std::sin(omega * t); };
  model.input_time_scale = 1.0 / p.omega;
  model.x0 = Vector::Zero(2 * N);
  model.t_end = 10.0;
  return model;
}

}  // namespace hysim::models
