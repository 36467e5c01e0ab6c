#pragma once
// The switched observer (2) of Doris et al. 2008 for a bimodal PWL system, as a hybrid automaton:
//
//   xhat' = A_j xhat + B u + L_j (y - C xhat),   j = 1 if H^T xhat <= 0, else 2.
//
// Its mode follows the estimate, not the plant (the observer needs no knowledge of the plant's
// mode). Input: (u, y) stacked, m + p entries; output: the estimate xhat (n entries). Coupled with
// the plant through couple(), the product has the 4 modes of the error dynamics (eq. 3).
// Each mode declares its region of xhat as invariant (-H^T xhat >= 0, H^T xhat >= 0) and its
// Jacobian A_j - L_j C, so a product's initial mode follows from the stacked state and its
// Jacobian is composed without difference quotients of the whole product.
//
//   HybridAutomaton observer = pwl_observer_automaton(beam, L1, L2);
//   std::vector<Component> parts{{.name = "plant", .automaton = to_hybrid_automaton(beam)},
//                                {.name = "observer", .automaton = observer,
//                                 .input = [](double, ConstVectorRef u, const ComponentOutputs& y, VectorRef uo) {
//                                   uo << u, y[0];
//                                 }}};
//   HybridAutomaton plant_and_observer = couple(std::move(parts), beam.input_dim()).automaton;
#include "hysim/core/piecewise_linear_system.hpp"

namespace hysim {

/// Throws ModelError if L1 or L2 is not n x p or not finite.
HybridAutomaton pwl_observer_automaton(const BimodalPwlSystem& plant, const Matrix& L1, const Matrix& L2);

}  // namespace hysim
