#pragma once
// Mass on a moving belt (Leine, van Campen, de Kraker & van den Steen 1998, the source of the
// switch model used by Doris et al. 2008, ref. [30]):
//
//   m xddot + k x = -F(xdot - v_dr),   F(v) = F_s sign(v) / (1 + delta |v|) (v != 0),  F(0) = [-F_s, F_s].
//
// State (x, xdot); the relative velocity v = xdot - v_dr = H x + D u with u = v_dr. The friction
// law falls with speed (slope -F_s delta / (1 + delta|v|)^2, steepest, -F_s delta, as v -> 0), so
// it is NOT monotone: a Moreau run needs loop_transform() first. From x = xdot = 0 the mass sticks
// to the belt, is pulled until the spring force exceeds F_s, slips back, and so on (stick-slip).
//
//   InclusionModel belt = hysim::models::belt_friction_model();  // m = k = 1, v_dr = 0.2, F_s = 1, delta = 3
//   DecreasingCoulombFriction law(1.0, 3.0);
//   law.branch_slope(1e-9);                             // about -3
#include <array>

#include "hysim/core/set_valued/scalar_set_valued_map.hpp"
#include "hysim/models/inclusion_model.hpp"

namespace hysim::models {

/// F(v) = F_s sign(v) / (1 + delta |v|), F(0) = [-F_s, F_s]. A user-defined map: only value(),
/// set_valued_points() and branch_slope() are written here; the resolvent is the generic one.
class DecreasingCoulombFriction final : public ScalarSetValuedMap {
 public:
  /// Throws ModelError if static_level <= 0, delta < 0 or either is not finite.
  DecreasingCoulombFriction(double static_level, double delta);
  std::string describe() const override;
  Interval value(double v) const override;
  std::span<const double> set_valued_points() const override { return points_; }
  double branch_slope(double v) const override;

 private:
  double static_level_, delta_;
  std::array<double, 1> points_{0.0};
};

/// Parameters of belt_friction_model(): the mass, spring, belt speed, friction law and initial state.
struct BeltFrictionParameters {
  double mass = 1.0;           ///< m [kg], > 0
  double stiffness = 1.0;      ///< spring constant k [N/m]
  double belt_velocity = 0.2;  ///< v_dr
  double static_level = 1.0;   ///< F_s
  double delta = 3.0;          ///< how fast friction falls with speed [s/m], >= 0
  double x0 = 0.0;             ///< initial position x(0) [m]
  double xdot0 = 0.0;          ///< initial velocity xdot(0) [m/s]
};

/// The model with the constant input u = belt_velocity and t_end = 20. Throws ModelError for a non-finite parameter,
/// mass <= 0, static_level <= 0 or delta < 0.
InclusionModel belt_friction_model(const BeltFrictionParameters& parameters = {});

}  // namespace hysim::models
