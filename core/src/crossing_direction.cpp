#include "hysim/core/crossing_direction.hpp"

namespace hysim {

std::string_view to_string(CrossingDirection direction) {
  switch (direction) {
    case CrossingDirection::rising: return "rising";
    case CrossingDirection::falling: return "falling";
    case CrossingDirection::either: return "either";
  }
  return "unknown";
}

std::optional<CrossingDirection> crossing_direction_from_string(std::string_view text) {
  if (text == "rising") return CrossingDirection::rising;
  if (text == "falling") return CrossingDirection::falling;
  if (text == "either") return CrossingDirection::either;
  return std::nullopt;
}

}  // namespace hysim
