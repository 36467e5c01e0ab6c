#include "hysim/core/lure_inclusion.hpp"

#include <fmt/format.h>

#include "hysim/core/errors.hpp"

namespace hysim {

void LureInclusion::validate() const {
  system.validate();
  const int l = system.multiplier_dim();
  if (map.dimension() == 0)
    throw ModelError(fmt::format("LureInclusion: the map is empty; the system's G has {} columns, so rho needs {} "
                                 "component{}",
                                 l, l, l == 1 ? "" : "s"));
  if (map.dimension() != l)
    throw ModelError(fmt::format("LureInclusion: the map has {} components but the system's G has {} columns (l = {})",
                                 map.dimension(), l, l));
}

}  // namespace hysim
