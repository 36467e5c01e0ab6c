#include "hysim/core/set_valued/piecewise_linear_maps.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "hysim/core/errors.hpp"

namespace hysim {
namespace {

void require_resolvent_arguments(const ScalarSetValuedMap& map, double gamma, double w) {
  if (!(gamma > 0.0) || !std::isfinite(gamma))
    throw ArgumentError(fmt::format("resolvent of {}: gamma must be finite and > 0, got {}", map.describe(), gamma));
  if (!std::isfinite(w)) throw ArgumentError(fmt::format("resolvent of {}: argument w = {} is not finite", map.describe(), w));
}

void require_finite(double value, const char* map, const char* name) {
  if (!std::isfinite(value)) throw ModelError(fmt::format("{}: {} = {} is not finite", map, name, value));
}

// A closed-form resolvent's point with the map's value there (the maps are final: no virtual call).
template <class Map>
ResolventPoint closed_form_point(const Map& map, double v) {
  return {v, map.value(v)};
}

}  // namespace

// ---- SignMap -------------------------------------------------------------------------------

SignMap::SignMap(double lower, double upper) : lower_(lower), upper_(upper) {
  require_finite(lower, "SignMap", "lower");
  require_finite(upper, "SignMap", "upper");
  if (!(lower < upper))
    throw ModelError(fmt::format("SignMap: need lower < upper for the set value [lower, upper] at 0, got [{}, {}]", lower, upper));
}

std::string SignMap::describe() const { return fmt::format("relay rho(v) = {} (v > 0), {} (v < 0), rho(0) = [{}, {}]", upper_, lower_, lower_, upper_); }

Interval SignMap::value(double v) const {
  if (v > 0.0) return Interval::point(upper_);
  if (v < 0.0) return Interval::point(lower_);
  return {lower_, upper_};
}

ResolventPoint SignMap::resolvent_point(double gamma, double w) const {
  require_resolvent_arguments(*this, gamma, w);
  if (w > gamma * upper_) return closed_form_point(*this, w - gamma * upper_);
  if (w < gamma * lower_) return closed_form_point(*this, w - gamma * lower_);
  return closed_form_point(*this, 0.0);  // inside the vertical segment: stuck exactly at 0
}

// ---- Saturation ----------------------------------------------------------------------------

Saturation::Saturation(double gain, double limit) : gain_(gain), limit_(limit) {
  require_finite(gain, "Saturation", "gain");
  require_finite(limit, "Saturation", "limit");
  if (!(gain > 0.0)) throw ModelError(fmt::format("Saturation: gain must be > 0, got {}", gain));
  if (!(limit > 0.0)) throw ModelError(fmt::format("Saturation: limit must be > 0, got {}", limit));
}

std::string Saturation::describe() const { return fmt::format("saturation clamp({} v, -{}, {})", gain_, limit_, limit_); }

Interval Saturation::value(double v) const { return Interval::point(std::clamp(gain_ * v, -limit_, limit_)); }

double Saturation::branch_slope(double v) const { return std::abs(gain_ * v) < limit_ ? gain_ : 0.0; }

ResolventPoint Saturation::resolvent_point(double gamma, double w) const {
  require_resolvent_arguments(*this, gamma, w);
  const double knee = limit_ / gain_;  // |v| where the map saturates; v + gamma rho(v) is (1 + gamma gain) knee there
  if (std::abs(w) <= (1.0 + gamma * gain_) * knee) return closed_form_point(*this, w / (1.0 + gamma * gain_));
  return closed_form_point(*this, w > 0.0 ? w - gamma * limit_ : w + gamma * limit_);
}

// ---- DeadZone ------------------------------------------------------------------------------

DeadZone::DeadZone(double half_width, double slope) : half_width_(half_width), slope_(slope) {
  require_finite(half_width, "DeadZone", "half_width");
  require_finite(slope, "DeadZone", "slope");
  if (!(half_width >= 0.0)) throw ModelError(fmt::format("DeadZone: half_width must be >= 0, got {}", half_width));
  if (!(slope > 0.0)) throw ModelError(fmt::format("DeadZone: slope must be > 0, got {}", slope));
}

std::string DeadZone::describe() const { return fmt::format("dead zone of half width {} and slope {}", half_width_, slope_); }

Interval DeadZone::value(double v) const {
  if (v > half_width_) return Interval::point(slope_ * (v - half_width_));
  if (v < -half_width_) return Interval::point(slope_ * (v + half_width_));
  return Interval::point(0.0);
}

double DeadZone::branch_slope(double v) const { return std::abs(v) > half_width_ ? slope_ : 0.0; }

ResolventPoint DeadZone::resolvent_point(double gamma, double w) const {
  require_resolvent_arguments(*this, gamma, w);
  if (w > half_width_) return closed_form_point(*this, (w + gamma * slope_ * half_width_) / (1.0 + gamma * slope_));
  if (w < -half_width_) return closed_form_point(*this, (w - gamma * slope_ * half_width_) / (1.0 + gamma * slope_));
  return closed_form_point(*this, w);
}

// ---- IntervalNormalCone --------------------------------------------------------------------

IntervalNormalCone::IntervalNormalCone(double lower, double upper) : lower_(lower), upper_(upper) {
  if (std::isnan(lower) || std::isnan(upper))
    throw ModelError(fmt::format("IntervalNormalCone: bounds must not be NaN, got [{}, {}]", lower, upper));
  if (!(lower < upper)) throw ModelError(fmt::format("IntervalNormalCone: need lower < upper, got [{}, {}]", lower, upper));
  if (std::isinf(lower) && std::isinf(upper))
    throw ModelError("IntervalNormalCone: the normal cone of the whole line is {0}; give at least one finite bound");
  if (std::isfinite(lower)) points_[point_count_++] = lower;
  if (std::isfinite(upper)) points_[point_count_++] = upper;
}

std::string IntervalNormalCone::describe() const { return fmt::format("normal cone of [{}, {}]", lower_, upper_); }

Interval IntervalNormalCone::value(double v) const {
  if (v < lower_ || v > upper_) return Interval::empty();
  if (v == lower_) return {-kInfinity, 0.0};
  if (v == upper_) return {0.0, kInfinity};
  return Interval::point(0.0);
}

ResolventPoint IntervalNormalCone::resolvent_point(double gamma, double w) const {
  require_resolvent_arguments(*this, gamma, w);
  return closed_form_point(*this, std::clamp(w, lower_, upper_));  // the projection onto [lower, upper], for every gamma
}

std::string IntervalNormalCone::region_name(int region) const {
  // Regions below the first finite bound and above the last are outside the domain.
  const bool has_lower = std::isfinite(lower_);
  const bool has_upper = std::isfinite(upper_);
  if (has_lower && has_upper) {
    static const char* names[] = {"below", "lower_contact", "free", "upper_contact", "above"};
    return region >= 0 && region < 5 ? names[region] : fmt::format("region{}", region);
  }
  static const char* lower_only[] = {"below", "contact", "free"};
  static const char* upper_only[] = {"free", "contact", "above"};
  if (region < 0 || region > 2) return fmt::format("region{}", region);
  return has_lower ? lower_only[region] : upper_only[region];
}

}  // namespace hysim
