#include "hysim/observers/lure_observer.hpp"

#include <fmt/format.h>

#include <memory>
#include <vector>

#include "hysim/core/errors.hpp"

namespace hysim {

LureObserver::LureObserver(LureInclusion plant, Matrix L, Matrix K, const MonotonicityScan& scan)
    : plant_(std::move(plant)), L_(std::move(L)), K_(std::move(K)) {
  plant_.validate();
  const int n = plant_.state_dim(), p = plant_.output_dim(), l = plant_.multiplier_dim();
  if (p == 0) throw ModelError("LureObserver: the plant has no output (C has 0 rows): there is nothing to inject");
  if (L_.rows() != n || L_.cols() != p)
    throw ModelError(fmt::format("LureObserver: L is {}x{} but must be {}x{} (n x p)", L_.rows(), L_.cols(), n, p));
  if (K_.rows() != l || K_.cols() != p)
    throw ModelError(fmt::format("LureObserver: K is {}x{} but must be {}x{} (l x p)", K_.rows(), K_.cols(), l, p));
  if (!L_.allFinite()) throw ModelError("LureObserver: L has a NaN or infinite entry");
  if (!K_.allFinite()) throw ModelError("LureObserver: K has a NaN or infinite entry");
  require_monotone(plant_.map, scan, "LureObserver", "Theorem II.2");
}

LureInclusion LureObserver::observer_inclusion() const {
  const LureSystem& plant = plant_.system;
  const int n = state_dim(), m = plant.input_dim(), p = plant.output_dim(), l = plant.multiplier_dim();
  LureSystem o;
  o.A = plant.A - L_ * plant.C;
  o.B.resize(n, m + p);
  if (m > 0) o.B.leftCols(m) = plant.B;
  o.B.rightCols(p) = L_;
  o.C = Matrix::Identity(n, n);
  o.G = plant.G;
  o.H = plant.H - K_ * plant.C;
  o.D = Matrix::Zero(l, m + p);
  if (m > 0 && plant.D.size() != 0) o.D.leftCols(m) = plant.D;
  o.D.rightCols(p) = K_;
  LureInclusion observer{.system = std::move(o), .map = plant_.map};
  observer.validate();
  return observer;
}

Vector LurePlantAndObserver::stack(const Vector& x, const Vector& xhat) const {
  if (x.size() != plant_state_dim || xhat.size() != plant_state_dim)
    throw ArgumentError(fmt::format("LurePlantAndObserver::stack: x has {} entries and xhat {}, both need {}", x.size(),
                                    xhat.size(), plant_state_dim));
  Vector z(2 * plant_state_dim);
  z << x, xhat;
  return z;
}

LurePlantAndObserver plant_and_observer(const LureObserver& observer) {
  const LureSystem& s = observer.plant().system;
  const Matrix& L = observer.L();
  const Matrix& K = observer.K();
  const int n = s.state_dim(), m = s.input_dim(), p = s.output_dim(), l = s.multiplier_dim();
  LurePlantAndObserver joint;
  joint.plant_state_dim = n;
  LureSystem& z = joint.inclusion.system;
  z.A = Matrix::Zero(2 * n, 2 * n);
  z.A.topLeftCorner(n, n) = s.A;
  z.A.bottomLeftCorner(n, n) = L * s.C;
  z.A.bottomRightCorner(n, n) = s.A - L * s.C;
  z.B = Matrix::Zero(2 * n, m);
  if (m > 0) z.B << s.B, s.B;
  z.C = Matrix::Zero(p, 2 * n);
  z.C.leftCols(n) = s.C;
  z.G = Matrix::Zero(2 * n, 2 * l);
  z.G.topLeftCorner(n, l) = s.G;
  z.G.bottomRightCorner(n, l) = s.G;
  z.H = Matrix::Zero(2 * l, 2 * n);
  z.H.topLeftCorner(l, n) = s.H;
  z.H.bottomLeftCorner(l, n) = K * s.C;
  z.H.bottomRightCorner(l, n) = s.H - K * s.C;
  if (s.D.size() != 0) {
    z.D = Matrix::Zero(2 * l, m);
    z.D << s.D, s.D;
  }
  std::vector<std::shared_ptr<const ScalarSetValuedMap>> components;
  for (int copy = 0; copy < 2; ++copy)
    for (int i = 0; i < l; ++i) components.push_back(observer.plant().map.component_ptr(i));
  joint.inclusion.map = DiagonalMap(std::move(components));
  joint.inclusion.validate();
  return joint;
}

}  // namespace hysim
