#include "hysim/core/sign_switched_linear_system.hpp"

#include <fmt/format.h>

#include "hysim/core/errors.hpp"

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

SignSwitchedLinearSystem SignSwitchedLinearSystem::from(const PwlSystem& s) {
  s.validate();
  if (s.mode_count() != 2 || s.boundaries.size() != 1)
    throw ModelError(fmt::format("SignSwitchedLinearSystem::from: the system has {} modes and {} boundaries; a sign-switched "
                                 "system of one plane has 2 modes and 1 boundary",
                                 s.mode_count(), s.boundaries.size()));
  if (s.input_dim() != 1)
    throw ModelError(fmt::format("SignSwitchedLinearSystem::from: the system has {} inputs; the sinusoidal input drives exactly one",
                                 s.input_dim()));
  const PwlBoundary& boundary = s.boundaries.front();
  const auto below = static_cast<std::size_t>(boundary.mode_a), above = static_cast<std::size_t>(boundary.mode_b);
  SignSwitchedLinearSystem out;
  out.planes = {boundary.H};
  out.A = {s.A[below], s.A[above]};
  out.b = s.B.col(0);
  out.mode_names = {s.mode_name(boundary.mode_a), s.mode_name(boundary.mode_b)};
  out.rising_labels = {s.entry_label(boundary.mode_b)};
  out.falling_labels = {s.entry_label(boundary.mode_a)};
  return out;
}

}  // namespace hysim
