#include "hysim/core/set_valued/sticking_contacts.hpp"

#include <fmt/format.h>

#include "hysim/core/errors.hpp"

namespace hysim {

void require_sticking_contacts(const LureInclusion& inclusion, std::string_view caller) {
  const LureSystem& system = inclusion.system;
  const DiagonalMap& rho = inclusion.map;
  for (int i = 0; i < rho.dimension(); ++i) {
    if (rho.component(i).set_valued_points().empty()) continue;
    const double hg = system.H.row(i).dot(system.G.col(i));
    if (hg > 0.0) continue;
    const std::string why =
        hg == 0.0 ? fmt::format("the multiplier does not act on v_{0} = (H x + D u)_{0} directly: its relative degree is above "
                                "one, so no multiplier holds v_{0} at a set-valued point and the motion there is a sliding "
                                "mode of higher order, not a stick phase",
                                i)
                  : fmt::format("the multiplier speeds v_{0} = (H x + D u)_{0} up instead of opposing it, so no multiplier "
                                "in the set value holds v_{0} at a set-valued point; check the signs of G and H",
                                i);
    throw ModelError(fmt::format(
        "{0}: component {1} of rho ({2}) has (H G)_{1}{1} = {3:.6g}, not > 0: {4}. An event-driven stick/slip model of it "
        "does not exist; simulate the inclusion by time-stepping (MoreauStepper, which needs only the step matrix M = "
        "h H (I - h theta A)^-1 G to have a positive diagonal), or write a hybrid automaton of its own for its sliding "
        "motion",
        caller, i, rho.component(i).describe(), hg, why));
  }
}

}  // namespace hysim
