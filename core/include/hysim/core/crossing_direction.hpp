#pragma once
#include <optional>
#include <string_view>

namespace hysim {

/// Which zero crossings of a guard component fire its transition.
///   rising:  g goes from < 0 to >= 0 (more precisely: leaves the negative side),
///   falling: g goes from > 0 to <= 0,
///   either:  both.
enum class CrossingDirection { rising, falling, either };

/// "rising", "falling" or "either" (the names crossing_direction_from_string parses); "unknown" for a value outside the enumeration.
std::string_view to_string(CrossingDirection direction);
/// Parses "rising", "falling" or "either"; std::nullopt for anything else.
std::optional<CrossingDirection> crossing_direction_from_string(std::string_view text);

/// True if a guard moving with sign `slope` (its time derivative) crosses zero in `direction`.
constexpr bool crosses_in(CrossingDirection direction, double slope) {
  switch (direction) {
    case CrossingDirection::rising: return slope > 0.0;
    case CrossingDirection::falling: return slope < 0.0;
    case CrossingDirection::either: return slope != 0.0;
  }
  return false;
}

}  // namespace hysim
