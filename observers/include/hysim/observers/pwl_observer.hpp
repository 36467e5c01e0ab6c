#pragma once
// The switched observer (2) of Doris et al. 2008 for a PWL plant with N modes, as equations: the
// one place its right-hand side is formed. In the mode j of its own estimate (the region of xhat,
// PwlSystem::mode_of) it is linear,
//
//   xhat' = A_j xhat + B u + L_j (y - C xhat) = (A_j - L_j C) xhat + B u + L_j y,
//
// and every converter takes these per-mode matrices from pwl_observer_modes(): the observer
// automaton (pwl_observer_automaton.hpp), the plant and observer stacked for the exact solver
// (sign_switched_plant_and_observer, same header) and the sampled observer's zero-order-hold
// discretisation (sampled_pwl_observer.hpp).
//
//   const PwlSystem beam = PwlSystem::from(models::paper_beam().system());
//   std::vector<PwlObserverMode> modes = pwl_observer_modes(beam, {L1, L2});
//   modes[1].A_cl;   // A_2 - L_2 C, the error dynamics while plant and estimate are both in mode 2
#include <vector>

#include "hysim/core/piecewise_linear_system.hpp"
#include "hysim/core/types.hpp"

namespace hysim {

/// Observer (2) in one mode j of its estimate: xhat' = A_cl xhat + B u + L y.
struct PwlObserverMode {
  Matrix A_cl;  ///< A_j - L_j C (n x n)
  Matrix B;     ///< the plant's B (n x m)
  Matrix L;     ///< L_j (n x p)
};

/// One entry per mode of `plant`. Validates the plant and the gains (check_pwl_gains); `caller`
/// heads the messages.
std::vector<PwlObserverMode> pwl_observer_modes(const PwlSystem& plant, const std::vector<Matrix>& gains,
                                                const char* caller = "pwl_observer_modes");

/// Throws ModelError unless `gains` has one finite n x p matrix per mode; `caller` heads the message.
void check_pwl_gains(const PwlSystem& system, const std::vector<Matrix>& gains, const char* caller);

}  // namespace hysim
