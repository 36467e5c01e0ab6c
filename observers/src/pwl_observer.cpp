#include "hysim/observers/pwl_observer.hpp"

#include <fmt/format.h>

#include "hysim/core/errors.hpp"

namespace hysim {

std::vector<PwlObserverMode> pwl_observer_modes(const PwlSystem& plant, const std::vector<Matrix>& gains, const char* caller) {
  plant.validate();
  check_pwl_gains(plant, gains, caller);
  std::vector<PwlObserverMode> modes;
  modes.reserve(gains.size());
  for (int j = 0; j < plant.mode_count(); ++j) {
    const Matrix& L = gains[static_cast<std::size_t>(j)];
    modes.push_back({.A_cl = plant.A[static_cast<std::size_t>(j)] - L * plant.C, .B = plant.B, .L = L});
  }
  return modes;
}

void check_pwl_gains(const PwlSystem& system, const std::vector<Matrix>& gains, const char* caller) {
  const int n = system.state_dim(), p = system.output_dim();
  if (static_cast<int>(gains.size()) != system.mode_count())
    throw ModelError(fmt::format("{}: {} gains for {} modes (one n x p gain L_j per mode)", caller, gains.size(),
                                 system.mode_count()));
  for (std::size_t j = 0; j < gains.size(); ++j) {
    const Matrix& L = gains[j];
    if (L.rows() != n || L.cols() != p)
      throw ModelError(fmt::format("{}: L{} is {}x{} but must be {}x{} (n x p)", caller, j + 1, L.rows(), L.cols(), n, p));
    if (!L.allFinite()) throw ModelError(fmt::format("{}: L{} has a NaN or infinite entry", caller, j + 1));
  }
}

}  // namespace hysim
