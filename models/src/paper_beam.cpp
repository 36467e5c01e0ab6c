#include "hysim/models/paper_beam.hpp"

#include <cmath>
#include <numbers>

namespace hysim::models {

PaperBeam paper_beam() {
  PaperBeam beam;
  beam.M_r.resize(3, 3);
  beam.M_r << 4.494, -2.326, 0.871,  //
      -2.326, 7.618, 2.229,          //
      0.871, 2.229, 2.374;
  beam.K_r.resize(3, 3);
  beam.K_r << 2.528, -0.345, 1.026,  //
      -0.345, 1.051, 0.296,          //
      1.026, 0.296, 0.613;
  beam.K_r *= 1e6;
  beam.B_r.resize(3, 3);
  beam.B_r << 1.173, -0.298, 0.416,  //
      -0.298, 1.041, 0.314,          //
      0.416, 0.314, 0.365;
  beam.B_r *= 1e2;
  beam.k_nl = 198000.0;
  beam.h = Vector::Unit(3, 0);
  beam.C1.resize(1, 6);
  beam.C1 << -0.9579, 1.2165, -0.2642, 0, 0, 0;
  beam.C2.resize(1, 6);
  beam.C2 << 0.0801, -1.2013, -0.8669, 0, 0, 0;
  beam.excitation_frequency_hz = 35.0;
  beam.excitation_amplitude_N = 50.0;
  beam.x0 = Vector::Zero(6);
  beam.xhat0 = Vector::Zero(6);
  beam.xhat0[0] = 1e-3;
  beam.paper_L1.resize(6, 1);
  beam.paper_L1 << 0.134, 0.145, -0.353, 5.402, 9.448, -26.46;
  beam.paper_L1 *= 1e5;
  beam.paper_L2.resize(6, 1);
  beam.paper_L2 << 0.134, 0.145, -0.353, 7.99, 10.893, -28.705;
  beam.paper_L2 *= 1e5;
  return beam;
}

BimodalPwlSystem PaperBeam::system() const {
  const Matrix M_inv = M_r.inverse();
  const Matrix hh = h * h.transpose();
  auto second_order = [&](const Matrix& stiffness) {
    Matrix A = Matrix::Zero(6, 6);
    A.topRightCorner(3, 3) = Matrix::Identity(3, 3);
    A.bottomLeftCorner(3, 3) = -M_inv * stiffness;
    A.bottomRightCorner(3, 3) = -M_inv * B_r;
    return A;
  };
  BimodalPwlSystem s;
  s.A1 = second_order(K_r + k_nl * hh);
  s.A2 = second_order(K_r);
  s.B = Matrix::Zero(6, 1);
  s.B.bottomRows(3) = M_inv * h;
  s.C = C1;
  s.H = Vector::Zero(6);
  s.H.head(3) = h;
  s.validate();
  return s;
}

double PaperBeam::input(double t) const {
  return excitation_amplitude_N * std::sin(2.0 * std::numbers::pi * excitation_frequency_hz * t);
}

}  // namespace hysim::models
