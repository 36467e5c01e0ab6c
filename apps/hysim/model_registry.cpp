#include "model_registry.hpp"

#include <fmt/format.h>

#include "hysim/core/errors.hpp"
#include "hysim/models/bouncing_ball.hpp"
#include "hysim/models/box_billiard.hpp"
#include "hysim/models/thermostat.hpp"

namespace hysim::cli {
namespace {

HybridModelEntry bouncing_ball_entry() {
  HybridModelEntry e;
  e.name = "bouncing-ball";
  e.description = "ball dropped from 1 m, g = 9.81 m/s^2, restitution 0.8 (Zeno at t = 4.0637 s)";
  e.parameters = {{"gravity", 9.81, "m/s^2", "gravitational acceleration, > 0"},
                  {"restitution", 0.8, "", "coefficient of restitution e in [0, 1]: v+ = -e v-"}};
  e.states = {{"h", "m"}, {"v", "m/s"}};
  e.build = [](const ParameterValues& p) {
    return models::bouncing_ball({.gravity = p["gravity"], .restitution = p["restitution"]});
  };
  e.initial_mode = [](const ParameterValues&, const Vector& x0) -> std::string {
    if (x0[0] < 0.0) throw ArgumentError(fmt::format("--x0: bouncing-ball: the height h = {} is below the floor (h >= 0)", x0[0]));
    return "flight";
  };
  e.initial_state = (Vector(2) << 1.0, 0.0).finished();
  e.default_t_end = 5.0;
  return e;
}

HybridModelEntry thermostat_entry() {
  HybridModelEntry e;
  e.name = "thermostat";
  e.description = "heater with hysteresis between 18 and 22 degrees (period 4 ln 1.5 s)";
  e.parameters = {{"rate", 0.5, "1/s", "a in xdot = a (T_target - x), > 0"},
                  {"heater", 30.0, "degC", "temperature the heater drives towards"},
                  {"ambient", 10.0, "degC", "temperature the room cools towards"},
                  {"switch_off", 22.0, "degC", "the heater switches off when x rises through it"},
                  {"switch_on", 18.0, "degC", "the heater switches on when x falls through it"}};
  e.states = {{"T", "degC"}};
  e.build = [](const ParameterValues& p) {
    return models::thermostat({.rate = p["rate"], .heater = p["heater"], .ambient = p["ambient"], .switch_off = p["switch_off"],
                               .switch_on = p["switch_on"]});
  };
  // Inside the hysteresis band both modes are possible; a run starts heating there, as the
  // examples do. Above switch_off the heater is off.
  e.initial_mode = [](const ParameterValues& p, const Vector& x0) -> std::string {
    return x0[0] > p["switch_off"] ? "cooling" : "heating";
  };
  e.initial_state = Vector::Constant(1, 18.0);
  e.default_t_end = 20.0;
  return e;
}

HybridModelEntry box_billiard_entry() {
  HybridModelEntry e;
  e.name = "box-billiard";
  e.description = "point reflected in the unit square, sent into the corners (simultaneous guards)";
  e.parameters = {{"width", 1.0, "m", "the box is [0, width] x [0, height]"}, {"height", 1.0, "m", "see width"}};
  e.states = {{"px", "m"}, {"py", "m"}, {"vx", "m/s"}, {"vy", "m/s"}};
  e.build = [](const ParameterValues& p) { return models::box_billiard({.width = p["width"], .height = p["height"]}); };
  e.initial_mode = [](const ParameterValues& p, const Vector& x0) -> std::string {
    if (!(x0[0] >= 0.0 && x0[0] <= p["width"] && x0[1] >= 0.0 && x0[1] <= p["height"]))
      throw ArgumentError(fmt::format("--x0: box-billiard: the point ({}, {}) is outside the box [0, {}] x [0, {}]", x0[0], x0[1],
                                      p["width"], p["height"]));
    return "free";
  };
  e.initial_state = (Vector(4) << 0.5, 0.5, 1.0, 1.0).finished();
  e.default_t_end = 4.0;
  return e;
}

}  // namespace

const std::vector<HybridModelEntry>& hybrid_models() {
  static const std::vector<HybridModelEntry> models = {bouncing_ball_entry(), thermostat_entry(), box_billiard_entry()};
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
