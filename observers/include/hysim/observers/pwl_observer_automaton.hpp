#pragma once
// The switched observer (2) of Doris et al. 2008 for a PWL system with N modes, as a hybrid automaton:
//
//   xhat' = A_j xhat + B u + L_j (y - C xhat),   j = the region of xhat (PwlSystem::mode_of).
//
// Its mode follows the estimate, not the plant (the observer needs no knowledge of the plant's
// mode). Input: (u, y) stacked, m + p entries; output: the estimate xhat (n entries). Modes are
// named as the system's modes; neighbours a, b (a boundary joins them) get the transitions
// "enter_<b>" (a -> b) and "enter_<a>" (b -> a), each firing when the estimate enters the
// target's region (the least of the target's slacks rises through 0). For the bimodal system (1)
// they are "enter_mode2" (H^T xhat rising through 0) and "enter_mode1" (falling), as before.
// Coupled with the plant through couple(), the product has
// the N^2 modes of the error dynamics (the 4 of eq. (3) for N = 2), named "plant_mode|observer_mode".
// Each mode declares its region as invariant (its slacks >= 0) and its Jacobian (A_j - L_j C for
// the observer, A_j for the plant), so a product's initial mode follows from the stacked state and
// its Jacobian is composed without difference quotients of the whole product.
//
//   const BimodalPwlSystem beam = models::paper_beam().system();
//   HybridAutomaton observer = pwl_observer_automaton(beam, L1, L2);       // N = 2
//   std::vector<Component> parts{{.name = "plant", .automaton = to_hybrid_automaton(beam)},
//                                {.name = "observer", .automaton = observer,
//                                 .input = [](double, ConstVectorRef u, const ComponentOutputs& y, VectorRef uo) {
//                                   uo << u, y[0];
//                                 }}};
//   HybridAutomaton plant_and_observer = couple(std::move(parts), beam.input_dim()).automaton;
//   // or, in one call: couple_pwl_plant_and_observer(PwlSystem::from(beam), {L1, L2})
#include <vector>

#include "hysim/core/coupling.hpp"
#include "hysim/core/hybrid_automaton.hpp"
#include "hysim/core/piecewise_linear_system.hpp"
#include "hysim/observers/pwl_system.hpp"

namespace hysim {

/// N modes, one n x p gain per mode. Throws ModelError for an invalid system or gains of the
/// wrong number, shape or with non-finite entries (naming the gain).
HybridAutomaton pwl_observer_automaton(const PwlSystem& plant, const std::vector<Matrix>& gains);

/// The bimodal case (1)-(2). Throws ModelError if L1 or L2 is not n x p or not finite.
HybridAutomaton pwl_observer_automaton(const BimodalPwlSystem& plant, const Matrix& L1, const Matrix& L2);

/// The plant (PWL system with N modes) as an automaton: its modes and transitions named as the
/// observer's, input u, output y = C x.
HybridAutomaton to_hybrid_automaton(const PwlSystem& system);

/// Plant ("plant", input u) and observer ("observer", input (u, y_plant)) as one product
/// automaton with external input u. Its state is [x; xhat], its modes "plant_mode|observer_mode",
/// its output [y; xhat]. The error-dynamics mode of (3) a product mode stands for is the pair of
/// names; see hysim/core/arc_analysis.hpp for time shares and switch counts.
HybridAutomaton couple_pwl_plant_and_observer(const PwlSystem& plant, const std::vector<Matrix>& gains);

}  // namespace hysim
