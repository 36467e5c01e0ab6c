#include "hysim/models/bouncing_ball.hpp"

#include <fmt/format.h>

#include <cmath>

#include "hysim/core/errors.hpp"

namespace hysim::models {

HybridAutomaton bouncing_ball(const BouncingBallParameters& p) {
  if (!(p.gravity > 0.0)) throw ModelError(fmt::format("bouncing_ball: gravity must be > 0, got {}", p.gravity));
  if (!(p.restitution >= 0.0 && p.restitution <= 1.0))
    throw ModelError(fmt::format("bouncing_ball: restitution must be in [0, 1], got {}", p.restitution));
  const double g = p.gravity;
  const double e = p.restitution;
  const bool to_zero = p.reset_height_to_zero;

  HybridAutomaton::Builder b(/*state_dim=*/2);
  b.add_mode({.name = "flight",
              .flow = [g](double, ConstVectorRef x, ConstVectorRef, VectorRef dx) {
                dx[0] = x[1];
                dx[1] = -g;
              },
              .jacobian = [](double, ConstVectorRef, ConstVectorRef, MatrixRef J) {
                J << 0.0, 1.0, 0.0, 0.0;
              },
              // Above the floor: what lets make_context(x0) refuse a ball below it.
              .invariant = [](double, ConstVectorRef x, ConstVectorRef, VectorRef c) { c[0] = x[0]; },
              .invariant_dim = 1});
  b.add_transition({.name = "impact",
                    .from = "flight",
                    .to = "flight",
                    .guard = [](double, ConstVectorRef x, ConstVectorRef, VectorRef gv) { gv[0] = x[0]; },
                    .direction = CrossingDirection::falling,
                    .reset = [e, to_zero](double, ConstVectorRef xm, ConstVectorRef, VectorRef xp) {
                      xp[0] = to_zero ? 0.0 : xm[0];
                      xp[1] = -e * xm[1];
                    }});
  return b.build();
}

double bouncing_ball_impact_time(const BouncingBallParameters& p, double h0, int k) {
  const double t1 = std::sqrt(2.0 * h0 / p.gravity);
  // After impact i the ball leaves with e^i v1 and flies 2 e^i v1 / g = 2 e^i t1.
  double t = t1;
  for (int i = 1; i < k; ++i) t += 2.0 * std::pow(p.restitution, i) * t1;
  return t;
}

double bouncing_ball_zeno_time(const BouncingBallParameters& p, double h0) {
  const double t1 = std::sqrt(2.0 * h0 / p.gravity);
  return t1 * (1.0 + 2.0 * p.restitution / (1.0 - p.restitution));
}

}  // namespace hysim::models
