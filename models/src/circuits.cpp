// The catalogue's circuits (complementarity_model.hpp), each a LinearComplementaritySystem built
// the way a user builds their own: one complementarity pair per ideal diode.
#include <fmt/format.h>

#include <cmath>

#include "hysim/core/errors.hpp"
#include "hysim/models/complementarity_model.hpp"

namespace hysim::models {

namespace {

void require_positive(const char* model, const char* name, double value) {
  if (!(value > 0.0) || !std::isfinite(value)) throw ModelError(fmt::format("{}: {} must be finite and > 0, got {}", model, name, value));
}

}  // namespace

ComplementarityModel diode_bridge(const DiodeBridgeParameters& p) {
  require_positive("diode_bridge", "L", p.L);
  require_positive("diode_bridge", "C", p.C);
  require_positive("diode_bridge", "R", p.R);
  if (!std::isfinite(p.v0) || !std::isfinite(p.i0)) throw ModelError("diode_bridge: v0 and i0 must be finite");
  // Node b of the tank is ground, v its voltage; the bridge's output nodes are p (D1: tank -> p,
  // D2: ground -> p) and n (D3: n -> tank, D4: n -> ground), R from p to n. With v_p = v + r1 and
  // v_n = -r4 the load current is (v + r1 + r4) / R, and the bridge draws
  // i_in = i1 - i3 = (v + r1 + r4) / R - i2 - i3 from the tank: C v' = -i_L - i_in, L i_L' = v.
  const double g = 1.0 / p.R;
  ComplementarityModel m;
  m.name = "diode-bridge";
  LinearComplementaritySystem& s = m.system;
  s.A.resize(2, 2);
  s.A << -g / p.C, -1.0 / p.C, 1.0 / p.L, 0.0;
  s.B.resize(2, 4);
  s.B << -g / p.C, 1.0 / p.C, 1.0 / p.C, -g / p.C, 0.0, 0.0, 0.0, 0.0;
  // w = (i1, v_p, v - v_n, i4): D1's current, D2's and D3's reverse voltages, D4's current.
  s.C.resize(4, 2);
  s.C << g, 0.0, 1.0, 0.0, 1.0, 0.0, g, 0.0;
  s.D.resize(4, 4);
  s.D << g, -1.0, 0.0, g,  //
      1.0, 0.0, 0.0, 0.0,  //
      0.0, 0.0, 0.0, 1.0,  //
      g, 0.0, -1.0, g;
  s.pairs = {{"D1", false}, {"D2", true}, {"D3", true}, {"D4", false}};
  s.validate();
  m.x0 = (Vector(2) << p.v0, p.i0).finished();
  const double period = 2.0 * M_PI * std::sqrt(p.L * p.C);
  m.t_end = 8.0 * period;
  m.h = period / 1000.0;
  m.states = {{"v", "V"}, {"i_L", "A"}};
  return m;
}

ComplementarityModel half_wave_rectifier(const HalfWaveRectifierParameters& p) {
  if (!std::isfinite(p.amplitude)) throw ModelError("half_wave_rectifier: amplitude must be finite");
  require_positive("half_wave_rectifier", "frequency", p.frequency);
  require_positive("half_wave_rectifier", "Rs", p.Rs);
  require_positive("half_wave_rectifier", "R", p.R);
  require_positive("half_wave_rectifier", "C", p.C);
  if (!std::isfinite(p.v0)) throw ModelError("half_wave_rectifier: v0 must be finite");
  ComplementarityModel m;
  m.name = "half-wave-rectifier";
  LinearComplementaritySystem& s = m.system;
  s.A = Matrix::Constant(1, 1, -1.0 / (p.R * p.C));
  s.B = Matrix::Constant(1, 1, 1.0 / p.C);
  s.C = Matrix::Constant(1, 1, 1.0);
  s.D = Matrix::Constant(1, 1, p.Rs);
  s.F = Matrix::Constant(1, 1, -1.0);
  s.pairs = {{"D", true}};
  s.validate();
  const double omega = 2.0 * M_PI * p.frequency, amplitude = p.amplitude;
  m.input = [omega, amplitude](double t, VectorRef u) { u[0] = amplitude * std::sin(omega * t); };
  m.input_time_scale = 1.0 / omega;
  m.x0 = Vector::Constant(1, p.v0);
  m.t_end = 10.0 / p.frequency;
  m.h = 1.0 / (p.frequency * 2000.0);
  m.states = {{"v", "V"}};
  return m;
}

}  // namespace hysim::models
