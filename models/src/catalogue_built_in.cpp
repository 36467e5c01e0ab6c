#include "catalogue_built_in.hpp"

#include <fmt/format.h>

#include <cmath>

#include "hysim/core/errors.hpp"

#include "hysim/models/belt_friction.hpp"
#include "hysim/models/box_billiard.hpp"
#include "hysim/models/forced_friction.hpp"
#include "hysim/models/mechanical_model.hpp"
#include "hysim/models/relay.hpp"
#include "hysim/models/thermostat.hpp"

namespace hysim::models {
namespace {

HybridModelEntry thermostat_entry() {
  return {.name = "thermostat",
          .description = "heater with hysteresis between 18 and 22 degrees (period 4 ln 1.5 s)",
          .parameters = {{"rate", 0.5, "1/s", "a in xdot = a (T_target - x), > 0"},
                         {"heater", 30.0, "degC", "temperature the heater drives towards"},
                         {"ambient", 10.0, "degC", "temperature the room cools towards"},
                         {"switch_off", 22.0, "degC", "the heater switches off when x rises through it"},
                         {"switch_on", 18.0, "degC", "the heater switches on when x falls through it"}},
          .states = {{"T", "degC"}},
          .build = [](const ParameterValues& p) {
            return thermostat({.rate = p["rate"], .heater = p["heater"], .ambient = p["ambient"], .switch_off = p["switch_off"],
                               .switch_on = p["switch_on"]});
          },
          .initial_state = Vector::Constant(1, 18.0),
          .default_t_end = 20.0,
          // Inside the hysteresis band both modes are possible; a run starts heating there, as the
          // examples do. Above switch_off only cooling admits the state, below switch_on only heating.
          .overlap_mode = "heating"};
}

HybridModelEntry box_billiard_entry() {
  return {.name = "box-billiard",
          .description = "point reflected in the unit square, sent into the corners (simultaneous guards)",
          .parameters = {{"width", 1.0, "m", "the box is [0, width] x [0, height]"}, {"height", 1.0, "m", "see width"}},
          .states = {{"px", "m"}, {"py", "m"}, {"vx", "m/s"}, {"vy", "m/s"}},
          .build = [](const ParameterValues& p) { return box_billiard({.width = p["width"], .height = p["height"]}); },
          .initial_state = (Vector(4) << 0.5, 0.5, 1.0, 1.0).finished(),
          .default_t_end = 4.0,
          .allowed_states = "0 <= px <= width, 0 <= py <= height (the point cannot start outside the box, nor on a wall moving out)"};
}

InclusionModelEntry belt_friction_entry() {
  return {.name = "belt-friction",
          .description = "mass on a moving belt (Leine et al. 1998), F(v) = sign(v)/(1 + 3|v|): stick-slip; not monotone (loop-transformed)",
          .parameters = {{"mass", 1.0, "kg", "m, > 0"},
                         {"stiffness", 1.0, "N/m", "spring constant k"},
                         {"belt_velocity", 0.2, "m/s", "v_dr, the belt's speed (the input u)"},
                         {"static_level", 1.0, "N", "F_s: friction F(v) = F_s sign(v) / (1 + delta |v|), > 0"},
                         {"delta", 3.0, "s/m", "how fast friction falls with speed, >= 0"}},
          .states = {{"x", "m"}, {"xdot", "m/s"}},
          .build = [](const ParameterValues& p) {
            return belt_friction_model({.mass = p["mass"], .stiffness = p["stiffness"], .belt_velocity = p["belt_velocity"],
                                        .static_level = p["static_level"], .delta = p["delta"]});
          }};
}

InclusionModelEntry relay_entry() {
  return {.name = "relay",
          .description = "xdot in -sign(x) + 0.5 from x = 1: reaches 0 at t = 2 and sticks",
          .parameters = {{"a", 1.0, "", "relay gain, > 0"}, {"b", 0.5, "", "constant drift, |b| < a"}},
          .states = {{"x", ""}},
          .build = [](const ParameterValues& p) { return relay_model({.a = p["a"], .b = p["b"]}); }};
}

// x'' + k x + c x' + Fc Sign(x') ∋ F0 sin(omega t), unit mass.
InclusionModelEntry forced_friction_entry() {
  return {.name = "forced-friction",
          .description = "unit mass, spring and Coulomb friction forced by F0 sin(omega t): sticks and slips repeatedly at Fc = 0.8",
          .parameters = {{"k", 1.0, "N/m", "spring constant"},
                         {"c", 0.0, "N s/m", "viscous damping"},
                         {"Fc", 0.8, "N", "Coulomb friction level, > 0"},
                         {"F0", 1.0, "N", "forcing amplitude"},
                         {"omega", 2.0, "rad/s", "forcing frequency"}},
          .states = {{"x", "m"}, {"xdot", "m/s"}},
          .build = [](const ParameterValues& p) {
            return forced_friction_model({.k = p["k"], .c = p["c"], .Fc = p["Fc"], .F0 = p["F0"], .omega = p["omega"]});
          }};
}

// The ball as a mechanical system (its automaton, models/bouncing_ball.hpp, is the hybrid engine's
// test fixture): event-driven it completes the accumulation of impacts, Moreau–Jean passes it.
MechanicalModelEntry bouncing_ball_entry() {
  return {.name = "bouncing-ball",
          .description = "ball dropped from 1 m, g = 9.81 m/s^2, restitution 0.8: impacts accumulate at t = 4.0637 s (Zeno), then it rests",
          .parameters = {{"gravity", 9.81, "m/s^2", "gravitational acceleration, > 0"},
                         {"restitution", 0.8, "", "coefficient of restitution e in [0, 1]: v+ = -e v-"}},
          .build = [](const ParameterValues& p) {
            MechanicalModel m = ball_on_floor({.gravity = p["gravity"], .restitution = p["restitution"], .h0 = 1.0});
            m.name = "bouncing-ball";
            m.t_end = 5.0;
            return m;
          },
          .allowed_states = "h >= 0 (the ball cannot start below the floor)"};
}

MechanicalModelEntry impact_oscillator_entry() {
  return {.name = "impact-oscillator",
          .description = "x'' + x = cos(omega t) against a stop at x = sigma, v+ = -r v-: one impact per period at omega = 2.5",
          .parameters = {{"omega", 2.5, "", "forcing frequency (natural frequency 1), > 0, != 1"},
                         {"r", 0.8, "", "restitution at the stop, in [0, 1]"},
                         {"sigma", 0.0, "", "position of the stop"}},
          .build = [](const ParameterValues& p) {
            return impact_oscillator({.omega = p["omega"], .r = p["r"], .sigma = p["sigma"]});
          },
          .allowed_states = "x <= sigma (the mass cannot start beyond the stop)"};
}

MechanicalModelEntry newton_cradle_entry() {
  return {.name = "newton-cradle",
          .description = "N equal balls in a row with small gaps, the first one moving: the impulse passes down the chain",
          .parameters = {{"balls", 5, "", "N, an integer in [2, 64]"},
                         {"mass", 1.0, "kg", "each ball, > 0"},
                         {"gap", 1e-3, "m", "initial clearance between neighbours, >= 0 (0: touching, the simultaneous impact law)"},
                         {"restitution", 1.0, "", "every contact, in [0, 1]"},
                         {"v_first", 1.0, "m/s", "the first ball's velocity"}},
          .build = [](const ParameterValues& p) {
            const double balls = p["balls"];
            if (!(balls >= 2 && balls <= 64 && balls == std::floor(balls)))
              throw ModelError(fmt::format("newton-cradle: balls must be an integer in [2, 64], got {}", balls));
            return newton_cradle({.balls = static_cast<int>(balls), .mass = p["mass"], .gap = p["gap"], .restitution = p["restitution"], .v0 = p["v_first"]});
          },
          .allowed_states = "q_{i+1} >= q_i (the balls cannot start overlapping)"};
}

MechanicalModelEntry beam_stop_entry() {
  return {.name = "beam-stop",
          .description = "the paper's beam with its one-sided spring replaced by a rigid stop at mid-span, 50 N at 35 Hz",
          .parameters = {{"restitution", 0.5, "", "at the stop, in [0, 1]"},
                         {"amplitude", 50.0, "N", "excitation u0 sin(2 pi f t) at mid-span"},
                         {"frequency", 35.0, "Hz", "excitation frequency f, > 0"}},
          .build = [](const ParameterValues& p) {
            return beam_with_stop({.restitution = p["restitution"], .amplitude = p["amplitude"], .frequency = p["frequency"]});
          },
          .allowed_states = "q_mid >= 0 (mid-span cannot start beyond the stop)"};
}

ComplementarityModelEntry diode_bridge_entry() {
  return {.name = "diode-bridge",
          .description = "an LC tank (10 mH, 1 uF) discharging from 10 V through a bridge of four ideal diodes into 1 kOhm",
          .parameters = {{"L", 1e-2, "H", "tank inductance, > 0"},
                         {"C", 1e-6, "F", "tank capacitance, > 0"},
                         {"R", 1e3, "ohm", "load behind the bridge, > 0"}},
          .build = [](const ParameterValues& p) { return diode_bridge({.L = p["L"], .C = p["C"], .R = p["R"]}); }};
}

ComplementarityModelEntry half_wave_rectifier_entry() {
  return {.name = "half-wave-rectifier",
          .description = "a 10 V, 50 Hz source with 10 Ohm charging 100 uF through one ideal diode, 1 kOhm load",
          .parameters = {{"amplitude", 10.0, "V", "source amplitude"},
                         {"frequency", 50.0, "Hz", "source frequency, > 0"},
                         {"Rs", 10.0, "ohm", "source resistance, > 0"},
                         {"R", 1e3, "ohm", "load, > 0"},
                         {"C", 1e-4, "F", "smoothing capacitor, > 0"}},
          .build = [](const ParameterValues& p) {
            return half_wave_rectifier({.amplitude = p["amplitude"], .frequency = p["frequency"], .Rs = p["Rs"], .R = p["R"], .C = p["C"]});
          }};
}

MechanicalModelEntry rolling_disk_entry() {
  return {.name = "rolling-disk",
          .description = "a solid disk (r = 0.1 m) launched sliding at 2 m/s on a floor with mu = 0.3: it rolls from t = 0.2265 s at 4/3 m/s",
          .parameters = {{"radius", 0.1, "m", "> 0"},
                         {"mu", 0.3, "", "Coulomb friction coefficient at the floor, > 0"},
                         {"v_launch", 2.0, "m/s", "the initial forward speed, without spin"}},
          .build = [](const ParameterValues& p) { return rolling_disk({.radius = p["radius"], .mu = p["mu"], .v0 = p["v_launch"]}); },
          .allowed_states = "y >= 0 (the disk cannot start below the floor)"};
}

MechanicalModelEntry pendulum_wall_entry() {
  return {.name = "pendulum-wall",
          .description = "a 1 m pendulum released at -0.8 rad strikes a wall at 0.3 rad (a nonlinear gap) at 2.2526 rad/s, e = 0.7",
          .parameters = {{"length", 1.0, "m", "> 0"},
                         {"wall_angle", 0.3, "rad", "where the wall is, in (-pi/2, pi/2)"},
                         {"restitution", 0.7, "", "at the wall, in [0, 1]"},
                         {"theta_release", -0.8, "rad", "release angle from rest, <= wall_angle"}},
          .build = [](const ParameterValues& p) {
            return pendulum_wall({.length = p["length"], .wall_angle = p["wall_angle"], .restitution = p["restitution"], .theta0 = p["theta_release"]});
          },
          .allowed_states = "theta <= wall_angle (the bob cannot start beyond the wall)"};
}

}  // namespace

std::vector<ComplementarityModelEntry> built_in_complementarity_models() { return {diode_bridge_entry(), half_wave_rectifier_entry()}; }

std::vector<MechanicalModelEntry> built_in_mechanical_models() {
  return {bouncing_ball_entry(), impact_oscillator_entry(), newton_cradle_entry(), beam_stop_entry(), rolling_disk_entry(), pendulum_wall_entry()};
}

std::vector<HybridModelEntry> built_in_hybrid_models() { return {thermostat_entry(), box_billiard_entry()}; }

std::vector<InclusionModelEntry> built_in_inclusion_models() {
  return {belt_friction_entry(), relay_entry(), forced_friction_entry()};
}

}  // namespace hysim::models
