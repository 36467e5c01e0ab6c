#include "hysim/models/paper_rotor.hpp"

namespace hysim::models {

PaperRotor paper_rotor() {
  PaperRotor rotor;
  rotor.x0 = Vector::Zero(3);
  rotor.xhat0 = Vector::Constant(3, 3.0);
  rotor.paper_L.resize(3, 1);
  rotor.paper_L << 2.476, 5.199, -26.220;
  rotor.paper_K = Matrix::Constant(1, 1, -2.025);
  return rotor;
}

LureSystem PaperRotor::system() const {
  const RotorParameters& p = parameters;
  LureSystem s;
  s.A.resize(3, 3);
  s.A << 0.0, 1.0, -1.0,                   //
      -p.k_theta / p.J_u, -p.b_up / p.J_u, 0.0,  //
      p.k_theta / p.J_l, 0.0, 0.0;
  s.B.resize(3, 1);
  s.B << 0.0, p.k_m / p.J_u, 0.0;
  s.C.resize(1, 3);
  s.C << 1.0, 0.0, 0.0;
  s.G.resize(3, 1);
  s.G << 0.0, 0.0, 1.0 / p.J_l;
  s.H.resize(1, 3);
  s.H << 0.0, 0.0, 1.0;
  s.validate();
  return s;
}

LureInclusion PaperRotor::inclusion() const {
  LureInclusion rotor{.system = system(), .map = StribeckFriction(friction())};
  rotor.validate();
  return rotor;
}

Matrix PaperRotor::A_tilde() const {
  const LureSystem s = system();
  return s.A - loop_slope * s.G * s.H;
}

StribeckParameters PaperRotor::friction() const {
  const RotorParameters& p = parameters;
  return {.static_level = p.T_sl, .T1 = p.T_1, .T2 = p.T_2, .w1 = p.w_1, .w2 = p.w_2, .viscous = p.b_l};
}

}  // namespace hysim::models
