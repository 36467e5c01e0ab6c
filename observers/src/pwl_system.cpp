#include "hysim/observers/pwl_system.hpp"

#include <fmt/format.h>

#include "hysim/core/errors.hpp"

namespace hysim {

PwlSystem PwlSystem::from(const BimodalPwlSystem& system) {
  system.validate();
  return PwlSystem{.A = {system.A1, system.A2},
                   .B = system.B,
                   .C = system.C,
                   .boundaries = {PwlBoundary{.mode_a = 0, .mode_b = 1, .H = system.H}},
                   .mode_names = {"mode1", "mode2"}};
}

std::string PwlSystem::mode_name(int j) const {
  if (!mode_names.empty()) return mode_names.at(static_cast<std::size_t>(j));
  return fmt::format("mode{}", j + 1);
}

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

PwlObserverProblem PwlSystem::observer_problem() const {
  return PwlObserverProblem{.A = A, .C = C, .boundaries = boundaries};
}

void PwlSystem::validate() const {
  if (A.empty()) throw ModelError("PwlSystem: no modes (A is empty)");
  // Dimensions, finiteness, boundaries and continuity are the design problem's checks.
  observer_problem().validate();
  const int n = state_dim();
  if (B.rows() != n)
    throw ModelError(fmt::format("PwlSystem: B is {}x{} but the state has n = {} entries", B.rows(), B.cols(), n));
  if (!B.allFinite()) throw ModelError("PwlSystem: B has a NaN or infinite entry");
  if (!mode_names.empty() && static_cast<int>(mode_names.size()) != mode_count())
    throw ModelError(
        fmt::format("PwlSystem: {} mode names for {} modes", mode_names.size(), mode_count()));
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
