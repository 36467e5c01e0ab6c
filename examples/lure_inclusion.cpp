// Example (b): a Lur'e inclusion with a set-valued law of your own, run by Moreau time-stepping.
//
// A block (mass m) slides on a surface whose friction is Coulomb friction plus a viscous drag that
// saturates:
//
//   rho(v) = Fc Sign(v) + clamp(c v, -Fv, Fv),   Sign(0) = [-1, 1],
//
// and is pushed by a force F(t) that is 0 until t_r and then ramps up at r N/s. As a Lur'e
// inclusion, x = (p, v):
//
//   xdot in A x + B F(t) - G rho(H x),   A = [0 1; 0 0],  B = G = [0; 1/m],  H = [0 1].
//
// The law is written by deriving from ScalarSetValuedMap (value, set_valued_points, branch_slope);
// its resolvent, phases ("slip-", "stick", "slip+") and graph come with the base class.
//
// Checks, against the closed form:
//  - the block, launched at v0 > Fv/c, decelerates at (Fc + Fv)/m until v = Fv/c, then as
//    m v' = -(Fc + c v), and stops at  t_stop = m (v0 - Fv/c)/(Fc + Fv) + (m/c) ln((Fc + Fv)/Fc);
//  - stuck, it breaks away when the push exceeds the static friction: t_break = t_r + Fc / r;
//  - the position at which it stops (p stays there while stuck).
// Backward Euler (theta = 1) is first order, so each is expected within a few steps h.
#include <algorithm>
#include <array>
#include <cmath>
#include <fmt/format.h>
#include <span>
#include <string>

#include "hysim/core/arc_analysis.hpp"
#include "hysim/core/lure_inclusion.hpp"
#include "hysim/core/set_valued/diagonal_map.hpp"
#include "hysim/core/set_valued/monotonicity.hpp"
#include "hysim/core/set_valued/scalar_set_valued_map.hpp"
#include "hysim/solvers/moreau.hpp"

using namespace hysim;

// rho(v) = Fc Sign(v) + clamp(c v, -Fv, Fv): set-valued at v = 0 only.
class SaturatedViscousCoulomb final : public ScalarSetValuedMap {
 public:
  SaturatedViscousCoulomb(double coulomb, double viscous, double viscous_limit)
      : fc_(coulomb), c_(viscous), fv_(viscous_limit) {}

  std::string describe() const override {
    return fmt::format("{} Sign(v) + clamp({} v, -{}, {})", fc_, c_, fv_, fv_);
  }
  Interval value(double v) const override {
    if (v == 0.0) return {-fc_, fc_};
    const double drag = std::clamp(c_ * v, -fv_, fv_);
    return Interval::point((v > 0.0 ? fc_ : -fc_) + drag);
  }
  std::span<const double> set_valued_points() const override { return points_; }
  double branch_slope(double v) const override { return std::abs(c_ * v) < fv_ ? c_ : 0.0; }

 private:
  double fc_, c_, fv_;
  std::array<double, 1> points_{0.0};
};

int main() {
  const double m = 1.0, fc = 2.0, c = 4.0, fv = 1.0;  // kg, N, N s/m, N
  const double v0 = 1.5;                             // m/s
  const double t_ramp = 1.0, ramp = 1.0;             // push: 0 until t_r, then r (t - t_r) N

  const SaturatedViscousCoulomb friction(fc, c, fv);
  const LureInclusion block{.system = {.A = (Matrix(2, 2) << 0, 1, 0, 0).finished(),
                                       .B = (Matrix(2, 1) << 0, 1 / m).finished(),
                                       .C = {},  // no output
                                       .G = (Matrix(2, 1) << 0, 1 / m).finished(),
                                       .H = (Matrix(1, 2) << 0, 1).finished()},
                            .map = friction};

  // The Moreau scheme needs a maximal monotone law; MoreauStepper checks it too, this says why.
  const MonotonicityReport monotone = check_monotonicity(friction);
  fmt::print("law: {}\nmonotone: {} (most negative slope {} at v = {})\n", friction.describe(), monotone.monotone,
             monotone.most_negative_slope, monotone.at);

  const InputSignal push = [=](double t, VectorRef u) { u[0] = t > t_ramp ? ramp * (t - t_ramp) : 0.0; };
  MoreauOptions options;
  options.h = 1e-3;
  options.t_end = 4.0;
  MoreauState state = make_moreau_state(block, (Vector(2) << 0.0, v0).finished(), 0.0, push);
  HybridArc arc;
  const MoreauSummary summary = simulate_moreau(block, state, options, arc);
  fmt::print("{}\n\nphase changes:\n", summary.brief_report());
  for (std::size_t e = 0; e < arc.events().size(); ++e)
    fmt::print("  t = {:.4f} s  {:<13} p = {:.5f} m  v = {:.5f} m/s\n", arc.event_time(e), arc.event_label(e),
               arc.state_before(e)[0], arc.state_before(e)[1]);
  fmt::print("stick phases:\n");
  const auto sticks = stick_intervals(arc, friction);
  for (const StickInterval& s : sticks)
    fmt::print("  [{:.4f}, {:.4f}] s{}\n", s.entry, s.exit, s.closed ? "" : " (still stuck at the end)");

  // The closed form.
  const double t1 = m * (v0 - fv / c) / (fc + fv);     // saturated drag: v falls linearly to Fv / c
  const double t2 = (m / c) * std::log((fc + fv) / fc);  // linear drag: Fc + c v decays exponentially
  const double t_stop = t1 + t2;
  const double p_stop = v0 * t1 - 0.5 * (fc + fv) / m * t1 * t1 +
                        ((fc + fv) * (1.0 - std::exp(-c * t2 / m)) * m / c - fc * t2) / c;
  const double t_break = t_ramp + fc / ramp;

  bool pass = summary.ok() && monotone.monotone && sticks.size() == 1 && sticks[0].closed;
  const double h = options.h;
  if (pass) {
    // The stuck position, read at the middle of the stick phase.
    const double p_stuck = arc.state(arc.sample_at(0.5 * (sticks[0].entry + sticks[0].exit)))[0];
    const double stop_error = std::abs(sticks[0].entry - t_stop), break_error = std::abs(sticks[0].exit - t_break);
    const double p_error = std::abs(p_stuck - p_stop);
    fmt::print("\n{:<16} {:>10} {:>10} {:>9}\n", "", "Moreau", "analytic", "|error|");
    fmt::print("{:<16} {:10.5f} {:10.5f} {:9.2e}  s\n", "stops at", sticks[0].entry, t_stop, stop_error);
    fmt::print("{:<16} {:10.5f} {:10.5f} {:9.2e}  m\n", "stuck at", p_stuck, p_stop, p_error);
    fmt::print("{:<16} {:10.5f} {:10.5f} {:9.2e}  s\n", "breaks away at", sticks[0].exit, t_break, break_error);
    // First order: times within a few steps, the position within a few v0 h.
    pass = stop_error <= 3 * h && break_error <= 3 * h && p_error <= 3 * v0 * h;
  }
  if (!pass) {
    fmt::print("lure_inclusion: FAIL\n");
    return 1;
  }
  fmt::print("lure_inclusion: PASS stop, stuck position and breakaway match the closed form to O(h), h = {}\n", h);
  return 0;
}
