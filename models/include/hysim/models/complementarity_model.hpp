#pragma once
// A linear complementarity system ready to simulate: the LinearComplementaritySystem, its input
// u(t) (with the input contract's time scale), an initial state, a default horizon and the
// state's names; and the catalogue's circuits, written against core as a user writes their own.
//
//   ComplementarityModel bridge = diode_bridge();
//   ComplementarityState s = make_complementarity_state(bridge.system, bridge.x0);
//   simulate_complementarity(bridge.system, s, options, arc);
#include <string>
#include <vector>

#include "hysim/core/complementarity/linear_complementarity_system.hpp"
#include "hysim/core/input.hpp"
#include "hysim/models/catalogue_parameters.hpp"

namespace hysim::models {

/// A linear complementarity system with its input, initial state, horizon, default step and state names, ready to simulate.
struct ComplementarityModel {
  std::string name;                   ///< short identifier such as "diode-bridge"
  LinearComplementaritySystem system;  ///< the dynamics and complementarity pairs (one per ideal diode in the circuits)
  InputSignal input = {};         ///< u(t), writes system.input_dim() entries; empty: u = 0
  double input_time_scale = 0.0;  ///< input.hpp; 0: not declared
  Vector x0;                      ///< initial state, system.state_dim() entries
  double t_end = 1.0;             ///< a horizon that shows the model's behaviour
  double h = 1e-3;                ///< a step size that resolves the model's fastest time scale
  /// The state entry by entry, with units (system.state_dim() entries): the names --x0 and the CSV use.
  std::vector<StateVariable> states = {};
};

/// Parameters of diode_bridge().
struct DiodeBridgeParameters {
  double L = 1e-2;  ///< H, the tank's inductance, > 0
  double C = 1e-6;  ///< F, the tank's capacitance, > 0
  double R = 1e3;   ///< ohm, the load behind the bridge, > 0
  double v0 = 10.0; ///< V, the initial capacitor voltage
  double i0 = 0.0;  ///< A, the initial inductor current
};
/// An LC tank discharging through a full-wave bridge of four ideal diodes into a resistor R.
/// State x = (v, i_L): the tank's voltage and the inductor's current. Per diode one pair:
/// lambda = (r1, i2, i3, r4) with r1, r4 the reverse voltages of D1, D4 (on when zero) and i2,
/// i3 the currents of D2, D3 (on when positive); w the complementary quantities (i1, D2's and D3's
/// reverse voltages, i4). D is non-diagonal (monotone, singular). For v > 0 D1 and D4 conduct, for
/// v < 0 D2 and D3: the tank always sees R, so v follows the parallel RLC (the tests' check).
ComplementarityModel diode_bridge(const DiodeBridgeParameters& parameters = {});

/// Parameters of half_wave_rectifier().
struct HalfWaveRectifierParameters {
  double amplitude = 10.0;  ///< V, the source V sin(2 pi f t)
  double frequency = 50.0;  ///< Hz, > 0
  double Rs = 10.0;         ///< ohm, the source's series resistance, > 0
  double R = 1e3;           ///< ohm, the load, > 0
  double C = 1e-4;          ///< F, the smoothing capacitor, > 0
  double v0 = 0.0;          ///< V, the initial output voltage
};
/// A sine source with series resistance Rs charging a smoothing capacitor C through one ideal
/// diode; the load R discharges it. State x = v (the output voltage); one pair: lambda the diode's
/// current, w = v - u + Rs lambda its reverse voltage (a scalar feedthrough D = Rs, and the input
/// in w). The diode conducts near each crest; the ripple and the conduction angle follow.
ComplementarityModel half_wave_rectifier(const HalfWaveRectifierParameters& parameters = {});

}  // namespace hysim::models
