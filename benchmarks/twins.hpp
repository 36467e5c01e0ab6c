#pragma once
// Hand-written, framework-free twins of the schemes the benchmarks time (the yardsticks): fixed-size
// Eigen, no virtual calls, no checks beyond what the scheme needs. Each twin computes the same
// numbers as the hysim code it is compared with; the benchmarks report the difference at the end
// of the run as the "agreement" counter.
#include <Eigen/Dense>
#include <cmath>
#include <stdexcept>

#include "hysim/core/set_valued/stribeck_friction.hpp"

namespace hysim::twins {

// The loop-transformed Stribeck law rho~(v) = T_fl(v) - m v of the rotor (set-valued at 0 with
// [-Ts, Ts]) and its resolvent: the v solving  v + M rho~(v) ∋ w  for M > 0.
struct StribeckResolvent {
  StribeckParameters p;
  double m = 0.0;

  double branch(double v) const {  // rho~ on v != 0
    const double a = std::abs(v), sg = v > 0 ? 1.0 : -1.0;
    return sg * (p.static_level + p.T1 * std::tanh(0.5 * p.w1 * a) + p.T2 * std::tanh(0.5 * p.w2 * a)) + (p.viscous - m) * v;
  }
  double slope(double v) const {
    const double a = std::abs(v);
    const double t1 = std::tanh(0.5 * p.w1 * a), t2 = std::tanh(0.5 * p.w2 * a);
    return p.T1 * 0.5 * p.w1 * (1 - t1 * t1) + p.T2 * 0.5 * p.w2 * (1 - t2 * t2) + p.viscous - m;
  }
  double solve(double w, double M) const {
    if (std::abs(w) <= M * p.static_level) return 0.0;  // stuck: the multiplier w / M lies in [-Ts, Ts]
    double v = w - M * branch(w);
    for (int k = 0; k < 30; ++k) {
      const double next = v - (v + M * branch(v) - w) / (1.0 + M * slope(v));
      const bool done = std::abs(next - v) <= 1e-15 * std::abs(v);
      v = next;
      if (done) break;
    }
    return v;
  }
};

// SampledPwlObserver on a 6-state, 2-mode system: xhat+ = Phi_j xhat + Gamma_j [u; y], j the region
// of xhat (mode 0 for H^T xhat <= 0).
struct BeamPwlObserverTwin {
  using M6 = Eigen::Matrix<double, 6, 6>;
  using G6 = Eigen::Matrix<double, 6, 2>;
  using V6 = Eigen::Matrix<double, 6, 1>;
  M6 phi[2];
  G6 gamma[2];
  V6 H;

  BeamPwlObserverTwin(const Eigen::MatrixXd& phi0, const Eigen::MatrixXd& gamma0, const Eigen::MatrixXd& phi1,
                      const Eigen::MatrixXd& gamma1, const Eigen::VectorXd& h)
      : phi{phi0, phi1}, gamma{gamma0, gamma1}, H(h) {}

  V6 run(const Eigen::VectorXd& xhat0, const double* y, const double* u, long n) const {
    V6 x = xhat0;
    for (long k = 0; k < n; ++k) {
      const int j = H.dot(x) > 0.0 ? 1 : 0;
      x = phi[j] * x + gamma[j] * Eigen::Vector2d(u[k], y[k]);
    }
    return x;
  }
};

// SampledLureObserver on the rotor (n = 3, l = 1, D = 0): backward Euler in the linear part,
// implicit multiplier by the scalar resolvent.
//   xfree = W xhat + h W (B u + L y),  w = Hk xfree + K y,  v = resolvent(w, M),  xhat+ = xfree - h W G (w - v)/M
struct RotorObserverTwin {
  Eigen::Matrix3d W;
  Eigen::Vector3d WB, WL, WG, Hk;
  double K = 0.0, M = 0.0;
  StribeckResolvent rho;

  RotorObserverTwin(const Eigen::Matrix3d& Ao, const Eigen::Vector3d& B, const Eigen::Vector3d& L, const Eigen::Vector3d& G,
                    const Eigen::RowVector3d& Hk_, double K_, const StribeckParameters& friction, double m, double h)
      : K(K_), rho{friction, m} {
    W = (Eigen::Matrix3d::Identity() - h * Ao).inverse();
    WB = h * W * B;
    WL = h * W * L;
    WG = h * W * G;
    Hk = Hk_.transpose();
    M = Hk.dot(WG);
  }
  Eigen::Vector3d run(const Eigen::Vector3d& xhat0, const double* y, double u, long n) const {
    Eigen::Vector3d x = xhat0;
    for (long k = 0; k < n; ++k) {
      const Eigen::Vector3d free = W * x + WB * u + WL * y[k];
      const double w = Hk.dot(free) + K * y[k];
      x = free - WG * ((w - rho.solve(w, M)) / M);
    }
    return x;
  }
};

// Plant + observer as one l = 2 inclusion, z = [x; xhat], backward Euler (theta = 1):
//   A_z = [A 0; L C  A - L C],  G_z = diag(G, G),  H_z = [H 0; K C  H - K C].
// W_z = (I - h A_z)^-1 is block lower triangular, so M = h H_z W_z G_z is lower triangular and the
// l = 2 step problem is the plant's scalar resolvent followed by the observer's.
struct RotorJointTwin {
  using M6 = Eigen::Matrix<double, 6, 6>;
  using V6 = Eigen::Matrix<double, 6, 1>;
  M6 W;
  V6 WBu;
  Eigen::Matrix<double, 6, 2> WG;
  Eigen::Matrix<double, 2, 6> Hz;
  Eigen::Matrix2d M;
  StribeckResolvent rho;

  RotorJointTwin(const Eigen::Matrix3d& A, const Eigen::Vector3d& B, const Eigen::RowVector3d& C, const Eigen::Vector3d& G,
                 const Eigen::RowVector3d& H, const Eigen::Vector3d& L, double K, const StribeckParameters& friction, double m, double h,
                 double u)
      : rho{friction, m} {
    M6 Az = M6::Zero();
    Az.topLeftCorner<3, 3>() = A;
    Az.bottomLeftCorner<3, 3>() = L * C;
    Az.bottomRightCorner<3, 3>() = A - L * C;
    W = (M6::Identity() - h * Az).inverse();
    V6 Bz;
    Bz << B, B;
    WBu = h * W * Bz * u;
    Eigen::Matrix<double, 6, 2> Gz = Eigen::Matrix<double, 6, 2>::Zero();
    Gz.block<3, 1>(0, 0) = G;
    Gz.block<3, 1>(3, 1) = G;
    WG = h * W * Gz;
    Hz.setZero();
    Hz.block<1, 3>(0, 0) = H;
    Hz.block<1, 3>(1, 0) = K * C;
    Hz.block<1, 3>(1, 3) = H - K * C;
    M = Hz * WG;
    if (std::abs(M(0, 1)) > 1e-14 * std::abs(M(0, 0))) throw std::logic_error("RotorJointTwin: M is not lower triangular");
  }
  void step(V6& z) const {
    const V6 free = W * z + WBu;
    const Eigen::Vector2d w = Hz * free;
    const double lambda1 = (w[0] - rho.solve(w[0], M(0, 0))) / M(0, 0);
    const double w2 = w[1] - M(1, 0) * lambda1;
    const double lambda2 = (w2 - rho.solve(w2, M(1, 1))) / M(1, 1);
    z = free - WG * Eigen::Vector2d(lambda1, lambda2);
  }
};

}  // namespace hysim::twins
