#pragma once
// Can each set-valued component of a Lur'e inclusion stick? The event-driven converters (the
// stick/slip automaton, ContactEventDriven) hold a stuck contact at its set-valued point s with
// the multiplier that keeps v_i = s, which exists only if the multiplier acts on v_i directly and
// against it: (H G)_ii > 0. With (H G)_ii = 0 the relative degree of v_i with respect to the
// multiplier is above one (a relay acting on the third derivative of its switching variable, a
// diode behind an inductor): the motion on v_i = s is a sliding mode of higher order that no
// stick mode describes. Time-stepping needs only M = h H (I - h theta A)^-1 G > 0, which such
// systems often have, so the refusal points there.
//
//   require_sticking_contacts(inclusion, "make_stick_slip_automaton");   // throws ModelError
#include <string_view>

#include "hysim/core/lure_inclusion.hpp"

namespace hysim {

/// Throws ModelError for the first component i of the map with a set-valued point whose (H G)_ii
/// is not > 0, saying why the converter `caller` cannot represent it and what to use instead.
/// Components without set-valued points (saturations, smooth laws) need nothing. The inclusion
/// must be valid (LureInclusion::validate).
void require_sticking_contacts(const LureInclusion& inclusion, std::string_view caller);

}  // namespace hysim
