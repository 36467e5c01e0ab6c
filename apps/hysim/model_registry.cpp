#include "model_registry.hpp"

#include "hysim/models/bouncing_ball.hpp"
#include "hysim/models/box_billiard.hpp"
#include "hysim/models/thermostat.hpp"

namespace hysim::cli {

const std::vector<HybridModelEntry>& hybrid_models() {
  static const std::vector<HybridModelEntry> models = {
      {"bouncing-ball", "ball dropped from 1 m, g = 9.81 m/s^2, restitution 0.8 (Zeno at t = 4.0637 s)",
       [] { return models::bouncing_ball({}); }, "flight", (Vector(2) << 1.0, 0.0).finished(), 5.0},
      {"thermostat", "heater with hysteresis between 18 and 22 degrees (period 4 ln 1.5 s)",
       [] { return models::thermostat({}); }, "heating", Vector::Constant(1, 18.0), 20.0},
      {"box-billiard", "point reflected in the unit square, sent into the corners (simultaneous guards)",
       [] { return models::box_billiard({}); }, "free", (Vector(4) << 0.5, 0.5, 1.0, 1.0).finished(), 4.0},
  };
  return models;
}

const HybridModelEntry* find_hybrid_model(const std::string& name) {
  for (const auto& m : hybrid_models())
    if (m.name == name) return &m;
  return nullptr;
}

std::string hybrid_model_names() {
  std::string names;
  for (const auto& m : hybrid_models()) names += (names.empty() ? "" : ", ") + m.name;
  return names;
}

}  // namespace hysim::cli
