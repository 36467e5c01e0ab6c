#include <fmt/format.h>

#include "hysim/core/errors.hpp"
#include "hysim/solvers/pwl_exact.hpp"

namespace hysim {

void SignSwitchedLinearSystem::validate() const {
  const int n = state_dim();
  const std::size_t k = planes.size();
  if (n < 1) throw ModelError("SignSwitchedLinearSystem: the input column b is empty, so the state has no entries");
  if (k < 1 || k > 16) throw ModelError(fmt::format("SignSwitchedLinearSystem: {} planes; 1 to 16 are supported", k));
  const std::size_t modes = std::size_t{1} << k;
  if (A.size() != modes || mode_names.size() != modes)
    throw ModelError(fmt::format("SignSwitchedLinearSystem: {} planes need {} matrices and mode names, got {} and {}", k, modes,
                                 A.size(), mode_names.size()));
  if (rising_labels.size() != k || falling_labels.size() != k)
    throw ModelError("SignSwitchedLinearSystem: one rising and one falling label per plane are needed");
  if (!b.allFinite()) throw ModelError("SignSwitchedLinearSystem: b has a NaN or infinite entry");
  for (std::size_t i = 0; i < k; ++i) {
    if (planes[i].size() != n)
      throw ModelError(fmt::format("SignSwitchedLinearSystem: plane {} has {} entries but the state has {}", i, planes[i].size(), n));
    if (!planes[i].allFinite() || planes[i].norm() == 0.0)
      throw ModelError(fmt::format("SignSwitchedLinearSystem: plane {} is zero or not finite", i));
  }
  for (std::size_t q = 0; q < modes; ++q) {
    if (A[q].rows() != n || A[q].cols() != n)
      throw ModelError(fmt::format("SignSwitchedLinearSystem: A of mode '{}' is {}x{} but must be {}x{}", mode_names[q], A[q].rows(),
                                   A[q].cols(), n, n));
    if (!A[q].allFinite()) throw ModelError(fmt::format("SignSwitchedLinearSystem: A of mode '{}' is not finite", mode_names[q]));
  }
}

SignSwitchedLinearSystem SignSwitchedLinearSystem::from(const BimodalPwlSystem& s) {
  s.validate();
  if (s.input_dim() != 1)
    throw ModelError(fmt::format("SignSwitchedLinearSystem::from: the system has {} inputs; the sinusoidal input drives exactly one",
                                 s.input_dim()));
  SignSwitchedLinearSystem out;
  out.planes = {s.H};
  out.A = {s.A1, s.A2};
  out.b = s.B.col(0);
  out.mode_names = {"mode1", "mode2"};
  out.rising_labels = {"enter_mode2"};
  out.falling_labels = {"enter_mode1"};
  return out;
}

SignSwitchedLinearSystem SignSwitchedLinearSystem::plant_and_observer(const BimodalPwlSystem& s, const Matrix& L1,
                                                                      const Matrix& L2) {
  SignSwitchedLinearSystem plant = from(s);
  const int n = s.state_dim();
  for (const auto& [L, name] : {std::pair{&L1, "L1"}, std::pair{&L2, "L2"}}) {
    if (L->rows() != n || L->cols() != s.output_dim())
      throw ModelError(fmt::format("SignSwitchedLinearSystem::plant_and_observer: {} is {}x{} but must be {}x{}", name, L->rows(),
                                   L->cols(), n, s.output_dim()));
    if (!L->allFinite()) throw ModelError(fmt::format("SignSwitchedLinearSystem::plant_and_observer: {} is not finite", name));
  }
  SignSwitchedLinearSystem out;
  out.planes = {Vector::Zero(2 * n), Vector::Zero(2 * n)};
  out.planes[0].head(n) = s.H;
  out.planes[1].tail(n) = s.H;
  out.b.resize(2 * n);
  out.b << plant.b, plant.b;
  const Matrix* Aj[2] = {&s.A1, &s.A2};
  const Matrix* Lj[2] = {&L1, &L2};
  const char* names[2] = {"mode1", "mode2"};
  for (int a = 0; a < 2; ++a)
    for (int e = 0; e < 2; ++e) {
      Matrix A = Matrix::Zero(2 * n, 2 * n);
      A.topLeftCorner(n, n) = *Aj[a];
      A.bottomLeftCorner(n, n) = *Lj[e] * s.C;
      A.bottomRightCorner(n, n) = *Aj[e] - *Lj[e] * s.C;
      out.A.push_back(std::move(A));
      out.mode_names.push_back(fmt::format("{}|{}", names[a], names[e]));
    }
  out.rising_labels = {"plant.enter_mode2", "observer.enter_mode2"};
  out.falling_labels = {"plant.enter_mode1", "observer.enter_mode1"};
  return out;
}

}  // namespace hysim
