#include "hysim/models/box_billiard.hpp"

#include <fmt/format.h>

#include "hysim/core/errors.hpp"

namespace hysim::models {

HybridAutomaton box_billiard(const BoxBilliardParameters& p) {
  if (!(p.width > 0.0 && p.height > 0.0))
    throw ModelError(fmt::format("box_billiard: width and height must be > 0, got {} x {}", p.width, p.height));
  HybridAutomaton::Builder b(/*state_dim=*/4);
  b.add_mode({.name = "free",
              .flow = [](double, ConstVectorRef x, ConstVectorRef, VectorRef dx) {
                dx[0] = x[2];
                dx[1] = x[3];
                dx[2] = 0.0;
                dx[3] = 0.0;
              },
              // Inside the box: what lets make_context(x0) refuse a point outside it.
              .invariant = [p](double, ConstVectorRef x, ConstVectorRef, VectorRef c) {
                c[0] = x[0];
                c[1] = p.width - x[0];
                c[2] = x[1];
                c[3] = p.height - x[1];
              },
              .invariant_dim = 4});
  auto reflect = [](int velocity) {
    return [velocity](double, ConstVectorRef xm, ConstVectorRef, VectorRef xp) {
      xp = xm;
      xp[velocity] = -xm[velocity];
    };
  };
  b.add_transition({.name = "right", .from = "free", .to = "free",
                    .guard = [p](double, ConstVectorRef x, ConstVectorRef, VectorRef g) { g[0] = x[0] - p.width; },
                    .direction = CrossingDirection::rising, .reset = reflect(2), .priority = 1});
  b.add_transition({.name = "top", .from = "free", .to = "free",
                    .guard = [p](double, ConstVectorRef x, ConstVectorRef, VectorRef g) { g[0] = x[1] - p.height; },
                    .direction = CrossingDirection::rising, .reset = reflect(3)});
  b.add_transition({.name = "left", .from = "free", .to = "free",
                    .guard = [](double, ConstVectorRef x, ConstVectorRef, VectorRef g) { g[0] = x[0]; },
                    .direction = CrossingDirection::falling, .reset = reflect(2), .priority = 1});
  b.add_transition({.name = "bottom", .from = "free", .to = "free",
                    .guard = [](double, ConstVectorRef x, ConstVectorRef, VectorRef g) { g[0] = x[1]; },
                    .direction = CrossingDirection::falling, .reset = reflect(3)});
  return b.build();
}

}  // namespace hysim::models
