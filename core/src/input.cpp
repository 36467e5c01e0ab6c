#include "hysim/core/input.hpp"

#include <fmt/format.h>

#include <cmath>

#include "hysim/core/errors.hpp"

namespace hysim {

bool is_constant_input(const InputSignal& u) { return !u || u.target<ConstantInput>() != nullptr; }

void check_input_time_scale(double time_scale, std::string_view caller) {
  if (time_scale == 0.0 || (time_scale > 0.0 && std::isfinite(time_scale))) return;
  if (std::isinf(time_scale) && time_scale > 0.0)
    throw ArgumentError(fmt::format(
        "{}: input_time_scale = inf: a constant input is recognised from its signal (constant_input(u), or no signal "
        "for u = 0), not declared by an infinite time scale; pass 0 (not declared) or the time over which u changes",
        caller));
  throw ArgumentError(fmt::format(
      "{}: input_time_scale = {} must be 0 (not declared) or positive and finite (the time over which u changes)", caller,
      time_scale));
}

}  // namespace hysim
