#pragma once
// The switched observer (2) of Doris et al. 2008 for a PWL system with N modes as a hybrid
// automaton, coupled with its plant for the event-driven solver, and that coupling as the
// sign-switched linear system the exact solver propagates. The equations are those of
// pwl_observer_modes() (pwl_observer.hpp):
//
//   xhat' = A_j xhat + B u + L_j (y - C xhat),   j = the region of xhat (PwlSystem::mode_of).
//
// Its mode follows the estimate, not the plant (the observer needs no knowledge of the plant's
// mode). Input: (u, y) stacked, m + p entries; output: the estimate xhat (n entries). Modes and
// transitions are named as the plant's (to_hybrid_automaton(PwlSystem)): neighbours a, b get
// "enter_<b>" (a -> b) and "enter_<a>" (b -> a), each firing when the estimate enters the
// target's region; for the bimodal system (1) "enter_mode2" (H^T xhat rising through 0) and
// "enter_mode1" (falling). Coupled with the plant through couple(), the product has the N^2
// modes of the error dynamics (the 4 of eq. (3) for N = 2), named "plant_mode|observer_mode".
// Each mode declares its region as invariant and its Jacobian (A_j - L_j C), so a product's
// initial mode follows from the stacked state and its Jacobian is composed without difference
// quotients of the whole product.
//
//   const PwlSystem beam = PwlSystem::from(models::paper_beam().system());
//   CoupledAutomaton both = couple_pwl_plant_and_observer(beam, {L1, L2});  // event-driven: both.automaton
//   ExactPwlSimulator exact(sign_switched_plant_and_observer(beam, {L1, L2}), sine, options);
//   // both runs log the same modes ("mode2|mode1", ...) and events ("plant.enter_mode2", ...)
//   HybridAutomaton observer = pwl_observer_automaton(beam, {L1, L2});      // the observer alone
#include <vector>

#include "hysim/core/coupling.hpp"
#include "hysim/core/hybrid_automaton.hpp"
#include "hysim/core/piecewise_linear_system.hpp"
#include "hysim/core/sign_switched_linear_system.hpp"
#include "hysim/observers/pwl_observer.hpp"

namespace hysim {

/// N modes, one n x p gain per mode. Throws ModelError for an invalid system or gains of the
/// wrong number, shape or with non-finite entries (naming the gain).
HybridAutomaton pwl_observer_automaton(const PwlSystem& plant, const std::vector<Matrix>& gains);

/// Plant ("plant", input u) and observer ("observer", input (u, y_plant)) as one product
/// automaton with external input u. Its state is [x; xhat], its modes "plant_mode|observer_mode",
/// its output [y; xhat], and its layout says where each lives (layout.state(z, "observer"),
/// layout.component_mode_name(q, "plant"), layout.component_of_event_label(label)). The
/// error-dynamics mode of (3) a product mode stands for is the pair of names; see
/// hysim/core/arc_analysis.hpp for time shares and switch counts.
CoupledAutomaton couple_pwl_plant_and_observer(const PwlSystem& plant, const std::vector<Matrix>& gains);

/// The same plant and observer, z = [x; xhat] driven by u and y = C x, as a sign-switched linear
/// system (planes [H; 0] and [0; H]) for the exact solver:
///   x' = A_a x + B u,   xhat' = (A_b - L_b C) xhat + B u + L_b C x,   a: plant's mode, b: estimate's,
/// its modes and event labels taken from couple_pwl_plant_and_observer, so both runs' logs compare
/// label by label. Needs what SignSwitchedLinearSystem::from(plant) needs (two modes, one
/// boundary, one input); throws ModelError otherwise and for bad gains.
SignSwitchedLinearSystem sign_switched_plant_and_observer(const PwlSystem& plant, const std::vector<Matrix>& gains);

}  // namespace hysim
